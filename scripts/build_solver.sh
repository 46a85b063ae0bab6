#!/usr/bin/env bash
# Build stirtankDemFoam with wmake against Debian's OpenFOAM libraries and the
# headers prepared by scripts/toolchain.sh. Output: build/lib/libstirtankDemModels.so
# (the run-time selectable drag, force and void-fraction models; a case can also load it,
# or a library of its own models, with controlDict's libs (...)) and
# build/bin/stirtankDemFoam, which links it (rpath $ORIGIN/../lib: keep bin/ and lib/
# side by side when copying the solver).
set -euo pipefail
# shellcheck source=wmake_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/wmake_env.sh"
export STIRTANK_BIN="$BUILD/bin" STIRTANK_LIB="$BUILD/lib"
mkdir -p "$STIRTANK_BIN" "$STIRTANK_LIB"

if [ ! -f "$BUILD/openfoam-src/.prepared" ]; then
  echo "[solver] OpenFOAM headers not prepared: run 'make toolchain' first" >&2
  exit 2
fi

foam_env
run_wmake solver "$ROOT/openfoam_solver/stirtankDemModels" libso
echo "[solver] built $STIRTANK_LIB/libstirtankDemModels.so"
run_wmake solver "$ROOT/openfoam_solver/stirtankDemFoam"
echo "[solver] built $STIRTANK_BIN/stirtankDemFoam"
