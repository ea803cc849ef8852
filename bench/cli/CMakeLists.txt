# The famcbench command-line tool: main.cc plus one file per subcommand.
file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
add_executable(famcbench ${srcs})
target_link_libraries(famcbench PRIVATE famc_runner famc_codec CLI11::CLI11 nlohmann_json::nlohmann_json)
# --version prints the project version (cli_util.cc VersionText).
target_compile_definitions(famcbench PRIVATE FAMC_VERSION="${PROJECT_VERSION}")
# report's pages (bench/cli/report_command.cc WebDir): the source tree's, unless installed beside the binary.
target_compile_definitions(famcbench PRIVATE FAMC_REPORT_SOURCE_WEB_DIR="${PROJECT_SOURCE_DIR}/report/web")
