#!/usr/bin/env bash
# Build a library of your own run-time selectable models (a drag law, a force, a void
# fraction model) against the solver's model headers, for a case to load with
#   libs ("<DIR>/lib/lib<name>.so");
# in system/controlDict. Usage: scripts/build_models.sh DIR
# DIR holds the sources and Make/files, Make/options as for any OpenFOAM library; in
# them $(STIRTANK_MODELS) is openfoam_solver/stirtankDemModels (its headers: common/,
# dragModels/dragModel, forceModels/forceModel, voidFractionModels/voidFractionModel),
# $(STIRTANK_LIB) holds libstirtankDemModels.so, and Make/files should end with
#   LIB = $(STIRTANK_USER_LIB)/lib<name>
# which is DIR/lib. Needs `make solver` first.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${STIRTANK_BUILD:-$ROOT/build}"
FOAM_SRC_DIR="$BUILD/openfoam-src/OpenFOAM-v1912"
if [ $# -ne 1 ] || [ ! -f "$1/Make/files" ]; then
  echo "usage: $0 DIR (DIR/Make/files must exist)" >&2
  exit 2
fi
DIR="$(cd "$1" && pwd)"
if [ ! -f "$BUILD/lib/libstirtankDemModels.so" ]; then
  echo "[models] $BUILD/lib/libstirtankDemModels.so missing: run 'make solver' first" >&2
  exit 2
fi
export STIRTANK_MODELS="$ROOT/openfoam_solver/stirtankDemModels"
export STIRTANK_LIB="$BUILD/lib" STIRTANK_USER_LIB="$DIR/lib"
mkdir -p "$STIRTANK_USER_LIB"

set +eu
export WM_MPLIB=SYSTEMOPENMPI WM_PROJECT_DIR="$FOAM_SRC_DIR"
# shellcheck disable=SC1091
source "$FOAM_SRC_DIR/etc/bashrc" WM_MPLIB=SYSTEMOPENMPI >/dev/null 2>&1
set -eu

cd "$DIR"
set +e
wmake -s libso 2>&1 | grep -v "^    ln: "
status=${PIPESTATUS[0]}
set -e
if [ "$status" -ne 0 ]; then
  echo "[models] wmake failed in $DIR (status $status)" >&2
  exit "$status"
fi
echo "[models] built $(ls "$STIRTANK_USER_LIB"/*.so | tr '\n' ' ')"
