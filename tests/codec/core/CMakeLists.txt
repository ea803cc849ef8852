famc_add_test_dir(test_core famc_core OpenMP::OpenMP_CXX)
