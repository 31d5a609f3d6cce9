# The geometry core: vectors, boxes, rays, the shared intersectors, scenes, the Accel interface.
add_library(lsb_core STATIC scene.cpp)
target_include_directories(lsb_core PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(lsb_core PUBLIC cxx_std_20)
