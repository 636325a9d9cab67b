# The arithmetic of the paired studies (replicas, resolution matching,
# discrepancies, Knudsen numbers): plain C++17, no deal.II.
add_library(granscale_studies STATIC compare.cc local_terms.cc)
target_include_directories(granscale_studies PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(granscale_studies PUBLIC granscale_coupling granscale_closures)
