# The codec, one library per pipeline stage (STYLE.md "The house");
# dependencies point one way: core <- mesh <- stages <- pipeline.
add_subdirectory(core)
add_subdirectory(linalg)
add_subdirectory(mesh)
add_subdirectory(io)
add_subdirectory(entropy)
add_subdirectory(metrics)
add_subdirectory(signal)
add_subdirectory(keyframe)
add_subdirectory(segmentation)
add_subdirectory(skinning)
add_subdirectory(rate)
add_subdirectory(residual)
add_subdirectory(ld)
add_subdirectory(baselines)
add_subdirectory(external)
add_subdirectory(pipeline)

# The codec as one target.
add_library(famc_codec INTERFACE)
target_link_libraries(famc_codec INTERFACE
  famc_core famc_linalg famc_mesh famc_io famc_entropy famc_metrics famc_signal famc_keyframe
  famc_segmentation famc_skinning famc_rate famc_residual famc_ld famc_baselines famc_external famc_pipeline)
famc_export(famc_codec)  # famcbench::codec (docs/library.md)
