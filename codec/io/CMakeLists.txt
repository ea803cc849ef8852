famc_add_library(famc_io famc_mesh OpenMP::OpenMP_CXX)
