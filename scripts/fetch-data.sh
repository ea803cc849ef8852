#!/usr/bin/env bash
# Obtains the animated-mesh sequences famcbench measures (DESIGN.md §12) and
# unpacks each into the git-ignored folder data/<name>/ (one file per frame).
#
#   scripts/fetch-data.sh [NAME...]     names: chicken cow dance horse-gallop crane faerie fbx-skeleton
#                                        (no name: all of them)
# Sources, in order:
#   1. $FAMC_DATA_DIR, a folder holding the packed files (*.objseq.tar.xz, faerie.md2)
#   2. ../shared/data beside the checkout (the team's machines and CI)
#   3. download: the OBJ sequences from CraGL/Hyperspectral-Inverse-Skinning on
#      GitHub at a pinned commit (folder models/<name>/); faerie and
#      fbx-skeleton (FBX/animation_with_skeleton.fbx, a skinned FBX character
#      rig) from Debian's assimp-testmodels package: its installed file when
#      the package is installed (scripts/install-deps.sh installs it), else
#      apt-get download of the package
# Verification: the sha256 of a packed archive as listed in ../shared/data/README.md,
# and in every case the per-frame sha256 manifest committed in scripts/manifests/.
# A sequence that is already unpacked and matches its manifest is left alone.
# Unpacking goes to a temporary folder that is renamed only once verified.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DATA="${FAMC_DATA_OUT:-$ROOT/data}"
MANIFESTS="$ROOT/scripts/manifests"
COMMIT=c9ae7ad0b7cbab3c8c4cbdbe42fc179de545e0d5
RAW_BASE="https://raw.githubusercontent.com/CraGL/Hyperspectral-Inverse-Skinning/$COMMIT/models"
ALL=(chicken cow dance horse-gallop crane faerie fbx-skeleton)
MODELS=/usr/share/assimp/models  # assimp-testmodels' installed files

die() { echo "fetch-data: error: $*" >&2; exit 1; }

# name -> packed file, folder in the archive / repository, archive sha256
archive_of() {
  case "$1" in
    chicken) echo "chickenCrossing.objseq.tar.xz chickenCrossing ab67e4830b98427993df4b555358ca3717b550d9354f35daffb74ff6ec72b8d2" ;;
    cow) echo "pcow.objseq.tar.xz pcow d7322421cfbfcaaa3aab225a543de4174b301ace7ef4adb74edc011d7d7d59f4" ;;
    dance) echo "pdance.objseq.tar.xz pdance bf3e60958e1efaa0da3012bacfe7f72991fcfa5ead79b36ef975726961ca0776" ;;
    horse-gallop) echo "horse-gallop.objseq.tar.xz horse-gallop 5c5c9ca6970cd82f56b4ac28ebc189eebe87c8a2f1a65665ccc1d89cbaae2b77" ;;
    crane) echo "crane.objseq.tar.xz crane 07c1e7241ac19fae8b12b40ab17b38b6cbb9c9ad1787d491a2bb374827a5a43c" ;;
    faerie) echo "faerie.md2 - 269c88ae49b744d571941ed6065fc8de598954d20fee5d532e8b12790daec779" ;;
    fbx-skeleton) echo "animation_with_skeleton.fbx - eb4d07ccc536aff6c7f8c1ecae82c171719b32115d4d4c30ed0be32eb7ab89e3" ;;
    *) return 1 ;;
  esac
}

verified() {  # verified DIR NAME: every manifest file present with its hash, nothing missing
  local dir=$1 name=$2
  [ -d "$dir" ] || return 1
  (cd "$dir" && sha256sum --quiet --strict -c "$MANIFESTS/$name.sha256" >/dev/null 2>&1)
}

local_sources() {
  [ -n "${FAMC_DATA_DIR:-}" ] && echo "$FAMC_DATA_DIR"
  [ -d "$ROOT/../shared/data" ] && echo "$ROOT/../shared/data"
  return 0
}

