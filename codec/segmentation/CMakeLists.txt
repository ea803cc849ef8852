famc_add_library(famc_segmentation famc_mesh OpenMP::OpenMP_CXX)
# The merge loop and the 4x4 solves are hot even in tests: optimise them a
# little in Debug too, so the ASan test suite stays within its time budget.
target_compile_options(famc_segmentation PRIVATE $<$<CONFIG:Debug>:-O1>)
