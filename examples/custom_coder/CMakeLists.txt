# examples/custom_coder: a program built OUT OF TREE against an installed
# famcbench (docs/library.md). Not part of famcbench's own build; the test
# suite builds it against a temporary install (tests/install/).
#
#   cmake --install build --prefix /tmp/famc
#   cmake -S examples/custom_coder -B /tmp/cc -DCMAKE_PREFIX_PATH=/tmp/famc
#   cmake --build /tmp/cc && /tmp/cc/custom_coder_sweep examples/custom_coder/sweep.json /tmp/cc/out
cmake_minimum_required(VERSION 3.25)
project(famcbench_custom_coder LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(famcbench 0.1 REQUIRED CONFIG)

add_executable(custom_coder_sweep main.cc uniform_quant_coder.cc)
target_link_libraries(custom_coder_sweep PRIVATE famcbench::runner famcbench::codec)
target_compile_options(custom_coder_sweep PRIVATE -Wall -Wextra)
