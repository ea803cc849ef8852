famc_add_test_dir(test_io famc_io nlohmann_json::nlohmann_json)
