# Sourced by scripts/test.sh and fuzz.sh (with ROOT set): when the
# machine has ccache (scripts/install-deps.sh installs it), LAUNCHER holds
# the CMake option that compiles through it, else nothing. Paths under the
# clone are hashed relative to it and the working directory is left out of
# the hash, so a fresh clone elsewhere (CI's) reuses the objects of earlier
# builds; a translation unit whose text names the clone's path (the tests'
# FAMC_SOURCE_DIR, FAMC_DATA_DIR, FAMC_CLI_PATH) still compiles anew there.
LAUNCHER=()
if command -v ccache >/dev/null 2>&1; then
  LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="$ROOT" CCACHE_NOHASHDIR=true
fi
