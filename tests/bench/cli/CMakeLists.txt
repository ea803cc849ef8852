famc_add_test_dir(test_cli famc_codec nlohmann_json::nlohmann_json)
if(TARGET test_cli)
  add_dependencies(test_cli famcbench)
endif()
