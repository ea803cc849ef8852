famc_add_library(famc_residual famc_entropy famc_mesh OpenMP::OpenMP_CXX)
