cmake_minimum_required(VERSION 3.25)
project(ulr VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the renderer and the synthetic capture are numeric hot loops.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ULR_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ULR_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# Fuzzing (clang only): every target built with AddressSanitizer, UBSan and libFuzzer's
# coverage, and one fuzzer per parser (tests/fuzz/, scripts/fuzz). A build of its own:
# CC=clang CXX=clang++ cmake -B build-fuzz -DULR_FUZZ=ON.
option(ULR_FUZZ "Build the libFuzzer harnesses (clang, sanitizers)" OFF)
if(ULR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ULR_FUZZ needs clang: CC=clang CXX=clang++ cmake -DULR_FUZZ=ON ...")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

# Compiled objects from ccache's store where ccache is installed, so that a second clean
# clone on the same machine (a developer's CI check, CI's rerun) does not compile again:
# paths taken relative to the source tree, so another clone's objects serve; the
# precompiled headers are cached only with the sloppiness ccache's manual asks for them.
option(ULR_CCACHE "Compile through ccache when it is installed" ON)
find_program(ULR_CCACHE_PROGRAM ccache)
if(ULR_CCACHE AND ULR_CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}
      CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime ${ULR_CCACHE_PROGRAM})
  message(STATUS "compiling through ${ULR_CCACHE_PROGRAM}")
endif()

# Most translation units parse the same standard, Eigen and GoogleTest headers; parsing
# them once per target takes a clean build from 308 to 269 s on 2 cores
# (docs/benchmarks.md, "The test suite"). Off, with ULR_UNITY_BUILD off too: every file
# compiles from its own includes alone, which is how to check that each names what it uses.
option(ULR_PRECOMPILED_HEADERS "Precompile the headers most files include" ON)
function(ulr_precompile_headers target)
  if(ULR_PRECOMPILED_HEADERS)
    target_precompile_headers(${target} PRIVATE <algorithm> <cmath> <filesystem> <fstream> <map>
                              <string> <vector> <Eigen/Core> <Eigen/Geometry> ${ARGN})
  endif()
endfunction()

# Unity build: each target's sources compiled 16 to a translation unit, so the heavy
# headers (nlohmann-json, Eigen, GoogleTest) are parsed and their templates instantiated
# once per 16 files, not once per file: a clean build on 2 cores takes 180 s against 320
# (docs/benchmarks.md, "The test suite"). Helpers in anonymous namespaces must then have
# names unique to their file (or live in one shared header). Off: one file per unit,
# for quick rebuilds while editing one file.
option(ULR_UNITY_BUILD "Compile sources in batches of 16 (a faster clean build)" ON)
if(ULR_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 16)
endif()

# Every dependency is a Debian 12 package (config/packages.txt); nothing is downloaded.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(pugixml REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(CLI11 REQUIRED)
find_package(glfw3 3.3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)  # COLMAP's database (its view graph)  # its CMake config wants the zipcmp tool too
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
# Proxy-sized meshes from a project's million-face model (io/geometry/mesh_simplification)
find_package(meshoptimizer REQUIRED)

if(ULR_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  include(tests/ulr_tests.cmake)
endif()

# The fuzzers need the parsers (io) only.
if(ULR_FUZZ)
  add_subdirectory(io)
  add_subdirectory(tests/fuzz)
  return()
endif()

# Module order (docs/architecture.md): io <- render <- pipeline. Links enforce it.
add_subdirectory(io)
add_subdirectory(render)
add_subdirectory(pipeline)
if(ULR_BUILD_TESTS)
  add_subdirectory(tests)
endif()
