famc_add_library(famc_skinning famc_segmentation famc_signal famc_entropy famc_mesh OpenMP::OpenMP_CXX)
# As in codec/segmentation: the per-vertex solves are hot even in tests.
target_compile_options(famc_skinning PRIVATE $<$<CONFIG:Debug>:-O1>)
