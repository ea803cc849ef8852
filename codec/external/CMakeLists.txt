# External codecs: commands the user gives, run without a shell
# (docs/external_codecs.md). Depends on core, mesh and io only; the coder
# that wraps it (codec/pipeline/external_coder.h) is registered by pipeline.
famc_add_library(famc_external famc_io famc_mesh famc_core)
