famc_add_test_dir(test_cli famc_codec nlohmann_json::nlohmann_json)
if(TARGET test_cli)
  add_dependencies(test_cli famcbench)
  # usability_cli_test.cpp checks --version against the project version.
  target_compile_definitions(test_cli PRIVATE FAMC_VERSION="${PROJECT_VERSION}")
endif()
# Fault injection by a full disk: a shell script, since it mounts a tmpfs in a
# private mount namespace (as root) and limits RLIMIT_FSIZE.
add_test(NAME "test_cli:disk full during encode, decode and sweep keeps the old outputs"
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/disk_full_test.sh" "$<TARGET_FILE:famcbench>")
set_tests_properties("test_cli:disk full during encode, decode and sweep keeps the old outputs" PROPERTIES TIMEOUT 900)
