# The ground floor: vectors, boxes, rays, the shared intersectors, scenes, the Accel interface,
# exact binning and the one leaf loop.
add_library(lsb_core STATIC scene.cpp leaf_blocks.cpp cache_sim.cpp)
target_include_directories(lsb_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/lsbench>)
# A program built on the installed package compiles the headers' inline kernels as lsbench
# does: no contraction (bit-exact intersectors) and the same ISA.
target_compile_options(lsb_core INTERFACE "$<INSTALL_INTERFACE:-ffp-contract=off;${LSB_ISA_FLAGS}>")
if(LSB_SANITIZE)  # a sanitized package's libraries need the sanitizers' runtime in the program too
  target_compile_options(lsb_core INTERFACE "$<INSTALL_INTERFACE:-fsanitize=address,undefined>")
  target_link_options(lsb_core INTERFACE "$<INSTALL_INTERFACE:-fsanitize=address,undefined>")
endif()
target_compile_features(lsb_core PUBLIC cxx_std_20)
target_link_libraries(lsb_core PUBLIC TBB::tbb)
