#!/usr/bin/env bash
# Prepare everything the coupled solver needs on a Debian 12 machine, idempotently:
#   1. Debian packages (OpenFOAM v1912 binaries, LIGGGHTS 3.8, Open MPI, gmsh),
#   2. OpenFOAM v1912 headers from Debian's source package of the same version
#      (Debian ships none), prepared with wmake/wmakeLnInclude against /usr/lib.
# Each step leaves a stamp under $BUILD so a second call costs well under a second.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${STIRTANK_BUILD:-$ROOT/build}"
SRC_PARENT="$BUILD/openfoam-src"
FOAM_SRC_DIR="$SRC_PARENT/OpenFOAM-v1912"
PACKAGES=(openfoam libopenfoam liggghts libliggghts-dev libopenmpi-dev openmpi-bin gmsh m4 g++ make flex libglu1-mesa libxcursor1 libxft2 libxinerama1 libegl1 libegl-mesa0 libgl1-mesa-dri slurm-wlm munge iproute2 chromium)
SRC_SUBSET=(META-INFO etc bin wmake
  src/OpenFOAM src/OSspecific src/finiteVolume src/meshTools src/TurbulenceModels
  src/transportModels src/fvOptions src/sampling src/dynamicMesh src/dynamicFvMesh
  src/fileFormats src/surfMesh src/lagrangian/basic src/Pstream src/conversion
  applications/solvers/incompressible/pimpleFoam)

log() { printf '[toolchain] %s\n' "$*"; }
as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }

install_packages() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then log "Debian packages present"; return; fi
  log "installing: ${missing[*]}"
  as_root apt-get update -qq
  DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

fetch_source() {
  local tarball
  tarball=$(ls "$BUILD"/openfoam_1912.*.orig.tar.bz2 2>/dev/null | head -n1 || true)
  if [ -n "$tarball" ]; then return; fi
  local src_list=/etc/apt/sources.list.d/stirtank-debian-src.sources
  if ! grep -rqs "deb-src" /etc/apt/sources.list /etc/apt/sources.list.d/; then
    log "adding a deb-src entry for bookworm main ($src_list)"
    as_root tee "$src_list" >/dev/null <<'SRC'
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: bookworm
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
    as_root apt-get update -qq
  fi
  mkdir -p "$BUILD"
  log "downloading Debian's OpenFOAM source package (same version as the binaries)"
  (cd "$BUILD" && apt-get source --download-only openfoam >/dev/null 2>&1)
}

unpack_source() {
  if [ -f "$SRC_PARENT/.unpacked" ]; then return; fi
  local tarball top
  tarball=$(ls "$BUILD"/openfoam_1912.*.orig.tar.bz2 | head -n1)
  # openfoam_1912.200626.orig.tar.bz2 unpacks into openfoam-OpenFOAM-v1912.200626/
  top=$(basename "$tarball" .orig.tar.bz2); top="openfoam-OpenFOAM-v${top#openfoam_}"
  rm -rf "$SRC_PARENT"; mkdir -p "$SRC_PARENT"
  log "unpacking the header subset of $top"
  tar xjf "$tarball" -C "$SRC_PARENT" "${SRC_SUBSET[@]/#/$top/}"
  mv "$SRC_PARENT/$top" "$FOAM_SRC_DIR"
  touch "$SRC_PARENT/.unpacked"
}

prepare_source() {
  if [ -f "$SRC_PARENT/.prepared" ]; then log "OpenFOAM headers prepared in $FOAM_SRC_DIR"; return; fi
  log "preparing wmake and lnInclude folders"
  (
    set +eu
    export WM_MPLIB=SYSTEMOPENMPI WM_PROJECT_DIR="$FOAM_SRC_DIR"
    # shellcheck disable=SC1091
    source "$FOAM_SRC_DIR/etc/bashrc" WM_MPLIB=SYSTEMOPENMPI >/dev/null 2>&1
    set -e
    cd "$WM_DIR/src" && make -s >/dev/null
    mkdir -p "$WM_PROJECT_DIR/platforms/$WM_OPTIONS"
    ln -sfn /usr/lib "$WM_PROJECT_DIR/platforms/$WM_OPTIONS/lib"
    for d in OpenFOAM OSspecific/POSIX finiteVolume meshTools fvOptions sampling \
             dynamicMesh dynamicFvMesh fileFormats surfMesh lagrangian/basic \
             transportModels/incompressible transportModels/twoPhaseMixture \
             TurbulenceModels/turbulenceModels TurbulenceModels/incompressible; do
      wmakeLnInclude -u "$FOAM_SRC/$d" >/dev/null 2>&1
    done
  )
  touch "$SRC_PARENT/.prepared"
}

install_packages
fetch_source
unpack_source
prepare_source
