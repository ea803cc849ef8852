# Signals along time, shared by the motion side information (codec/skinning)
# and the residual coders (codec/residual, codec/ld): the block type, the
# DCT and (4,2) lifting transforms, the quantizers, and the entropy coding of
# coefficient levels.
famc_add_library(famc_signal famc_entropy famc_mesh OpenMP::OpenMP_CXX)
