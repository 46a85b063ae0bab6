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
# shellcheck source=wmake_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/wmake_env.sh"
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

foam_env
run_wmake models "$DIR" libso
echo "[models] built $(ls "$STIRTANK_USER_LIB"/*.so | tr '\n' ' ')"
