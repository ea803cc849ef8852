famc_add_library(famc_ld famc_residual famc_entropy famc_mesh OpenMP::OpenMP_CXX)
