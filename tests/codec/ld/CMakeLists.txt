famc_add_test_dir(test_ld famc_ld famc_io)
