#!/usr/bin/env bash
# Build stirtankDemFoam with wmake against Debian's OpenFOAM libraries and the
# headers prepared by scripts/toolchain.sh. Output: build/bin/stirtankDemFoam.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${STIRTANK_BUILD:-$ROOT/build}"
FOAM_SRC_DIR="$BUILD/openfoam-src/OpenFOAM-v1912"
export STIRTANK_BIN="$BUILD/bin"
mkdir -p "$STIRTANK_BIN"

if [ ! -f "$BUILD/openfoam-src/.prepared" ]; then
  echo "[solver] OpenFOAM headers not prepared: run 'make toolchain' first" >&2
  exit 2
fi

set +eu
export WM_MPLIB=SYSTEMOPENMPI WM_PROJECT_DIR="$FOAM_SRC_DIR"
# shellcheck disable=SC1091
source "$FOAM_SRC_DIR/etc/bashrc" WM_MPLIB=SYSTEMOPENMPI >/dev/null 2>&1
set -eu

cd "$ROOT/openfoam_solver/stirtankDemFoam"
set +e
wmake -s 2>&1 | grep -v "^    ln: "
status=${PIPESTATUS[0]}
set -e
if [ "$status" -ne 0 ]; then
  echo "[solver] wmake failed (status $status)" >&2
  exit "$status"
fi
echo "[solver] built $STIRTANK_BIN/stirtankDemFoam"
