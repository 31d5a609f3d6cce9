# An acceleration structure built outside lsbench, on its installed package: a binned-SAH BVH2
# that registers itself as `bvh2` and runs with lsbench's whole command line.
#   cmake --install build --prefix /opt/lsbench            (in lsbench's tree)
#   cmake -S examples/bvh2 -B build-bvh2 -DCMAKE_PREFIX_PATH=/opt/lsbench && cmake --build build-bvh2
#   build-bvh2/lsbench-bvh2 verify --scene bunny --rays rays/bunny --accel bvh2
cmake_minimum_required(VERSION 3.20)
project(lsbench_bvh2 LANGUAGES CXX)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(lsbench 0.1 REQUIRED)
add_executable(lsbench-bvh2 bvh2.cpp)
target_link_libraries(lsbench-bvh2 PRIVATE lsbench::harness)
