# `cmake --install`: the lsbench program, the public headers (core/, io/, rays/, and harness/'s
# registry and command line), the static libraries as the lsbench:: targets of a CMake package,
# and the data an installed lsbench reads (bundled scenes, plans, the Python file module).
# find_package(lsbench) then gives lsbench::core (scenes, the Accel interface), lsbench::io
# (scene loading), lsbench::rays (batch and hit files) and lsbench::harness (the registry and
# lsbench_main, to run lsbench with a structure of one's own; examples/bvh2).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(LSB_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/lsbench)
set(LSB_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/lsbench)

foreach(lib core io rays baselines linespace harness)
  set_target_properties(lsb_${lib} PROPERTIES EXPORT_NAME ${lib})
endforeach()
install(TARGETS lsb_core lsb_io lsb_rays lsb_baselines lsb_linespace lsb_harness EXPORT lsbenchTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS lsbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(layer core io rays)
  file(GLOB headers ${PROJECT_SOURCE_DIR}/${layer}/*.h)
  install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lsbench/${layer})
endforeach()
install(FILES ${PROJECT_SOURCE_DIR}/harness/registry.h ${PROJECT_SOURCE_DIR}/harness/cli.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lsbench/harness)
install(EXPORT lsbenchTargets NAMESPACE lsbench:: DESTINATION ${LSB_INSTALL_CMAKEDIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/lsbenchConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/lsbenchConfig.cmake INSTALL_DESTINATION ${LSB_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/lsbenchConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/lsbenchConfig.cmake ${PROJECT_BINARY_DIR}/lsbenchConfigVersion.cmake
        DESTINATION ${LSB_INSTALL_CMAKEDIR})

file(GLOB LSB_SCENE_FILES ${PROJECT_SOURCE_DIR}/scenes/*)
install(FILES ${LSB_SCENE_FILES} DESTINATION ${LSB_INSTALL_DATADIR}/scenes)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/harness/plans/ DESTINATION ${LSB_INSTALL_DATADIR}/plans)
install(FILES ${PROJECT_SOURCE_DIR}/python/lsbench_files.py DESTINATION ${LSB_INSTALL_DATADIR}/python)
install(FILES ${PROJECT_SOURCE_DIR}/HARNESS.md ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
