# Rotation Toolkit: native core, Python binding module, C++ tests.
cmake_minimum_required(VERSION 3.18)
project(rotkit VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(ROTKIT_BUILD_PYTHON "Build the pybind11 module rotkit._native" ON)
option(ROTKIT_BUILD_TESTS "Build the GoogleTest suite" OFF)
option(ROTKIT_BUILD_BENCH "Build the C++ benchmark loops (native/bench)" OFF)

add_subdirectory(native)

if(ROTKIT_BUILD_BENCH)
  add_subdirectory(native/bench)
endif()

if(ROTKIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/native)
endif()
