#!/usr/bin/env bash
# Installs the Debian packages famcbench needs, only those that are missing.
# Idempotent: a second run installs nothing and exits 0.
# Runs as root, or through sudo when that is available.
#
#   scripts/install-deps.sh          what building, sweeping and plotting need
#   scripts/install-deps.sh --fuzz   also clang and its libFuzzer runtime (scripts/fuzz.sh)
#   scripts/install-deps.sh --slurm  also Slurm (slurmctld, slurmd, sbatch) and munge, for
#                                    `famcbench slurm` and scripts/test-slurm.sh
# (options combine: --fuzz --slurm)
set -euo pipefail

PACKAGES=(
  cmake g++ make pkg-config
  # the compiler cache: a build in a fresh clone (the tests', CI's) reuses
  # the objects of earlier builds (scripts/test.sh, fuzz.sh)
  ccache
  libeigen3-dev nlohmann-json3-dev catch2 libbenchmark-dev libcli11-dev
  libzstd-dev libdraco-dev draco xz-utils tar
  python3-matplotlib python3-numpy python3-pandas
  # famcbench report: its data files (zlib), the pages' libraries, and the
  # browser its tests drive (tests/report)
  zlib1g-dev libjs-three libjs-chart.js chromium chromium-driver python3-selenium
)
for option in "$@"; do
  case "$option" in
    --fuzz) PACKAGES+=(clang libclang-rt-dev) ;;
    # A single-node cluster needs no more: the controller, the node daemon,
    # the client commands (slurm-wlm pulls all three) and munge for their
    # authentication. Nothing is started or configured here.
    --slurm) PACKAGES+=(slurm-wlm munge) ;;
    *) echo "install-deps: error: unknown option '$option' (known: --fuzz, --slurm)" >&2; exit 2 ;;
  esac
done

# Scene assets (issue 21): the glTF and assimp readers, the test models, and
# node + npm for the Khronos glTF validator (install_gltf_validator below).
PACKAGES+=(libtinygltf-dev libassimp-dev assimp-testmodels nodejs)
command -v npm >/dev/null 2>&1 || PACKAGES+=(npm)
# The validator of the .glb writer's test, pinned by tools/gltf-validator's
# package-lock.json (npm ci; node_modules is git-ignored). Skipped when the
# pinned version is already there.
install_gltf_validator() {
  local dir
  dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/tools/gltf-validator"
  local want have
  want=$(node -p "require('$dir/package-lock.json').packages['node_modules/gltf-validator'].version")
  have=$(node -p "require('$dir/node_modules/gltf-validator/package.json').version" 2>/dev/null || true)
  [ "$have" = "$want" ] && return 0
  echo "install-deps: installing the glTF validator $want (npm ci in $dir)"
  npm ci --prefix "$dir" --no-audit --no-fund --loglevel=error >/dev/null \
    || { echo "install-deps: error: npm ci failed in $dir" >&2; exit 1; }
}

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  install_gltf_validator
  exit 0
fi

if [ "$(id -u)" -eq 0 ]; then
  SUDO=()
elif command -v sudo >/dev/null 2>&1; then
  SUDO=(sudo)
else
  echo "install-deps: error: need root or sudo to install: ${missing[*]}" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
if ! "${SUDO[@]}" apt-get update -qq; then
  echo "install-deps: error: apt-get update failed" >&2
  exit 1
fi
if ! "${SUDO[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"; then
  echo "install-deps: error: apt-get install failed for: ${missing[*]}" >&2
  exit 1
fi
install_gltf_validator
echo "install-deps: done"
