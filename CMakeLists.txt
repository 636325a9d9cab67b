# granscale: kinetic and hydrodynamic descriptions of fluidized granular gases
# side by side.  The particle engine (particles/) and the coarse-graining
# (coupling/) are plain C++17 without deal.II, so they build in seconds;
# deal.II enters only in continuum/ and in the command-line driver (app/).
cmake_minimum_required(VERSION 3.18)
project(granscale VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

option(GRANSCALE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GRANSCALE_BUILD_BENCHMARKS "Build the benchmarks" ON)
# AddressSanitizer and UndefinedBehaviorSanitizer on everything built (scripts/sanitize.sh builds
# the deal.II-free tests this way, in a build directory of their own).
option(GRANSCALE_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(GRANSCALE_SANITIZE)
  set(CMAKE_CXX_FLAGS_RELEASE "-O1 -g -DNDEBUG")
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# deal.II pulls in the MPI build of HDF5; everything in one executable must
# use the same libhdf5, so prefer the parallel one everywhere.
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})

# A Python with numpy, h5py and matplotlib (Debian's /usr/bin/python3 first).
find_program(GRANSCALE_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT GRANSCALE_PYTHON)
  find_program(GRANSCALE_PYTHON NAMES python3)
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

add_subdirectory(common)
add_subdirectory(particles)
add_subdirectory(coupling)
add_subdirectory(scenes)
add_subdirectory(continuum)
add_subdirectory(app)

if(GRANSCALE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GRANSCALE_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
