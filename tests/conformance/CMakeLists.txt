# The conformance suite (every registered coder, through the registry) and
# the golden-stream writer (scripts/make-goldens.sh).
add_library(famc_conformance_support STATIC golden.cc zero_residual_coder.cc)
target_link_libraries(famc_conformance_support PUBLIC famc_codec famc_runner Catch2::Catch2)
famc_add_test_dir(test_conformance famc_conformance_support nlohmann_json::nlohmann_json)
add_executable(famc_make_goldens make_goldens.cc)
target_link_libraries(famc_make_goldens PRIVATE famc_conformance_support nlohmann_json::nlohmann_json)
