cmake_minimum_required(VERSION 3.20)
project(lsbench VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LSB_NATIVE "Optimise for the host CPU (-march=native)" ON)
option(LSB_TESTS "Build the GoogleTest suites" ON)
option(LSB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LSB_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# No fused multiply-add contraction: the watertight intersector's edge functions must round
# the same way in every triangle and in every structure's inlined copy (bit-exact results).
add_compile_options(-ffp-contract=off)
if(LSB_NATIVE)
  add_compile_options(-march=native)
endif()
if(LSB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every dependency comes from Debian's packages; scripts/setup installs them.
macro(lsb_require pkg debian)
  find_package(${pkg} ${ARGN} QUIET)
  if(NOT ${pkg}_FOUND)
    message(FATAL_ERROR "lsbench needs ${pkg}: install it with 'apt-get install ${debian}' (or run scripts/setup)")
  endif()
endmacro()
lsb_require(embree libembree-dev 3)
lsb_require(TBB libtbb-dev)
lsb_require(fmt libfmt-dev)
lsb_require(tinyobjloader libtinyobjloader-dev)
lsb_require(CLI11 libcli11-dev)
lsb_require(ZLIB zlib1g-dev)
lsb_require(benchmark libbenchmark-dev)
find_package(Threads REQUIRED)

# Where the bundled scenes live unless LSB_SCENE_DIR says otherwise at run time.
set(LSB_DEFAULT_SCENE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/scenes")

add_subdirectory(harness/core)
add_subdirectory(harness/io)
add_subdirectory(rays)
add_subdirectory(baselines)
add_subdirectory(linespace)
add_subdirectory(harness)

if(LSB_TESTS)
  lsb_require(GTest libgtest-dev)
  enable_testing()
  add_subdirectory(tests)
endif()
