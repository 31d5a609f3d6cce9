# A tracer outside lsbench on CGAL's AABB tree (Debian libcgal-dev, header-only), built on
# lsbench's installed package only to load scenes and to read batches and write hit files.
#   cmake --install build --prefix /opt/lsbench            (in lsbench's tree)
#   cmake -S examples/cgal_tracer -B build-cgal -DCMAKE_PREFIX_PATH=/opt/lsbench && cmake --build build-cgal
#   build-cgal/lsbench-cgal-tracer bunny rays/bunny hits/bunny
cmake_minimum_required(VERSION 3.20)
project(lsbench_cgal_tracer LANGUAGES CXX)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(lsbench 0.1 REQUIRED)
find_package(CGAL REQUIRED)
add_executable(lsbench-cgal-tracer cgal_tracer.cpp)
target_compile_features(lsbench-cgal-tracer PRIVATE cxx_std_20)
target_link_libraries(lsbench-cgal-tracer PRIVATE lsbench::io lsbench::rays CGAL::CGAL)
