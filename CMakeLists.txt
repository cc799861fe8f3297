cmake_minimum_required(VERSION 3.25)
project(envylight VERSION 0.1.0 LANGUAGES CXX)

# Release with optimisation unless the caller asks otherwise.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

option(ENVY_NATIVE "Tune for the build machine's CPU (-march=native)" ON)
option(ENVY_BUILD_TESTS "Build the GoogleTest suites" ON)

include(cmake/Dependencies.cmake)
include(cmake/EnvyModule.cmake)

add_subdirectory(core)
add_subdirectory(nodes)
add_subdirectory(app)
if(ENVY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