fetch_local() {  # fetch_local NAME TMPDIR -> 0 if unpacked from a local folder
  local name=$1 tmp=$2 file folder sum src
  read -r file folder sum < <(archive_of "$name")
  while read -r src; do
    [ -n "$src" ] && [ -f "$src/$file" ] || continue
    echo "fetch-data: $name: from $src/$file"
    local got
    got=$(sha256sum "$src/$file" | cut -d' ' -f1)
    [ "$got" = "$sum" ] || die "$src/$file: sha256 $got, expected $sum"
    if [ "$folder" = - ]; then
      cp "$src/$file" "$tmp/"
      [ -f "$src/faerie-source.txt" ] && [ "$name" = faerie ] && cp "$src/faerie-source.txt" "$tmp/"
    else
      tar -xJf "$src/$file" -C "$tmp" --strip-components=1 "$folder" \
        || die "$src/$file: cannot unpack"
    fi
    return 0
  done < <(local_sources)
  return 1
}

fetch_download() {  # fetch_download NAME TMPDIR
  local name=$1 tmp=$2 file folder sum frame
  read -r file folder sum < <(archive_of "$name")
  if [ "$name" = fbx-skeleton ]; then
    local rel=FBX/animation_with_skeleton.fbx
    if [ -f "$MODELS/$rel" ]; then
      echo "fetch-data: $name: from $MODELS/$rel (Debian package assimp-testmodels)"
      cp "$MODELS/$rel" "$tmp/" || return 1
    else
      command -v apt-get >/dev/null || return 1
      echo "fetch-data: $name: downloading Debian package assimp-testmodels"
      (cd "$tmp" && apt-get download -qq assimp-testmodels >/dev/null 2>&1) || return 1
      dpkg-deb -x "$tmp"/assimp-testmodels_*.deb "$tmp/pkg" || return 1
      cp "$tmp/pkg$MODELS/$rel" "$tmp/" || return 1
      rm -rf "$tmp/pkg" "$tmp"/assimp-testmodels_*.deb
    fi
    local got
    got=$(sha256sum "$tmp/$file" | cut -d' ' -f1)
    [ "$got" = "$sum" ] || die "$name: $file has sha256 $got, expected $sum"
    return 0
  fi
  if [ "$name" = faerie ]; then
    command -v apt-get >/dev/null || return 1
    echo "fetch-data: faerie: downloading Debian package assimp-testmodels"
    (cd "$tmp" && apt-get download -qq assimp-testmodels >/dev/null 2>&1) || return 1
    dpkg-deb -x "$tmp"/assimp-testmodels_*.deb "$tmp/pkg" || return 1
    cp "$tmp/pkg/usr/share/assimp/models/MD2/faerie.md2" "$tmp/" || return 1
    cp "$tmp/pkg/usr/share/assimp/models/MD2/faerie-source.txt" "$tmp/" 2>/dev/null || true
    rm -rf "$tmp/pkg" "$tmp"/assimp-testmodels_*.deb
    return 0
  fi
  command -v curl >/dev/null || return 1
  echo "fetch-data: $name: downloading $(wc -l < "$MANIFESTS/$name.sha256") frames of models/$folder at $COMMIT"
  while read -r _ frame; do
    curl -fsSL --retry 2 --connect-timeout 10 -o "$tmp/$frame" "$RAW_BASE/$folder/$frame" || return 1
  done < "$MANIFESTS/$name.sha256"
  return 0
}

names=("$@")
[ ${#names[@]} -gt 0 ] || names=("${ALL[@]}")
mkdir -p "$DATA"
for name in "${names[@]}"; do
  archive_of "$name" >/dev/null || { echo "fetch-data: error: unknown sequence '$name' (known: ${ALL[*]})" >&2; exit 2; }
  target="$DATA/$name"
  if verified "$target" "$name"; then
    echo "fetch-data: $name: present and verified ($target)"
    continue
  fi
  tmp="$DATA/.tmp-$name-$$"
  rm -rf "$tmp"; mkdir -p "$tmp"
  trap 'rm -rf "$tmp"' EXIT
  if ! fetch_local "$name" "$tmp"; then
    fetch_download "$name" "$tmp" || {
      rm -rf "$tmp"
      die "$name: no source reachable (set FAMC_DATA_DIR to a folder with the packed files, put them in ../shared/data, or allow downloads)"
    }
  fi
  # Frame files must match the committed manifest exactly; the source's licence/provenance notes may come along.
  verified "$tmp" "$name" || { rm -rf "$tmp"; die "$name: unpacked files do not match scripts/manifests/$name.sha256"; }
  rm -rf "$target"
  mv "$tmp" "$target"
  trap - EXIT
  echo "fetch-data: $name: ready in $target"
done
