# Coarse-graining and the seed's statistics: plain C++17, no deal.II.
add_library(granscale_coupling STATIC slab_fields.cc grid_fields.cc statistics.cc seed_statistics.cc)
target_include_directories(granscale_coupling PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(granscale_coupling PUBLIC granscale_common)
