cmake_minimum_required(VERSION 3.22)
# C is enabled because Debian's VTK config (pulled in by PCL) needs MPI::MPI_C.
project(camloc VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(CAMLOC_BUILD_TESTS "Build the unit tests" ON)
option(CAMLOC_BUILD_BENCHMARKS "Build the benchmark programs" ON)
option(CAMLOC_BUILD_GUI "Build the camloc GUI (Qt5 + VTK)" ON)
option(CAMLOC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CAMLOC_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang; see scripts/fuzz)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(CamlocHelpers)
include(CamlocDependencies)

if(CAMLOC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(CAMLOC_BUILD_TESTS)
  enable_testing()
endif()

set(CAMLOC_SOURCE_DIR ${CMAKE_SOURCE_DIR})
set(CAMLOC_REAL_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data/real" CACHE PATH
    "Folder of real sensor data used by the tests")

add_subdirectory(core)
add_subdirectory(tools)
if(CAMLOC_BUILD_GUI)
  add_subdirectory(widgets)
  if(EXISTS ${CMAKE_SOURCE_DIR}/app/CMakeLists.txt AND TARGET camloc_render AND TARGET camloc_io AND TARGET camloc_localize)
    add_subdirectory(app)
  endif()
endif()
if(CAMLOC_BUILD_TESTS)
  add_subdirectory(tests)
endif()
# fuzz/: the libFuzzer targets (CAMLOC_BUILD_FUZZERS) and, in every test build, the replay
# of their seeds and of the inputs they found. bench/: whole-program benchmarks.
if(CAMLOC_BUILD_FUZZERS OR CAMLOC_BUILD_TESTS)
  add_subdirectory(fuzz)
endif()
if(CAMLOC_BUILD_BENCHMARKS AND NOT CAMLOC_BUILD_FUZZERS)
  add_subdirectory(bench)
endif()
include(packaging/CamlocPackaging.cmake)
