# Reference and baseline structures: bruteforce, embree, grid, octree.
file(GLOB LSB_BASELINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(lsb_baselines STATIC ${LSB_BASELINE_SOURCES})
target_link_libraries(lsb_baselines PUBLIC lsb_core embree TBB::tbb fmt::fmt)
