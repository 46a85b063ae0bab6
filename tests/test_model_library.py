"""The model families are a library: a drag law of the user's own, built apart with
scripts/build_models.sh and loaded by the case's controlDict `libs (...)`, is selected
by name at run time like the shipped ones.

Why: a CFD-DEM engineer tries a new drag correlation without touching the solver, as
with OpenFOAM's and CFDEMcoupling's model libraries.

The scene is the real solver on the `settling` verification scene (one 2 mm bead in a
quiescent column), made viscous (mu = 0.05 Pa s) so the column sized from the shipped
law also fits the user's. The user's law is Stokes drag times a factor F:
K = F 3 pi mu d, so the bead's terminal speed is (rho_p - rho_f) g d^2 / (18 mu F)
relative to the liquid in its cell (the pressure-gradient force is its buoyancy), whatever
its Reynolds number; the bead drags that liquid down with it, so its speed in the tank
is a little more.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import numpy as np
import pytest
from scene_reuse import clear_results

from stirtank_orchestrator.runner.local import run_solver
from stirtank_orchestrator.verify import settling

pytestmark = [pytest.mark.slow, pytest.mark.solver]

ROOT = Path(__file__).resolve().parents[1]
FACTOR = 2.0
MU = 0.05

HEADER = """#ifndef scaledStokes_H
#define scaledStokes_H
#include "dragModel.H"
namespace Foam
{
namespace dragModels
{
class scaledStokes : public dragModel
{
    scalar factor_;
public:
    TypeName("scaledStokes");
    explicit scaledStokes(const dictionary& coeffs);
    scalar betaPerSolid(scalar, scalar, scalar dp, scalar, scalar muF) const override;
};
}
}
#endif
"""

SOURCE = """#include "scaledStokes.H"
#include "addToRunTimeSelectionTable.H"
namespace Foam
{
namespace dragModels
{
    defineTypeNameAndDebug(scaledStokes, 0);
    addToRunTimeSelectionTable(dragModel, scaledStokes, dictionary);
}
}
Foam::dragModels::scaledStokes::scaledStokes(const dictionary& coeffs)
:
    dragModel(coeffs),
    factor_(coeffs.get<scalar>("factor"))
{}
Foam::scalar Foam::dragModels::scaledStokes::betaPerSolid
(
    scalar, scalar, scalar dp, scalar, scalar muF
) const
{
    return factor_*18.0*muF/(dp*dp);
}
"""

MAKE_FILES = "scaledStokes.C\n\nLIB = $(STIRTANK_USER_LIB)/libscaledStokes\n"
MAKE_OPTIONS = """EXE_INC = \\
    -I$(STIRTANK_MODELS)/dragModels/dragModel \\
    -I$(LIB_SRC)/finiteVolume/lnInclude
LIB_LIBS = -L$(STIRTANK_LIB) -lstirtankDemModels
"""


def _build_user_library(where: Path) -> Path:
    (where / "Make").mkdir(parents=True)
    (where / "scaledStokes.H").write_text(HEADER)
    (where / "scaledStokes.C").write_text(SOURCE)
    (where / "Make" / "files").write_text(MAKE_FILES)
    (where / "Make" / "options").write_text(MAKE_OPTIONS)
    done = subprocess.run(["bash", str(ROOT / "scripts" / "build_models.sh"), str(where)],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout + done.stderr
    return where / "lib" / "libscaledStokes.so"


def test_a_drag_law_from_a_case_loaded_library_is_selected_by_name(tmp_path):
    library = _build_user_library(tmp_path / "userModels")
    assert library.is_file()

    case = tmp_path / "settling"
    params = settling.DEFAULTS.with_overrides({"mu": str(MU)})
    settling.run(params, keep=case)  # the shipped law's run lays the case out
    p = params.validated()
    clear_results(case)
    coupling = case / "constant" / "couplingProperties"
    text = re.sub(r"dragModel\s+\w+;", "dragModel scaledStokes;", coupling.read_text())
    coupling.write_text(text + f"\nscaledStokesCoeffs {{ factor {FACTOR}; }}\nforceLog 1;\n")
    control = case / "system" / "controlDict"
    control.write_text(control.read_text() + f'\nlibs ("{library}");\n')

    run_solver(case)
    log = (case / "log.stirtankDemFoam").read_text()
    assert "Selecting drag model scaledStokes" in log
    rows = np.loadtxt(case / "postProcessing" / "particleForces.dat", comments="#")
    t, uf, v, drag = rows[:, 0], rows[:, 5:8], rows[:, 8:11], rows[:, 23:26]
    # the user's law as written: K = F 3 pi mu d. The log holds 12 significant digits:
    # the drag to 5e-13 relative, uf - v from two rounded velocities whose difference is
    # up to ~100 times smaller than them, so 1e-9 relative (1e-18 N where all are ~0)
    k = FACTOR * 3 * np.pi * p.mu * p.dp
    np.testing.assert_allclose(drag, k * (uf - v), rtol=1e-9, atol=1e-18)
    # terminal motion: the slip speed is the scaled Stokes speed (relaxation time
    # rho_p d^2 / (18 mu F) = 6 ms, so the last 0.1 s is terminal); what is left is the
    # local pressure gradient of the bead's own reaction on the liquid, of order
    # V_p / V_cell = 5e-4 of its weight (9e-4 measured; 2e-3 allowed)
    terminal = t >= t[-1] - 0.1
    assert terminal.sum() >= 50
    slip = float(np.mean(uf[terminal, 2] - v[terminal, 2]))
    expected = (p.rho_p - p.rho_f) * p.g * p.dp**2 / (18 * p.mu * FACTOR)
    assert slip == pytest.approx(expected, rel=2e-3)
