# libFuzzer targets for envyLight's readers, built with clang on their own (not part of the
# main build: scripts/fuzz.sh configures this folder). Every reader source is compiled with
# AddressSanitizer and UndefinedBehaviorSanitizer and libFuzzer's coverage.
cmake_minimum_required(VERSION 3.25)
project(envylight_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (CXX=clang++): libFuzzer is clang's")
endif()
set(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)
set(SAN -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_compile_options(-g -O1 ${SAN} -fsanitize=fuzzer-no-link)
add_link_options(${SAN})

find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(embree 3 CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOGeometry)

file(GLOB UTIL ${ROOT}/core/util/*.cpp)
set(MESH ${ROOT}/core/scene/mesh_off.cpp ${ROOT}/core/scene/mesh_ply.cpp ${ROOT}/core/scene/mesh_stl.cpp)
file(GLOB SCENE ${ROOT}/core/scene/*.cpp)

function(fuzz_target name source format)
  add_executable(${name} ${source} ${ARGN})
  target_include_directories(${name} PRIVATE ${ROOT})
  target_compile_definitions(${name} PRIVATE ENVY_FUZZ_FORMAT=${format})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE glm::glm nlohmann_json::nlohmann_json TBB::tbb)
endfunction()

fuzz_target(fuzz_off mesh_fuzz.cpp 0 ${MESH} ${ROOT}/core/util/error.cpp)
fuzz_target(fuzz_ply mesh_fuzz.cpp 1 ${MESH} ${ROOT}/core/util/error.cpp)
fuzz_target(fuzz_stl mesh_fuzz.cpp 2 ${MESH} ${ROOT}/core/util/error.cpp)
fuzz_target(fuzz_strokes json_fuzz.cpp 1 ${ROOT}/core/edit/strokes.cpp ${ROOT}/core/scene/json_check.cpp
            ${ROOT}/core/scene/json_locate.cpp ${UTIL})
fuzz_target(fuzz_scene json_fuzz.cpp 0 ${SCENE} ${ROOT}/core/edit/strokes.cpp ${UTIL})
target_link_libraries(fuzz_scene PRIVATE embree ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS fuzz_scene MODULES ${VTK_LIBRARIES})
