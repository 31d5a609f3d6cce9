# One GoogleTest binary per area (tests/test_<area>.cpp), all run through CTest.
include(GoogleTest)
file(GLOB LSB_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${LSB_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE lsb_harness GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE LSB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             LSB_LSBENCH="$<TARGET_FILE:lsbench>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "LSB_SCENE_DIR=${PROJECT_SOURCE_DIR}/scenes")
endforeach()
