# Tests mirror the tree (STYLE.md lesson 14): one Catch2 executable per stage.
add_library(famc_catch_main STATIC catch_main.cpp)
target_link_libraries(famc_catch_main PUBLIC Catch2::Catch2 famc_options)

add_subdirectory(codec/core)
add_subdirectory(codec/mesh)
add_subdirectory(codec/io)
add_subdirectory(codec/entropy)
add_subdirectory(codec/metrics)
add_subdirectory(codec/pipeline)
add_subdirectory(bench/runner)
add_subdirectory(bench/cli)
