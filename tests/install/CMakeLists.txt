# The installed package (docs/library.md): `cmake --install` of this build
# into a temporary prefix, then examples/custom_coder configured, built and
# run against it OUT OF TREE (its own find_package(famcbench CONFIG)),
# and its results file checked (install_test.cmake). The example is built
# with this build's compiler, launcher, build type and flags, so a sanitized
# build checks that the exported targets carry the sanitizer flags.
string(TOUPPER "${CMAKE_BUILD_TYPE}" famc_config_upper)
set(famc_install_test "test_install:the installed package builds examples/custom_coder out of tree, and its coder sweeps beside lift and quant-zstd")
add_test(NAME "${famc_install_test}"
         COMMAND "${CMAKE_COMMAND}"
                 "-DFAMC_BUILD_DIR=${PROJECT_BINARY_DIR}"
                 "-DFAMC_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work"
                 "-DFAMC_EXAMPLE_DIR=${PROJECT_SOURCE_DIR}/examples/custom_coder"
                 "-DFAMC_CXX_COMPILER=${CMAKE_CXX_COMPILER}"
                 "-DFAMC_CXX_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
                 "-DFAMC_BUILD_TYPE=${CMAKE_BUILD_TYPE}"
                 "-DFAMC_CXX_FLAGS=${CMAKE_CXX_FLAGS}"
                 "-DFAMC_CXX_FLAGS_CONFIG=${CMAKE_CXX_FLAGS_${famc_config_upper}}"
                 -P "${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake")
set_tests_properties("${famc_install_test}" PROPERTIES TIMEOUT 900)
