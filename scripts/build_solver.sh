#!/usr/bin/env bash
# Build stirtankDemFoam with wmake against Debian's OpenFOAM libraries and the
# headers prepared by scripts/toolchain.sh. Output: build/lib/libstirtankDemModels.so
# (the run-time selectable drag, force and void-fraction models; a case can also load it,
# or a library of its own models, with controlDict's libs (...)) and
# build/bin/stirtankDemFoam, which links it (rpath $ORIGIN/../lib: keep bin/ and lib/
# side by side when copying the solver).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${STIRTANK_BUILD:-$ROOT/build}"
FOAM_SRC_DIR="$BUILD/openfoam-src/OpenFOAM-v1912"
export STIRTANK_BIN="$BUILD/bin" STIRTANK_LIB="$BUILD/lib"
mkdir -p "$STIRTANK_BIN" "$STIRTANK_LIB"

if [ ! -f "$BUILD/openfoam-src/.prepared" ]; then
  echo "[solver] OpenFOAM headers not prepared: run 'make toolchain' first" >&2
  exit 2
fi

set +eu
export WM_MPLIB=SYSTEMOPENMPI WM_PROJECT_DIR="$FOAM_SRC_DIR"
# shellcheck disable=SC1091
source "$FOAM_SRC_DIR/etc/bashrc" WM_MPLIB=SYSTEMOPENMPI >/dev/null 2>&1
set -eu

build() {  # build() DIR TARGET: wmake TARGET in openfoam_solver/DIR
  cd "$ROOT/openfoam_solver/$1"
  set +e
  wmake -s $2 2>&1 | grep -v "^    ln: "
  local status=${PIPESTATUS[0]}
  set -e
  if [ "$status" -ne 0 ]; then
    echo "[solver] wmake failed in openfoam_solver/$1 (status $status)" >&2
    exit "$status"
  fi
}
build stirtankDemModels libso
echo "[solver] built $STIRTANK_LIB/libstirtankDemModels.so"
build stirtankDemFoam ""
echo "[solver] built $STIRTANK_BIN/stirtankDemFoam"
