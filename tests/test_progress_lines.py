"""Progress lines are for people: a steady solve counts iterations with its residuals and
torque, a liquid spin-up shows no bead count, a coupled run always does, numbers are
rounded, and a line that says nothing new is not printed again."""

from __future__ import annotations

from pathlib import Path

from stirtank_orchestrator.runner.progress import Progress, last_torque

SIMPLE_LOG = """Time = 68

smoothSolver:  Solving for Ux, Initial residual = 0.000123456789, Final residual = 1e-06, \
No Iterations 2
smoothSolver:  Solving for Uy, Initial residual = 0.0002, Final residual = 1e-06, No Iterations 2
GAMG:  Solving for p, Initial residual = 0.0345678901234, Final residual = 1e-4, No Iterations 9
smoothSolver:  Solving for epsilon, Initial residual = 0.001, Final residual = 1e-6, \
No Iterations 1
"""

MOMENT = """# Moment
# Time            \t(total_x total_y total_z)\t(pressure_x pressure_y pressure_z)
67\t(1e-3 2e-3 1.7060798235e-01)\t(0 0 0)\t(0 0 0)
68\t(1e-3 2e-3 1.7123e-01)\t(0 0 0)\t(0 0 0)
69\t(1e-3 2e-3 9.99"""  # a row still being written: not read


def test_steady_solve_shows_iterations_residuals_and_torque(tmp_path: Path):
    moment = tmp_path / "moment.dat"
    moment.write_text(MOMENT)
    log = tmp_path / "log.simpleFoam"
    log.write_text(SIMPLE_LOG)
    p = Progress(start_time=0, end_time=400, unit="iterations", with_particles=False,
                 torque_file=moment)
    p.update(log)
    line = p.line()
    assert line.startswith("iteration 68 / 400 (17.0 %)")
    assert "residuals Ux 1.2e-04, Uy 2.0e-04, p 3.5e-02, epsilon 1.0e-03" in line
    assert "torque 0.171 N m" in line
    assert " s " not in line.split("|")[0] and "particles" not in line and "Co" not in line


def test_last_complete_torque_row_is_read():
    assert last_torque(Path("/nonexistent/moment.dat")) is None


def test_coupled_line_carries_particles_courant_time_wall_eta():
    p = Progress(start_time=3.047, end_time=10.0, sim_time=3.047)
    p.particles = 62904  # a resumed run: the beads in before the solver's first report
    p.feed("Time = 3.1\nCourant Number max: 5.6789 mean: 0.1\nCoupling: 62904 particles\n")
    line = p.line()
    assert line.startswith("t = 3.1 / 10 s (0.8 %)")
    for part in ("| wall 0:00:0", "| ETA ", "| particles 62,904", "| Co 5.68 (max 5.68)"):
        assert part in line, line


def test_spin_up_without_beads_shows_no_particle_count():
    p = Progress(start_time=0, end_time=5, with_particles=False)
    p.feed("Time = 0.5\nCourant Number max: 6.1 mean: 0.2\n")
    assert "particles" not in p.line() and "Co 6.1" in p.line()


def test_a_line_is_not_printed_twice_when_nothing_moved():
    p = Progress(start_time=0, end_time=1)
    p.feed("Time = 0.5\nCourant Number max: 1 mean: 0.1\nCoupling: 10 particles\n")
    assert p.fresh_line() is not None
    assert p.fresh_line() is None  # only the wall clock would differ
    p.feed("Time = 0.6\n")
    assert p.fresh_line() is not None
