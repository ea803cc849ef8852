famc_add_library(famc_segmentation famc_mesh OpenMP::OpenMP_CXX)
