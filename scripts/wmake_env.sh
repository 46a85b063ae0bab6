# Sourced by build_solver.sh and build_models.sh: the OpenFOAM v1912 environment of the
# header tree scripts/toolchain.sh prepares, and one wmake call that fails loudly.
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${STIRTANK_BUILD:-$ROOT/build}"
FOAM_SRC_DIR="$BUILD/openfoam-src/OpenFOAM-v1912"

foam_env() {  # source OpenFOAM's etc/bashrc (it trips set -eu)
  set +eu
  export WM_MPLIB=SYSTEMOPENMPI WM_PROJECT_DIR="$FOAM_SRC_DIR"
  # shellcheck disable=SC1091
  source "$FOAM_SRC_DIR/etc/bashrc" WM_MPLIB=SYSTEMOPENMPI >/dev/null 2>&1
  set -eu
}

run_wmake() {  # run_wmake TAG DIR [TARGET]: wmake TARGET in DIR, exit on failure
  cd "$2"
  set +e
  wmake -s ${3:-} 2>&1 | grep -v "^    ln: "
  local status=${PIPESTATUS[0]}
  set -e
  if [ "$status" -ne 0 ]; then
    echo "[$1] wmake failed in $2 (status $status)" >&2
    exit "$status"
  fi
}
