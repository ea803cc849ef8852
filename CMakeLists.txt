cmake_minimum_required(VERSION 3.25)
project(famcbench VERSION 0.1.0 LANGUAGES CXX)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "famcbench refuses in-source builds: use cmake -S . -B build")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Tests and benchmarks are on by default only when famcbench is the top-level project.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(FAMC_TOP_LEVEL ON)
else()
  set(FAMC_TOP_LEVEL OFF)
endif()
option(FAMC_BUILD_TESTS "Build the Catch2 test suite" ${FAMC_TOP_LEVEL})
option(FAMC_BUILD_BENCHMARKS "Build bench_micro (Google Benchmark)" ${FAMC_TOP_LEVEL})
option(FAMC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# `cmake --install`: libraries, headers, the tool and famcbenchConfig.cmake (docs/library.md).
option(FAMC_INSTALL "Generate the install rules and the famcbench CMake package" ${FAMC_TOP_LEVEL})
# The libFuzzer targets of fuzz/ (clang only; implies the sanitizers): docs/fuzzing.md.
option(FAMC_FUZZ "Build the libFuzzer targets of fuzz/ (clang, with ASan + UBSan)" OFF)
if(FAMC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FAMC_FUZZ=ON needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++, "
                        "or run scripts/fuzz.sh, which does")
  endif()
  set(FAMC_SANITIZE ON)
endif()
set(FAMC_DATA_DIR "${PROJECT_SOURCE_DIR}/data" CACHE PATH
    "Folder with the unpacked sequences (scripts/fetch-data.sh)")

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(FamcTargets)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(zstd REQUIRED CONFIG)   # quant-zstd baseline (libzstd-dev)
find_package(draco REQUIRED CONFIG)  # draco baseline (libdraco-dev)
find_package(ZLIB REQUIRED)          # famcbench report's data files (zlib1g-dev)

add_subdirectory(codec)
add_subdirectory(bench)
if(FAMC_INSTALL)
  include(FamcInstall)
endif()
if(FAMC_BUILD_TESTS OR FAMC_FUZZ)
  add_subdirectory(fuzz)
endif()

if(FAMC_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  include(CTest)
  include(Catch)
  add_subdirectory(tests)
endif()
