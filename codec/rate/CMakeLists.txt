# Rate models and rate allocation (STYLE.md "The house"): the generalized-
# Gaussian quantizer model (gg_model) and the Lagrangian bit allocation on
# it (bit_allocation). Depends on core only; the residual coders link it.
# gg_model.cc is also compiled into codec/residual's table generator.
famc_add_library(famc_rate famc_core OpenMP::OpenMP_CXX)
