find_package(Threads REQUIRED)
famc_add_library(famc_runner famc_codec nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX Threads::Threads ZLIB::ZLIB)

# Provenance of results files (bench/runner/provenance.h): what built this
# binary. The git commit is read at run time, not here (it would go stale).
# CLI11 is the front end's library, not this one's: its version comes from
# find_package(CLI11) at the top level.
string(TOUPPER "${CMAKE_BUILD_TYPE}" famc_build_type_upper)
set(famc_flags "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${famc_build_type_upper}}")
if(FAMC_SANITIZE)
  string(APPEND famc_flags " -fsanitize=address,undefined")
endif()
string(STRIP "${famc_flags}" famc_flags)
set_source_files_properties(provenance.cc PROPERTIES COMPILE_DEFINITIONS
  "FAMC_PROVENANCE_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\";\
FAMC_PROVENANCE_FLAGS=\"${famc_flags}\";\
FAMC_PROVENANCE_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";\
FAMC_PROVENANCE_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";\
FAMC_PROVENANCE_VERSION=\"${PROJECT_VERSION}\";\
FAMC_PROVENANCE_CLI11_VERSION=\"${CLI11_VERSION}\"")
