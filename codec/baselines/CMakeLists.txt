# Baseline coders (issue 6): what a practitioner would use instead of FAMC.
# Kept free of famc_pipeline (which links this library and registers the
# coders), so the encoders and decoders take and return plain types.
famc_add_library(famc_baselines famc_mesh famc_keyframe famc_entropy famc_linalg
                 zstd::libzstd_shared draco::draco)
