#!/usr/bin/env bash
# Installs the Debian packages famcbench needs, only those that are missing.
# Idempotent: a second run installs nothing and exits 0.
# Runs as root, or through sudo when that is available.
#
#   scripts/install-deps.sh          what building, sweeping and plotting need
#   scripts/install-deps.sh --fuzz   also clang and its libFuzzer runtime (scripts/fuzz.sh)
set -euo pipefail

PACKAGES=(
  cmake g++ make pkg-config
  libeigen3-dev nlohmann-json3-dev catch2 libbenchmark-dev libcli11-dev
  libzstd-dev libdraco-dev draco xz-utils tar
  python3-matplotlib python3-numpy python3-pandas
  # famcbench report: its data files (zlib), the pages' libraries, and the
  # browser its tests drive (tests/report)
  zlib1g-dev libjs-three libjs-chart.js chromium chromium-driver python3-selenium
)
case "${1:-}" in
  "") ;;
  --fuzz) PACKAGES+=(clang libclang-rt-dev) ;;
  *) echo "install-deps: error: unknown option '$1' (known: --fuzz)" >&2; exit 2 ;;
esac

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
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
echo "install-deps: done"
