# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.20)
project(skinmesh VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# ISO mode: no GNU extensions, and with them no implicit floating-point contraction.
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SKINMESH_WERROR "Treat compiler warnings as errors" ON)
option(SKINMESH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SKINMESH_PREDICATE_COUNTERS
       "Count which evaluation stage decides each predicate call in the default entry points" OFF)
option(SKINMESH_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SKINMESH_BUILD_BENCH "Build the Google Benchmark programs" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(cmake/Dependencies.cmake)
include(cmake/Warnings.cmake)

add_subdirectory(kernel)
add_subdirectory(delaunay)
add_subdirectory(skin)
add_subdirectory(morse)
add_subdirectory(mesh)
add_subdirectory(tet)
add_subdirectory(tools)

if(SKINMESH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SKINMESH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
