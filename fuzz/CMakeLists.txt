# The libFuzzer targets (docs/fuzzing.md) and the seed writer of their corpora
# (scripts/make-fuzz-corpus.sh). The targets are built only with
# -DFAMC_FUZZ=ON (clang); scripts/fuzz.sh configures and runs them.
add_executable(famc_make_fuzz_seeds make_seeds.cc)
target_link_libraries(famc_make_fuzz_seeds PRIVATE famc_codec)

if(FAMC_FUZZ)
  add_library(famc_fuzz_util STATIC fuzz_util.cc)
  target_link_libraries(famc_fuzz_util PUBLIC famc_core famc_pipeline)
  set(famc_fuzz_targets stream payload pc2 mdd md2 obj partition config results csv gltf ply)
  foreach(target IN LISTS famc_fuzz_targets)
    add_executable(fuzz_${target} ${target}_fuzz.cc)
    target_link_libraries(fuzz_${target} PRIVATE famc_fuzz_util famc_runner famc_codec)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
  list(TRANSFORM famc_fuzz_targets PREPEND fuzz_)
  add_custom_target(fuzz_all DEPENDS ${famc_fuzz_targets})
endif()
