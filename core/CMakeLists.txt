# The ground floor: vectors, boxes, rays, the shared intersectors, scenes, the Accel interface,
# exact binning and the one leaf loop.
add_library(lsb_core STATIC scene.cpp leaf_blocks.cpp cache_sim.cpp)
target_include_directories(lsb_core PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(lsb_core PUBLIC cxx_std_20)
target_link_libraries(lsb_core PUBLIC TBB::tbb)
