# envy_module(NAME DIR DEPS...): a static library from every .cpp in DIR.
# Each folder of core/ is one module with explicit dependencies, so the layering
# (util < image < envmap < scene < transport < prt < edit) is visible and enforced
# by the linker rather than by convention.
function(envy_module name dir)
  file(GLOB _srcs CONFIGURE_DEPENDS ${dir}/*.cpp)
  if(NOT _srcs)
    # A module not yet written is an interface library so dependants still link.
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} INTERFACE ${ARGN})
    return()
  endif()
  add_library(${name} STATIC ${_srcs})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARGN})
  target_compile_options(${name} PRIVATE -Wall -Wextra -Wno-unused-parameter)
  if(ENVY_NATIVE)
    target_compile_options(${name} PRIVATE -march=native)
  endif()
endfunction()

# envy_tests(NAME DIR DEPS...): one GoogleTest executable from DIR/*_test.cpp.
function(envy_tests name dir)
  file(GLOB _srcs CONFIGURE_DEPENDS ${dir}/*_test.cpp)
  if(NOT _srcs)
    return()
  endif()
  add_executable(${name} ${_srcs})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    ENVY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ENVY_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/data/samples")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()
