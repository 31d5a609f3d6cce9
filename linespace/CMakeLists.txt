# The system under test: the N-tree and its line space (paper, section 3).
file(GLOB LSB_LINESPACE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(lsb_linespace STATIC ${LSB_LINESPACE_SOURCES})
target_link_libraries(lsb_linespace PUBLIC lsb_core TBB::tbb)
