# Small support pieces shared by every layer: vectors, random numbers,
# JSON output, files, progress reporting, provenance.  No deal.II, no HDF5.
# What the build is made of (common/provenance.h), regenerated at every build and rewritten only
# when the commit, version or build type changed.
set(GRANSCALE_BUILD_INFO ${CMAKE_CURRENT_BINARY_DIR}/build_info.cc)
add_custom_target(granscale_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${GRANSCALE_BUILD_INFO}
          -DVERSION=${PROJECT_VERSION} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${GRANSCALE_BUILD_INFO}
  COMMENT "granscale build info")
add_library(granscale_common STATIC
  bath_tail.cc
  interrupt.cc
  json.cc
  files.cc
  progress.cc
  provenance.cc
  ${GRANSCALE_BUILD_INFO}
)
add_dependencies(granscale_common granscale_build_info)
target_include_directories(granscale_common PUBLIC ${PROJECT_SOURCE_DIR})

# HDF5 output.  Debian's deal.II links the MPI build of HDF5, whose headers
# include mpi.h, so the MPI C headers come along.
find_package(MPI REQUIRED COMPONENTS C)
add_library(granscale_hdf5 STATIC hdf5_file.cc units.cc)
target_include_directories(granscale_hdf5 PUBLIC ${PROJECT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(granscale_hdf5 PUBLIC ${HDF5_DEFINITIONS})
target_link_libraries(granscale_hdf5 PUBLIC granscale_common ${HDF5_C_LIBRARIES} MPI::MPI_C)
