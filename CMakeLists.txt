cmake_minimum_required(VERSION 3.20)
project(inchm VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
# Distributed memory with MPI (docs/mpi.md; scripts/test builds it in build-mpi/). Its build
# takes the parallel HDF5 (libhdf5-openmpi-dev) where there is one: every rank then writes its
# rows of a snapshot (solver/io/snapshot.hpp); the serial build keeps the serial HDF5.
option(INCHM_MPI "Build with MPI domain decomposition (OpenMPI)" OFF)
if(INCHM_MPI)
  set(HDF5_PREFER_PARALLEL TRUE)
endif()
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)
find_package(GTest REQUIRED)
# Google Highway: SIMD kernels across particles with runtime dispatch (solver/shape/weights_lanes.hpp).
find_package(hwy REQUIRED)

# The git revision goes into every output folder (effective_scene.toml, summary.json); it is
# regenerated on every build (generated/inchm_revision.hpp), not frozen at configure time.
set(INCHM_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_target(inchm_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${INCHM_GENERATED_DIR}/inchm_revision.hpp
          -P ${CMAKE_SOURCE_DIR}/cmake/revision.cmake
  BYPRODUCTS ${INCHM_GENERATED_DIR}/inchm_revision.hpp)

add_compile_options(-Wall -Wextra -Wpedantic)
# No fused multiply-add contraction anywhere: the SIMD kernels are compiled for several targets
# (FMA on AVX2 / AVX-512, none on the baseline) and must give the same bits on each
# (docs/performance.md, "Determinism across SIMD targets").
add_compile_options(-ffp-contract=off)

# Reliability builds (docs/reliability.md); both off by default, the Release build is unchanged.
#   -DINCHM_SANITIZE=ON  AddressSanitizer + UndefinedBehaviorSanitizer, any error fatal (scripts/sanitize)
#   -DINCHM_FUZZ=ON      clang only: the sanitizers plus libFuzzer coverage, and the fuzz targets of
#                        tests/fuzz (scripts/fuzz)
option(INCHM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(INCHM_FUZZ "Build the libFuzzer targets of tests/fuzz (clang)" OFF)
if(INCHM_SANITIZE OR INCHM_FUZZ)
  set(INCHM_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${INCHM_SANITIZERS} -g)
  add_link_options(${INCHM_SANITIZERS})
  # These builds also test the floating-point flags (INCHM_TRAP_FPE, tests/strength): clang's
  # default model assumes no trapping and may compute both arms of a select (it turned
  # x / select(c, 1, y) into select(c, x, x / y), a division by zero the source avoids); maytrap
  # forbids that. gcc's default (-ftrapping-math) already does.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    add_compile_options(-ffp-exception-behavior=maytrap)
  endif()
endif()
if(INCHM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "INCHM_FUZZ needs clang (libFuzzer): configure with CXX=clang++ CC=clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

add_subdirectory(solver)

enable_testing()
add_subdirectory(tests)
if(INCHM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
