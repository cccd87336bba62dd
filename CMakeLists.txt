cmake_minimum_required(VERSION 3.20)
project(sift VERSION 0.1.0 LANGUAGES C CXX)  # C: FindHDF5's C component and MPI::MPI_C need it

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SIFT_NATIVE "Compile for this CPU (-march=native: AVX2 or AVX-512 in the DEM loops)" ON)
option(SIFT_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(SIFT_FUZZ "Build the libFuzzer target for the case reader (needs clang)" OFF)
option(SIFT_BUILD_TESTS "Build the test suite" ON)
option(SIFT_BUILD_BENCH "Build the benchmark programs" ON)

add_compile_options(-Wall -Wextra)
# sqrt, log, ... never report through errno here (nothing reads it). With errno semantics GCC
# must keep a scalar call path beside every sqrt, which stopped the contact law's `omp simd`
# batch (dem/sift/dem/force/pair_loop.hpp) from vectorising at all: it ran scalar.
add_compile_options(-fno-math-errno)
# Nothing here enables floating-point traps either. While GCC must honour them it will not
# if-convert a square root, division or product under a branch without masked instructions:
# with AVX-512 (masks) the contact law vectorised, with AVX2 (Zen 3) it ran scalar: the whole
# step 1.29x slower on one thread (docs/performance.md, 2026-12-17).
add_compile_options(-fno-trapping-math)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
if(SIFT_NATIVE)
  add_compile_options(-march=native)
endif()
if(SIFT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode arkode nvecserial
  sunmatrixband sunlinsolband sunmatrixdense sunlinsoldense)
find_package(GSL REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(fmt 9 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(MPI REQUIRED COMPONENTS C)  # sift sweep: Open MPI's C API

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(SiftLibrary)

add_subdirectory(common)
add_subdirectory(dem)
add_subdirectory(continuum)
add_subdirectory(cg)
add_subdirectory(coupling)
add_subdirectory(apps)

if(SIFT_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  include(CTest)
  include(Catch)
  add_subdirectory(tests)
endif()
if(SIFT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SIFT_FUZZ)
  add_subdirectory(fuzz)
endif()
