"""Stop signals between a run's stages: one outside a held block interrupts at once, one
inside it acts just after the block, so a case moved onto its folder or a run.json being
written is never left half done. Signals are sent to this process itself; Python runs a
handler at the next bytecode boundary, so a short sleep after ``os.kill`` is the point by
which an unheld handler must have run."""

from __future__ import annotations

import os
import signal
import time

import pytest

from stirtank_orchestrator.runner.signals import (
    STOP_SIGNALS,
    Interrupted,
    stop_signals_held,
    stop_signals_interrupt,
)

SETTLE_S = 0.05  # far above the microseconds a pending handler waits for a bytecode boundary


def _send(signum: int) -> None:
    os.kill(os.getpid(), signum)
    time.sleep(SETTLE_S)


@pytest.mark.parametrize("signum", STOP_SIGNALS)
def test_a_stop_outside_a_held_block_interrupts_at_once_naming_signal_and_stage(signum):
    reached = []
    with pytest.raises(Interrupted) as err, stop_signals_interrupt(["meshing"]):
        _send(signum)
        reached.append("after the signal")
    assert reached == []
    assert str(err.value) == f"interrupted by {signal.Signals(signum).name} during meshing"


@pytest.mark.parametrize("signum", STOP_SIGNALS)
def test_a_stop_inside_a_held_block_acts_once_the_block_is_done(signum):
    reached = []
    with pytest.raises(Interrupted, match=signal.Signals(signum).name), \
            stop_signals_interrupt(["moving the case"]):
        with stop_signals_held():
            _send(signum)
            reached.append("rest of the block")
        time.sleep(SETTLE_S)
        reached.append("after the block")
    assert reached == ["rest of the block"]


def test_the_stage_named_is_the_one_reached_when_the_signal_came():
    stage = ["setting up the run"]
    with pytest.raises(Interrupted, match="during meshing and writing"), \
            stop_signals_interrupt(stage):
        stage[0] = "meshing and writing the case"
        _send(signal.SIGTERM)


def test_the_earlier_handlers_come_back_after_each_scope():
    before = {s: signal.getsignal(s) for s in STOP_SIGNALS}
    with stop_signals_interrupt(["x"]):
        inside = {s: signal.getsignal(s) for s in STOP_SIGNALS}
        with stop_signals_held():
            pass
        assert {s: signal.getsignal(s) for s in STOP_SIGNALS} == inside
    assert {s: signal.getsignal(s) for s in STOP_SIGNALS} == before
    assert all(inside[s] is not before[s] for s in STOP_SIGNALS)


def test_meshing_with_gmsh_keeps_the_stop_handlers():
    """gmsh's library takes SIGTERM at the C level on initialize: without the mesher's
    restore, the signal below kills this test process instead of raising Interrupted."""
    import gmsh

    from stirtank_orchestrator.mesh.gmsh_tet import start_gmsh

    with pytest.raises(Interrupted, match="SIGTERM during meshing"), \
            stop_signals_interrupt(["meshing"]):
        start_gmsh(gmsh)
        try:
            _send(signal.SIGTERM)
        finally:
            gmsh.finalize()
