"""The model families are a library: a drag law of the user's own, built apart with
scripts/build_models.sh and loaded by the case's controlDict `libs (...)`, is selected
by name at run time like the shipped ones.

Why: a CFD-DEM engineer tries a new drag correlation without touching the solver, as
with OpenFOAM's and CFDEMcoupling's model libraries.

The scene is the real solver on the `settling` preset's case (one 2 mm bead in a small
quiescent tank), made viscous (mu = 0.05 Pa s), with the law named in its case file.
The user's law is Stokes drag times a factor F:
K = F 3 pi mu d, so the bead's terminal speed is (rho_p - rho_f) g d^2 / (18 mu F)
relative to the liquid in its cell (the pressure-gradient force is its buoyancy), whatever
its Reynolds number; the bead drags that liquid down with it, so its speed in the tank
is a little more.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import tomli_w

from stirtank_orchestrator.case_model import load
from stirtank_orchestrator.case_model.presets import preset_data
from stirtank_orchestrator.runner.local import run_solver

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


def test_a_drag_law_from_a_user_library_is_named_in_the_case_file(tmp_path):
    """The user's path: case.toml names the law, its library and its coefficient;
    ``stirtank mesh`` writes controlDict's ``libs`` and ``scaledStokesCoeffs``, and the
    solver selects it. Only ``forceLog`` (a diagnostic the case file does not expose) is
    added, to read the bead's slip."""
    library = _build_user_library(tmp_path / "userModels")
    assert library.is_file()
    data = preset_data("settling")  # one 2 mm bead falling in the preset's small tank
    data["fluid"] = {"viscosity": MU}
    data["models"].update(drag="scaledStokes", libraries=[str(library)],
                          coefficients={"scaledStokes": {"factor": FACTOR}})
    case = tmp_path / "case"
    case.mkdir()
    (case / "case.toml").write_text(tomli_w.dumps(data))
    checked = subprocess.run([sys.executable, "-m", "stirtank_orchestrator.cli", "check",
                              str(case)], capture_output=True, text=True, check=False)
    assert checked.returncode == 0, checked.stdout[-2000:] + checked.stderr[-2000:]
    assert "has no Python estimate" in checked.stderr + checked.stdout  # warned, not refused
    written = subprocess.run([sys.executable, "-m", "stirtank_orchestrator.cli", "mesh",
                              str(case)], capture_output=True, text=True, check=False)
    assert written.returncode == 0, written.stdout[-2000:] + written.stderr[-2000:]
    assert f'"{library}"' in (case / "system" / "controlDict").read_text()
    coupling = case / "constant" / "couplingProperties"
    text = coupling.read_text()
    assert re.search(r"dragModel\s+scaledStokes;", text)
    coeffs = re.search(r"scaledStokesCoeffs\s*\{\s*factor\s+([0-9.eE+-]+);", text)
    assert coeffs and float(coeffs.group(1)) == FACTOR, text
    coupling.write_text(text + "\nforceLog 1;\n")
    spec = load(case)

    run_solver(case)
    log = (case / "log.stirtankDemFoam").read_text()
    assert "Selecting drag model scaledStokes" in log
    rows = np.loadtxt(case / "postProcessing" / "particleForces.dat", comments="#")
    t, uf, v, drag = rows[:, 0], rows[:, 5:8], rows[:, 8:11], rows[:, 23:26]
    mu, dp = spec.fluid.viscosity, spec.particles.diameter
    # the user's law as written, with the case file's factor: K = F 3 pi mu d. The log
    # holds 12 significant digits (each value rounded by at most 5e-12 of itself): the
    # drag to 5e-12 relative, and K (uf - v) to K (|uf| + |v|) 5e-12, which is what is
    # left where uf and v nearly cancel (the sideways components); twice both allowed
    k = FACTOR * 3 * np.pi * mu * dp
    bound = 1e-11 * (np.abs(drag) + k * (np.abs(uf) + np.abs(v)))
    assert np.all(np.abs(drag - k * (uf - v)) <= bound)
    # terminal motion (relaxation time rho_p d^2 / (18 mu F) = 6 ms, so the last 0.1 s is
    # terminal): the slip is the scaled Stokes speed. Measured +0.3 %; allowed 2 %: in the
    # tank's unstructured cells (~240 bead volumes) the bead's own reaction on its cell's
    # liquid is a larger share of its weight than in the verify column's 2 cm cubes (1,900),
    # and it changes as the bead crosses cells. A factor of 1 would be off by 100 %.
    terminal = t >= t[-1] - 0.1
    assert terminal.sum() >= 50
    slip = float(np.mean(uf[terminal, 2] - v[terminal, 2]))
    g = 9.81
    expected = (spec.particles.density - spec.fluid.density) * g * dp**2 / (18 * mu * FACTOR)
    assert slip == pytest.approx(-expected if slip < 0 else expected, rel=0.02)
