# Scene loading: OBJ (tinyobjloader), PLY (own reader), gzip, the generated sphereflake and
# sparse:F, the manifest. Every .cpp here is in the library (the glob below).
file(GLOB LSB_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(lsb_io STATIC ${LSB_IO_SOURCES})
target_link_libraries(lsb_io PUBLIC lsb_core PRIVATE tinyobjloader::tinyobjloader ZLIB::ZLIB fmt::fmt)
target_compile_definitions(lsb_io PRIVATE LSB_DEFAULT_SCENE_DIR="${LSB_DEFAULT_SCENE_DIR}")
