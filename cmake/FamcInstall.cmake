# `cmake --install`: the codec and runner libraries, their headers, the
# famcbench tool and the CMake package (docs/library.md):
#
#   <prefix>/include/famcbench/codec/..., bench/runner/...   headers, project-root relative
#   <prefix>/lib/libfamc_*.a                                  every famc_* library (they link each other)
#   <prefix>/lib/cmake/famcbench/famcbenchConfig.cmake        find_package(famcbench CONFIG)
#   <prefix>/bin/famcbench                                    the command-line tool
#
# The imported targets are famcbench::<library without famc_> (famc_export in
# FamcTargets.cmake); the documented ones are famcbench::codec (every codec
# stage) and famcbench::runner (configs, sweeps, results).
include(CMakePackageConfigHelpers)

set(FAMC_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/famcbench")
get_property(famc_exported GLOBAL PROPERTY FAMC_EXPORTED_TARGETS)
install(TARGETS ${famc_exported} EXPORT famcbenchTargets
        ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
        FILE_SET HEADERS DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/famcbench")
install(EXPORT famcbenchTargets NAMESPACE famcbench:: DESTINATION "${FAMC_INSTALL_CMAKEDIR}")
install(TARGETS famcbench RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
# famcbench report's pages, found beside the binary (bench/cli/report_command.cc).
install(DIRECTORY "${PROJECT_SOURCE_DIR}/report/web/" DESTINATION "${CMAKE_INSTALL_DATADIR}/famcbench/report-web")

configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/famcbenchConfig.cmake.in"
                              "${PROJECT_BINARY_DIR}/famcbenchConfig.cmake"
                              INSTALL_DESTINATION "${FAMC_INSTALL_CMAKEDIR}")
# 0.x: a minor version may change the API (docs/library.md, "Stability").
write_basic_package_version_file("${PROJECT_BINARY_DIR}/famcbenchConfigVersion.cmake"
                                 VERSION "${PROJECT_VERSION}" COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/famcbenchConfig.cmake" "${PROJECT_BINARY_DIR}/famcbenchConfigVersion.cmake"
        DESTINATION "${FAMC_INSTALL_CMAKEDIR}")
