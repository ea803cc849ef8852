famc_add_library(famc_residual famc_signal famc_rate famc_linalg famc_entropy famc_mesh OpenMP::OpenMP_CXX)

# lift-opt's generalized-Gaussian quantizer tables, computed once when the
# project is built (by the same code, codec/rate/gg_model.cc) instead of in
# every encoding process: tools/gg_tables_gen.cc writes them as exact C++ arrays.
add_executable(famc_gg_tables_gen tools/gg_tables_gen.cc "${PROJECT_SOURCE_DIR}/codec/rate/gg_model.cc")
target_link_libraries(famc_gg_tables_gen PRIVATE famc_options famc_core Eigen3::Eigen OpenMP::OpenMP_CXX)
set(famc_generated "${CMAKE_CURRENT_BINARY_DIR}/generated")
set(famc_gg_tables "${famc_generated}/codec/residual/lift_opt_gg_tables.inc")
add_custom_command(
  OUTPUT "${famc_gg_tables}"
  COMMAND "${CMAKE_COMMAND}" -E make_directory "${famc_generated}/codec/residual"
  COMMAND famc_gg_tables_gen "${famc_gg_tables}"
  DEPENDS famc_gg_tables_gen
  COMMENT "Tabulating lift-opt's GG quantizer curves"
  VERBATIM)
target_sources(famc_residual PRIVATE "${famc_gg_tables}")
target_include_directories(famc_residual PRIVATE "${famc_generated}")
