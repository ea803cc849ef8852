# Helpers shared by every folder's CMakeLists.txt. Flags go on targets, never
# on CMAKE_CXX_FLAGS (STYLE.md lesson 15).

# famc_options: an interface target carrying warnings and sanitizer flags.
add_library(famc_options INTERFACE)
target_compile_options(famc_options INTERFACE -Wall -Wextra)
target_include_directories(famc_options INTERFACE "${PROJECT_SOURCE_DIR}")
if(FAMC_SANITIZE)
  target_compile_options(famc_options INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(famc_options INTERFACE -fsanitize=address,undefined)
endif()
if(FAMC_FUZZ)  # coverage instrumentation for libFuzzer; fuzz/ links the fuzzer's main
  target_compile_options(famc_options INTERFACE -fsanitize=fuzzer-no-link)
endif()

# famc_add_library(NAME DEPS...): a static library of every .cc in the
# calling folder, linked to the given famc libraries.
function(famc_add_library name)
  file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
  if(srcs)
    add_library(${name} STATIC ${srcs})
    target_link_libraries(${name} PUBLIC famc_options ${ARGN})
  else()  # a stage whose sources are not written yet
    add_library(${name} INTERFACE)
    target_link_libraries(${name} INTERFACE famc_options ${ARGN})
  endif()
endfunction()

# famc_add_test_dir(NAME DEPS...): one Catch2 executable from every
# *_test.cpp in the calling folder, registered with CTest per test case.
function(famc_add_test_dir name)
  file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
  if(NOT srcs)
    return()
  endif()
  add_executable(${name} ${srcs})
  target_link_libraries(${name} PRIVATE famc_catch_main ${ARGN})
  target_compile_definitions(${name} PRIVATE
    FAMC_DATA_DIR="${FAMC_DATA_DIR}"
    FAMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FAMC_CLI_PATH="$<TARGET_FILE:famcbench>")
  # --warn NoTests: a CTest name that matches no test case (CTest splits names
  # at ';') fails instead of passing with nothing run.
  catch_discover_tests(${name} TEST_PREFIX "${name}:" EXTRA_ARGS --warn NoTests PROPERTIES TIMEOUT 900)
endfunction()
