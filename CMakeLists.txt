cmake_minimum_required(VERSION 3.25)
project(knudsen VERSION 0.2.0 LANGUAGES CXX)

# Kinetic theory of rapid granular flows: closures (theory/), a boundary-value solver (bvp/),
# an event-driven MD engine (md/), and their comparison (compare/), with the `knudsen` CLI on top.
# Dependency order inside the project: common <- theory <- bvp <- compare <- cli, common <- md <- compare,
# common <- parallel <- cli (the ranks of a run; MPI only there, and optional).

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# No floating-point contraction (a*b + c fused into one FMA), so that results do not depend on
# which instructions the compiler may use: MD trajectories and BVP solutions are then the same
# bit for bit whatever -march a user adds. (GCC 12 contracts in C++ even with -std=c++20 once
# FMA is available, e.g. with -march=x86-64-v3; the default x86-64 target has no FMA.) Measured:
# -march=x86-64-v3 gave 5-9% fewer instructions but no faster solves or collisions here.
add_compile_options($<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-ffp-contract=off>)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The project's libraries are shared so that closures, radial distribution functions and other
# run-time-selectable models register themselves from their own source file (a static archive
# would drop an object file nobody references).
set(BUILD_SHARED_LIBS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_BUILD_RPATH_USE_ORIGIN ON)
# Installed under CMAKE_INSTALL_PREFIX (or `cmake --install build --prefix P`): bin/knudsen,
# lib/libknudsen_*.so, include/knudsen/, lib/cmake/knudsen/, lib/pkgconfig/knudsen.pc
# (docs/library.md). Installed files find each other by $ORIGIN-relative RPATHs.
include(GNUInstallDirs)

option(KNUDSEN_WERROR "Treat warnings in the project's own code as errors" OFF)
option(KNUDSEN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(KNUDSEN_BUILD_BENCHMARKS "Build the benchmarks in bench/ (needs Google Benchmark)" ON)
option(KNUDSEN_MPI "Run replicas and studies over MPI ranks when started by mpirun/srun (needs MPI)" ON)
option(KNUDSEN_PYTHON "Build the Python module knudsen (python/; needs pybind11-dev)" ON)

include(cmake/KnudsenWarnings.cmake)

# ---- third-party dependencies (all Debian packages; see README) ----
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(doctest REQUIRED)
# MPI is optional, at build time and at run time: without it (or with KNUDSEN_MPI=OFF) replicas and
# studies run in one process; with it, the executable still runs alone without mpirun and starts
# MPI only when a launcher started it (parallel/communicator.hpp). The C API only.
set(KNUDSEN_WITH_MPI OFF)
if(KNUDSEN_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(KNUDSEN_WITH_MPI ON)
  else()
    message(STATUS "knudsen: no MPI found; replicas and studies run in one process")
  endif()
endif()

enable_testing()

add_subdirectory(common)
add_subdirectory(parallel)
add_subdirectory(theory)
add_subdirectory(bvp)
add_subdirectory(md)
add_subdirectory(compare)
add_subdirectory(cli)
if(KNUDSEN_PYTHON)
  add_subdirectory(python)
endif()
add_subdirectory(tests)
if(KNUDSEN_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
include(cmake/KnudsenInstall.cmake)
