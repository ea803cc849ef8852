famc_add_library(famc_metrics famc_mesh OpenMP::OpenMP_CXX)
