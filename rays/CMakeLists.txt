# Ray batches: the versioned file format, and the recorder of the paper's workload.
file(GLOB LSB_RAYS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(lsb_rays STATIC ${LSB_RAYS_SOURCES})
target_link_libraries(lsb_rays PUBLIC lsb_core TBB::tbb PRIVATE ZLIB::ZLIB fmt::fmt)
