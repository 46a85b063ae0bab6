"""A developed liquid flow taken from another case instead of spun up again.

Why: the thesis's 5 s spin-up is ~50 min of a ~3 h run here, and the liquid alone depends
on the tank, the impeller, the liquid, the mesh and the numerics, not on the beads. A study
of force models on one tank (the thesis's force matrix, a drag-law sweep) needs it once.

The donor must have been written from the same liquid-only case: every case-file key but
those only the beads read (:data:`BEAD_ONLY`) equal, and the same mesh key. Its developed
fields are copied (the donor is only read), and run.json's ``initial_flow`` is the donor's
record, its Np, Nq and convergence included, with ``reused_from`` and no seconds spent.
"""

from __future__ import annotations

import json
from pathlib import Path

from stirtank_orchestrator.case.writer import flat_keys, mesh_key
from stirtank_orchestrator.case_model import CaseSpec
from stirtank_orchestrator.contracts import INIT_DIR, RUN_FILE, STATE_FILE, WRITTEN_SPEC_FILE
from stirtank_orchestrator.ert.readers import latest_foam_time
from stirtank_orchestrator.exit_status import BadInput
from stirtank_orchestrator.flow.spinup import copy_flow_fields, flow_fields

OPTION = "--flow-from"
#: case-file keys (prefixes) the liquid-only spin-up never reads: the beads, their forces
#: (``models.turbulence`` excepted: the liquid's own model), their DEM step, dumps and
#: schedule, and the post-processing's ERT layout
BEAD_ONLY = ("name", "particles.", "ert.", "models.", "numerics.dem_dt",
             "numerics.dump_", "schedule.insertion_", "schedule.end_time",
             "schedule.initial_bed_", "schedule.initial_suspension")
LIQUID_MODELS = ("models.turbulence",)


def liquid_keys(flat: dict[str, object]) -> dict[str, object]:
    return {k: v for k, v in flat.items()
            if k in LIQUID_MODELS or not k.startswith(BEAD_ONLY)}


def liquid_differences(spec: CaseSpec, donor_spec: dict[str, object]) -> list[str]:
    """The case-file keys the liquid flow reads whose values differ between ``spec`` and
    the donor's written spec (JSON)."""
    mine = liquid_keys(flat_keys(spec.model_dump(mode="json")))
    theirs = liquid_keys(flat_keys(donor_spec))
    return sorted(k for k in mine.keys() | theirs.keys() if mine.get(k) != theirs.get(k))


def _read_json(path: Path, what: str) -> dict[str, object]:
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        raise BadInput(f"{OPTION} {path.parent}: no readable {what} ({path.name}); hint: "
                       "give a case folder that ran its initial flow") from None


def donor_flow(donor: Path, spec: CaseSpec) -> tuple[Path, dict[str, object]]:
    """The donor's developed fields (its last initial-flow time folder) and its
    ``initial_flow`` record; BadInput naming the option and what differs."""
    if spec.schedule.initial_flow == "none" or spec.impeller is None:
        raise BadInput(f"{OPTION}: schedule.initial_flow = \"none\" (or no impeller) starts "
                       "from rest; hint: drop the option or choose an initial_flow method")
    record = _read_json(donor / RUN_FILE, "run record").get("initial_flow")
    if not isinstance(record, dict) or record.get("method") in (None, "none", "resumed") \
            or record.get("final_time") is None:
        raise BadInput(f"{OPTION} {donor}: its run.json records no developed initial flow; "
                       "hint: give a case whose run went past its initial flow")
    state = (donor / STATE_FILE).parent
    written = _read_json(donor / WRITTEN_SPEC_FILE, f"written case record in {state.name}/")
    differ = liquid_differences(spec, written)
    if differ:
        shown = ", ".join(differ[:6]) + (f" and {len(differ) - 6} more" if len(differ) > 6
                                         else "")
        raise BadInput(f"{OPTION} {donor}: its liquid flow was made with other values of "
                       f"{shown}; only the beads' keys may differ; hint: run the initial "
                       "flow here (drop the option) or give a donor written like this case")
    if _read_json(donor / STATE_FILE, "case state").get("mesh_key") != mesh_key(spec):
        raise BadInput(f"{OPTION} {donor}: its mesh was made from other inputs; hint: "
                       "give a donor meshed like this case")
    last = latest_foam_time(donor / INIT_DIR, "U")
    missing = [n for n in flow_fields(spec) if last is None or not (last / n).is_file()]
    if last is None or missing or float(last.name) != float(record["final_time"]):
        raise BadInput(f"{OPTION} {donor}: its initial flow's fields at t = "
                       f"{record['final_time']} are not there (missing {missing or 'U'}); "
                       "hint: give a donor whose initial-flow/ folder is kept whole")
    return last, record


def reuse_flow(case: Path, spec: CaseSpec, donor: Path) -> dict[str, object]:
    """Copy the donor's developed fields into ``case/0``; run.json's ``initial_flow``."""
    last, record = donor_flow(donor, spec)
    copy_flow_fields(last, case, spec)
    return {**record, "reused_from": str(donor.resolve()), "from": str(last.resolve()),
            "seconds": 0.0, "donor_seconds": record.get("seconds")}
