cmake_minimum_required(VERSION 3.25)
project(mmrl VERSION 0.1.0 LANGUAGES CXX)

option(MMRL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MMRL_BUILD_BENCH "Build the Google Benchmark suites in bench/micro" ON)
option(MMRL_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(MMRL_VALIDATE "Compile in the costly invariant checks (MMRL_VALIDATE in common/check.h)" OFF)
set(MMRL_SANITIZE "" CACHE STRING "Sanitizers to build with: '', 'address,undefined' or 'thread'")
option(MMRL_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; scripts/fuzz.sh)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

# Options shared by every target, linked PRIVATE. -ffp-contract=off keeps multiply-adds unfused
# so trajectories (and golden hashes) do not depend on the instruction set the compiler picks.
add_library(mmrl_options INTERFACE)
target_compile_options(mmrl_options INTERFACE -ffp-contract=off)
if(MMRL_SANITIZE)
  target_compile_options(mmrl_options INTERFACE -fsanitize=${MMRL_SANITIZE} -fno-omit-frame-pointer)
  target_link_options(mmrl_options INTERFACE -fsanitize=${MMRL_SANITIZE})
  if(MMRL_SANITIZE MATCHES "undefined")
    target_compile_options(mmrl_options INTERFACE -fno-sanitize-recover=undefined)
  endif()
endif()
if(MMRL_FUZZ)  # every library instrumented for coverage and ASan; the fuzz targets link libFuzzer
  target_compile_options(mmrl_options INTERFACE -fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer)
  target_link_options(mmrl_options INTERFACE -fsanitize=address)
endif()
if(MMRL_VALIDATE)
  target_compile_definitions(mmrl_options INTERFACE MMRL_VALIDATION)
endif()
add_library(mmrl_warnings INTERFACE)
target_compile_options(mmrl_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion $<$<BOOL:${MMRL_WARNINGS_AS_ERRORS}>:-Werror>)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(SuiteSparse REQUIRED)
find_package(box2d REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(fmt REQUIRED)
find_package(SQLite3 REQUIRED)
# Open MPI scale-out (app/mpi/, the only user of mpi.h): on wherever MPI is found; without it mmrl
# builds and runs as one process (job arrays with --shard still work).
find_package(MPI COMPONENTS CXX QUIET)
option(MMRL_WITH_MPI "Build the Open MPI scale-out: mpirun -np K mmrl sweep ..." ${MPI_CXX_FOUND})
if(MMRL_WITH_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "MMRL_WITH_MPI is ON but no MPI was found: apt-get install libopenmpi-dev openmpi-bin, or -DMMRL_WITH_MPI=OFF")
endif()

# Arrows point one way (tests/layering_test.cpp checks every include line):
#   common <- solver <- core <- sim <- bench/config, bench/runner <- bench/experiment <- app
#   common <- reports <- app            (reports know result records, not how they were made)
#   common, reports <- bench/store <- app (the results store writes and reads reports' records)
add_subdirectory(common)
add_subdirectory(solver)
add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(bench)
add_subdirectory(reports)
add_subdirectory(app)

if(MMRL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
