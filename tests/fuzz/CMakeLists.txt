# libFuzzer targets (LSB_FUZZ=ON, clang): each hands arbitrary bytes to one real parser and
# accepts only InputError as a failure. scripts/fuzz builds and runs them; seeds in corpus/.
# The top-level CMakeLists instruments the libraries with -fsanitize=fuzzer-no-link,address,undefined.

# Instrumented tinyobjloader for fuzz_obj (see tinyobjloader_impl.cpp).
add_library(lsb_fuzz_tinyobjloader OBJECT tinyobjloader_impl.cpp)
target_include_directories(lsb_fuzz_tinyobjloader PRIVATE
                           $<TARGET_PROPERTY:tinyobjloader::tinyobjloader,INTERFACE_INCLUDE_DIRECTORIES>)
# Recoverable, so that the third-party findings listed in tests/sanitizers/ubsan.supp can be
# suppressed there; with halt_on_error=1 every other report still stops the fuzzer.
target_compile_options(lsb_fuzz_tinyobjloader PRIVATE -fsanitize-recover=undefined)

set(LSB_FUZZ_TARGETS fuzz_ply fuzz_obj fuzz_gzip fuzz_batch fuzz_hits fuzz_scene_trace fuzz_update)
foreach(target ${LSB_FUZZ_TARGETS})
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_ply PRIVATE lsb_io)
target_link_libraries(fuzz_obj PRIVATE lsb_io lsb_fuzz_tinyobjloader)
target_link_libraries(fuzz_gzip PRIVATE lsb_io)
target_link_libraries(fuzz_batch PRIVATE lsb_rays ZLIB::ZLIB)
target_link_libraries(fuzz_hits PRIVATE lsb_rays ZLIB::ZLIB)
# The whole path: a scene file to built structures and traced rays, against the brute force.
target_link_libraries(fuzz_scene_trace PRIVATE lsb_io lsb_fuzz_tinyobjloader lsb_linespace lsb_baselines)
# Updates in place: moves the input chooses, every step against a set-up, a rebuild and the brute force.
target_link_libraries(fuzz_update PRIVATE lsb_linespace lsb_baselines)
add_custom_target(fuzz_targets DEPENDS ${LSB_FUZZ_TARGETS})
