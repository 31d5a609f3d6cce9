# One GoogleTest binary per test file (tests/test_<module>.cpp, named after the module it tests;
# tests/MODULES.csv gives every module its test file), all run through CTest, sharing the
# helpers of tests/support/.
include(GoogleTest)

# lsbench whose `linespace` corrupts its line spaces on demand (support/faulty_lsbench.cpp):
# the broken traversal that the CI gate's and the exit status's tests must catch.
add_executable(lsbench_faulty support/faulty_lsbench.cpp)
target_link_libraries(lsbench_faulty PRIVATE lsb_harness)

add_library(lsb_test_support STATIC support/test_scenes.cpp support/bit_exact.cpp support/temp_files.cpp
            support/lsbench_process.cpp support/mesh_files.cpp support/ntree_cases.cpp
            support/scene_checks.cpp)
target_link_libraries(lsb_test_support PUBLIC lsb_core lsb_baselines lsb_linespace GTest::gtest ZLIB::ZLIB)
target_compile_definitions(lsb_test_support PUBLIC LSB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           LSB_LSBENCH="$<TARGET_FILE:lsbench>" LSB_LSBENCH_FAULTY="$<TARGET_FILE:lsbench_faulty>")

file(GLOB LSB_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${LSB_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE lsb_harness lsb_test_support GTest::gtest_main ZLIB::ZLIB)
  add_dependencies(${name} lsbench lsbench_faulty)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "LSB_SCENE_DIR=${PROJECT_SOURCE_DIR}/scenes")
endforeach()

# The scripts' own tests (Python standard library unittest), one CTest test per file.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
file(GLOB LSB_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
foreach(src ${LSB_PYTHON_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_test(NAME python.${name} COMMAND ${Python3_EXECUTABLE} ${src} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.${name} PROPERTIES ENVIRONMENT "LSBENCH=$<TARGET_FILE:lsbench>;LSB_SCENE_DIR=${PROJECT_SOURCE_DIR}/scenes")
endforeach()

# The installed package, used by a project outside this tree (tests/package/example_bvh2.sh).
add_test(NAME package.example_bvh2
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/example_bvh2.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/package-example)
set_tests_properties(package.example_bvh2 PROPERTIES ENVIRONMENT "LSB_SCENE_DIR=${PROJECT_SOURCE_DIR}/scenes"
                     TIMEOUT 600)
# A tracer that is not lsbench's (CGAL's AABB tree), built on the package and judged by check.
add_test(NAME package.example_cgal_tracer
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/example_cgal_tracer.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/package-cgal-tracer)
set_tests_properties(package.example_cgal_tracer PROPERTIES ENVIRONMENT "LSB_SCENE_DIR=${PROJECT_SOURCE_DIR}/scenes"
                     TIMEOUT 900)
