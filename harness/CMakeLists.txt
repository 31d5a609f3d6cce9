# lsbench: the subcommands (record, verify, bench, sweep, render, stats, update) over the Accel interface.
# The library files here, the subcommands in commands/ (only cli.cpp and tests include them).
file(GLOB LSB_HARNESS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
list(REMOVE_ITEM LSB_HARNESS_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(lsb_harness STATIC ${LSB_HARNESS_SOURCES})
target_compile_definitions(lsb_harness PRIVATE LSB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(lsb_harness PUBLIC lsb_core lsb_io lsb_rays lsb_baselines lsb_linespace
                      TBB::tbb fmt::fmt benchmark::benchmark Threads::Threads)
target_link_libraries(lsb_harness PRIVATE CLI11::CLI11)
find_program(GIT_EXECUTABLE git)
add_executable(lsbench main.cpp)
target_link_libraries(lsbench PRIVATE lsb_harness)
