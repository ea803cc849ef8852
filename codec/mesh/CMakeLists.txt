famc_add_library(famc_mesh famc_core Eigen3::Eigen OpenMP::OpenMP_CXX)
