famc_add_library(famc_core)
