cmake_minimum_required(VERSION 3.25)
project(shs VERSION 3.2.4 DESCRIPTION "Importance sampling of spherical harmonic densities"
        LANGUAGES CXX C)

# Release with -O3 unless told otherwise. SIMD comes from Highway's dynamic dispatch, so no
# -march flag is ever needed: one binary picks SSE4, AVX2 or AVX-512 at run time.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG" CACHE STRING "Release flags" FORCE)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SHS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SHS_BUILD_BENCH "Build the Google Benchmark programs" ON)

find_package(hwy 1.0 CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
find_package(CLI11 2.1 CONFIG REQUIRED)
# Real images: OpenEXR (libopenexr-dev) and Radiance .hdr / PNG through stb (libstb-dev).
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
find_package(OpenEXR 3 CONFIG REQUIRED)
find_package(Stb MODULE REQUIRED)

add_compile_options(-Wall -Wextra -Wpedantic)

# -DSHS_SANITIZE=address,undefined (or thread): instrumented builds for .ci/run.
set(SHS_SANITIZE "" CACHE STRING "Sanitizers to build with, as -fsanitize takes them")
if(SHS_SANITIZE)
  add_compile_options(-fsanitize=${SHS_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${SHS_SANITIZE})
endif()

# -DSHS_FUZZ=ON: libFuzzer targets in tests/fuzz (tests/fuzz/run.sh runs them). Everything is
# compiled with coverage instrumentation, the engine included, so that the fuzzer sees which
# branches of the parsers an input reached; only the fuzz targets link libFuzzer's main.
# Combine with -DSHS_SANITIZE=address,undefined.
option(SHS_FUZZ "Build the libFuzzer targets (Clang only)" OFF)
if(SHS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SHS_FUZZ needs Clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(GNUInstallDirs)
add_subdirectory(simd)
add_subdirectory(engine)
include(cmake/install.cmake)

if(SHS_BUILD_TESTS)
  enable_testing()
  find_package(GTest CONFIG REQUIRED)
  find_package(Boost 1.74 CONFIG REQUIRED)  # header-only Boost.Math: an independent SH oracle
  add_subdirectory(tests)
endif()

if(SHS_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
  add_subdirectory(bench)
endif()

if(SHS_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
