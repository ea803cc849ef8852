# Helpers shared by every folder's CMakeLists.txt. Flags go on targets, never
# on CMAKE_CXX_FLAGS (STYLE.md lesson 15).

include(GNUInstallDirs)

# famc_export(TARGET): TARGET goes into the installed package
# (cmake/FamcInstall.cmake, docs/library.md) as famcbench::<TARGET without
# its famc_ prefix>, and the same name is an alias in this build.
function(famc_export target)
  string(REGEX REPLACE "^famc_" "" export_name "${target}")
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
  add_library(famcbench::${export_name} ALIAS ${target})
  set_property(GLOBAL APPEND PROPERTY FAMC_EXPORTED_TARGETS ${target})
endfunction()

# famc_options: an interface target carrying warnings and sanitizer flags.
# Includes are project-root relative ("codec/core/status.h"): the source tree
# here, <prefix>/include/famcbench once installed. The warnings are ours
# only; the sanitizer flags travel with the installed targets, since a
# program linking sanitized static libraries must be built with them too.
add_library(famc_options INTERFACE)
target_compile_options(famc_options INTERFACE "$<BUILD_INTERFACE:-Wall;-Wextra>")
target_include_directories(famc_options INTERFACE "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>"
                                                  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/famcbench>")
famc_export(famc_options)
if(FAMC_SANITIZE)
  target_compile_options(famc_options INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(famc_options INTERFACE -fsanitize=address,undefined)
endif()
if(FAMC_FUZZ)  # coverage instrumentation for libFuzzer; fuzz/ links the fuzzer's main
  target_compile_options(famc_options INTERFACE -fsanitize=fuzzer-no-link)
endif()

# famc_add_library(NAME DEPS...): a static library of every .cc in the
# calling folder, linked to the given famc libraries; the folder's headers
# are its installed headers (famc_export).
function(famc_add_library name)
  file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
  file(GLOB headers CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.h")
  if(srcs)
    add_library(${name} STATIC ${srcs})
    set(scope PUBLIC)
  else()  # a stage whose sources are not written yet
    add_library(${name} INTERFACE)
    set(scope INTERFACE)
  endif()
  target_link_libraries(${name} ${scope} famc_options ${ARGN})
  if(headers)
    target_sources(${name} ${scope} FILE_SET HEADERS BASE_DIRS "${PROJECT_SOURCE_DIR}" FILES ${headers})
  endif()
  famc_export(${name})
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
  # famc_test_paths.h (tests/CMakeLists.txt): FAMC_DATA_DIR, FAMC_SOURCE_DIR
  # and FAMC_CLI_PATH for the test files that include it.
  target_include_directories(${name} PRIVATE "${PROJECT_BINARY_DIR}/generated")
  # --warn NoTests: a CTest name that matches no test case (CTest splits names
  # at ';') fails instead of passing with nothing run.
  catch_discover_tests(${name} TEST_PREFIX "${name}:" EXTRA_ARGS --warn NoTests PROPERTIES TIMEOUT 900)
endfunction()
