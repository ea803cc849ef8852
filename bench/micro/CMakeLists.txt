# bench_micro: Google Benchmark micro-benchmarks, one file per unit.
file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc")
add_executable(bench_micro ${srcs})
target_link_libraries(bench_micro PRIVATE famc_runner famc_codec famc_ld benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(bench_micro PRIVATE FAMC_DATA_DIR="${FAMC_DATA_DIR}")
