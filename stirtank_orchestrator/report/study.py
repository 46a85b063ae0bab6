"""A study's answer from its members' committed records: Table 9 side by side, the
direction of each change against the thesis's, and what the study cost.

Why from the records (``<study>/<member>/summary.json``, written by ``stirtank
validate``) and not from the run folders: a study runs for days and its work folder may
not last; the records are committed as each member completes, so the answer can be
rebuilt from the repository alone at any point, with the members done so far.

A direction is told only where the difference from the base exceeds its own 95 %
half-width, sqrt(h_member^2 + h_base^2) (the two means taken as independent; members
forked from one parent state share its start, which only makes the test stricter).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from stirtank_orchestrator.ert.experiment import thesis_data
from stirtank_orchestrator.report.trends import FORM_KEYS

BASE = "1C"
#: ranks per member and members at once on the cluster the cost is projected to
CLUSTER_RANKS, CLUSTER_MEMBERS = 8, 8
#: the np 1 -> np 2 parallel efficiency of the coupled thesis run, paired repeats
#: (docs/benchmark.md, scene thesis-run at the thesis interval)
MEASURED_EFFICIENCY_NP2 = 0.847


#: where the same members' runs from rest are recorded, beside the forked ones
FROM_REST = "from-rest"
#: the study's error-against-cost figure, beside its summary.md
ERROR_COST_PNG = "error_vs_cost.png"


def load_records(folder: Path) -> dict[str, dict[str, Any]]:
    """Member name -> its summary.json, for every member folder that has one (a study's
    own summary in a sub-folder is not a member)."""
    out = {}
    for path in sorted(folder.glob("*/summary.json")):
        data = json.loads(path.read_text())
        if "study" not in data:
            out[path.parent.name] = data
    return out


def eq67_half_width(hw_si: float, hw_di: float, si_exp: float, di_exp: float) -> float:
    """Eq. 67 is linear in SI and DI: its half-width from theirs (taken independent)."""
    return 50.0 * math.hypot(hw_si / si_exp, hw_di / di_exp)


def fork_check(folder: Path) -> dict[str, Any] | None:
    """Each member recorded both forked (``folder/<m>``) and from rest
    (``folder/from-rest/<m>``): do the two agree within the uncertainty of their means?"""
    rest = load_records(folder / FROM_REST) if (folder / FROM_REST).is_dir() else {}
    forked = load_records(folder)
    both = sorted(set(rest) & set(forked))
    if not both:
        return None
    exp = thesis_data()["experiment"]["550"]
    members = {}
    for name in both:
        a, b = forked[name], rest[name]
        out: dict[str, Any] = {"forked_start": a.get("start"), "rest_start": b.get("start")}
        for k in ("SI", "DI"):
            diff = float(a[k]) - float(b[k])
            hw = math.hypot(float(a[f"{k}_half_width_95"]), float(b[f"{k}_half_width_95"]))
            out[k] = {"forked": a[k], "rest": b[k], "difference": diff, "half_width": hw,
                      "agree": abs(diff) <= hw}
        h = [eq67_half_width(float(r["SI_half_width_95"]), float(r["DI_half_width_95"]),
                             exp["SI"], exp["DI"]) for r in (a, b)]
        diff = float(a["relative_error_eq67_percent"]) - float(b["relative_error_eq67_percent"])
        out["eq67"] = {"forked": a["relative_error_eq67_percent"],
                       "rest": b["relative_error_eq67_percent"], "difference": diff,
                       "half_width": math.hypot(*h), "agree": abs(diff) <= math.hypot(*h)}
        out["agree"] = all(out[k]["agree"] for k in ("SI", "DI", "eq67"))
        out["wall_time_s"] = {"forked": (a.get("wall_time_s") or {}).get("total"),
                              "rest": (b.get("wall_time_s") or {}).get("total")}
        members[name] = out
    return {"rule": "agree where |forked - rest| <= sqrt(h_forked^2 + h_rest^2), the 95 % "
                    "half-widths of the two means (Eq. 67's from SI's and DI's)",
            "members": members, "all_agree": all(m["agree"] for m in members.values())}


def _num(x: Any) -> float | None:
    return float(x) if isinstance(x, (int, float)) and math.isfinite(x) else None


def direction(ours: float | None, hw: float | None, base: float | None,
              hw_base: float | None) -> int | None:
    """+1 / -1 when the difference from the base exceeds its half-width, 0 when it does
    not (no sign can be told), None without numbers."""
    if None in (ours, hw, base, hw_base):
        return None
    diff = ours - base  # type: ignore[operator]
    return 0 if abs(diff) <= math.hypot(hw, hw_base) else (1 if diff > 0 else -1)  # type: ignore[arg-type]


def _sign(x: float) -> int:
    return 0 if x == 0 else (1 if x > 0 else -1)


def amdahl_time_ratio(p_from: int, p_to: int, e2: float = MEASURED_EFFICIENCY_NP2) -> float:
    """Wall time at ``p_to`` ranks over that at ``p_from``, by Amdahl's law with the serial
    share s = 1/E2 - 1 that the measured np 1 -> 2 efficiency E2 implies (a bound: the
    phases that scale as O(N/p) and O(C/p), docs/scaling.md, do better)."""
    s = 1.0 / e2 - 1.0
    return (s + (1 - s) / p_to) / (s + (1 - s) / p_from)


def member_row(name: str, rec: dict[str, Any]) -> dict[str, Any]:
    start = rec.get("start") or {"from": "rest"}
    wall = (rec.get("wall_time_s") or {}).get("total")
    return {
        "member": name, "SI": _num(rec.get("SI")), "DI": _num(rec.get("DI")),
        "SI_half_width_95": _num(rec.get("SI_half_width_95")),
        "DI_half_width_95": _num(rec.get("DI_half_width_95")),
        "relative_error_eq67_percent": _num(rec.get("relative_error_eq67_percent")),
        "steady": rec.get("steady"), "steady_window_s": rec.get("steady_window_s"),
        "start": {k: start.get(k) for k in ("from", "parent_case", "time") if k in start},
        "wall_time_s": _num(wall), "wall_time_split_s": rec.get("wall_time_split_s"),
        "core_hours": (_num(rec.get("core_seconds")) or 0.0) / 3600.0,
        "n_procs": rec.get("n_procs"), "lost_particles": rec.get("lost_particles"),
    }


#: a member's figures shown beside the thesis's
OURS = ("SI", "SI_half_width_95", "DI", "DI_half_width_95", "relative_error_eq67_percent")


def _changes(rec: dict[str, Any]) -> dict[str, Any]:
    return dict((rec.get("start") or {}).get("changes") or {})


def form_of(rec: dict[str, Any]) -> dict[str, Any]:
    """The member's numerical forms that differ from the base's: key -> its value."""
    return {k: v[1] for k, v in _changes(rec).items() if k in FORM_KEYS}


def reference_of(name: str, records: dict[str, dict[str, Any]]) -> str | None:
    """The member ``name`` is told against: the base, or for a member on another form
    (``FORM_KEYS``) the member whose only changes are that form (None while it is not
    recorded)."""
    form = form_of(records[name])
    if not form:
        return BASE
    return next((n for n, r in sorted(records.items()) if n != name
                 and set(_changes(r)) == set(form) and form_of(r) == form), None)


def _told(row: dict[str, Any], base: dict[str, Any], key: str) -> int | None:
    """The sign of ``key`` (SI or DI) from ``base`` to ``row``, told by their half-widths."""
    return direction(row[key], row[f"{key}_half_width_95"], base[key],
                     base[f"{key}_half_width_95"])


def table8_study(folder: Path) -> dict[str, Any]:
    """summary.json of the Table 8 study from its member records."""
    records = load_records(folder)
    thesis = thesis_data()["table9"]
    rows = {n: member_row(n, r) for n, r in records.items()}
    t_base = thesis[BASE]
    table9, agree, told = [], 0, 0
    for case, t in thesis.items():
        row = rows.get(case, {})
        ref = reference_of(case, records) if row else BASE
        base = rows.get(ref) if ref is not None else None
        entry: dict[str, Any] = {"case": case, "change": t["change"],
                                 "thesis": {k: t[k] for k in ("SI", "DI", "relative_error")},
                                 "ours": {k: row.get(k) for k in OURS} if row else None}
        if row and ref != BASE:
            entry["reference"] = ref
            entry["form"] = form_of(records[case])
        if row and base is not None and case != BASE:
            entry["direction"] = {}
            for k in ("SI", "DI"):
                ours = _told(row, base, k)
                theirs = _sign(t[k] - t_base[k])
                same = None if not ours or not theirs else ours == theirs
                entry["direction"][k] = {"ours": ours, "thesis": theirs, "agree": same}
                if same is not None:
                    told += 1
                    agree += int(same)
        table9.append(entry)
    extra = [beyond_table9(n, records, rows) for n in rows if n not in thesis]
    return {"study": "thesis-table8", "base": BASE, "members": list(rows.values()),
            "n_members": len(rows), "table9": table9, "beyond_table9": extra,
            "directions": {"told": told, "agree": agree,
                           "rule": "a sign is told where |ours - base| > "
                                   "sqrt(h_member^2 + h_base^2) and the thesis's differs "
                                   "from its 1C"},
            "cost": study_cost(list(rows.values()))}


def beyond_table9(name: str, records: dict[str, dict[str, Any]],
                  rows: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """A member the thesis did not run (1C on another form, 2A with its buoyancy kept):
    its changes beyond its form, and their direction against its reference, with no
    thesis's sign to agree with (so it is not counted)."""
    form = form_of(records[name])
    changes = {k: v[1] for k, v in _changes(records[name]).items() if k not in FORM_KEYS}
    entry: dict[str, Any] = {"case": name, "form": form, "changes": changes,
                             "ours": {k: rows[name].get(k) for k in OURS}}
    if not changes:  # the base on another form: its reference is the base itself
        return entry
    ref = reference_of(name, records)
    entry["reference"] = ref
    base = rows.get(ref) if ref is not None else None
    if base is not None:
        entry["direction"] = {k: {"ours": _told(rows[name], base, k), "thesis": None,
                                  "agree": None} for k in ("SI", "DI")}
    return entry


def study_cost(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Core-hours here, and the wall time projected on a 64-core cluster: members in
    waves of CLUSTER_MEMBERS, each on CLUSTER_RANKS ranks."""
    walls = [(r["wall_time_s"] or 0.0, int(r["n_procs"] or 2)) for r in rows]
    at_cluster = sorted((w * amdahl_time_ratio(p, CLUSTER_RANKS) for w, p in walls),
                        reverse=True)
    waves = [at_cluster[i:i + CLUSTER_MEMBERS] for i in range(0, len(at_cluster),
                                                               CLUSTER_MEMBERS)]
    return {"core_hours_here": sum(r["core_hours"] for r in rows),
            "wall_hours_here": sum(w for w, _ in walls) / 3600.0,
            "cluster": {"ranks_per_member": CLUSTER_RANKS, "members_at_once": CLUSTER_MEMBERS,
                        "efficiency_np2": MEASURED_EFFICIENCY_NP2,
                        "model": "Amdahl, serial share 1/E2 - 1",
                        "wall_hours": sum(max(w) for w in waves) / 3600.0 if waves else 0.0}}


def _f(x: Any, digits: int = 3) -> str:
    return "—" if not isinstance(x, (int, float)) else f"{x:.{digits}f}"


def _pct(x: Any) -> str:
    return "—" if not isinstance(x, (int, float)) else f"{x:.1f} %"


def _pm(x: Any, h: Any) -> str:
    return _f(x) + (f" ± {_f(h)}" if isinstance(h, (int, float)) else "")


def _arrow(d: dict[str, Any] | None) -> str:
    if not d:
        return "—"
    mark = {1: "↑", -1: "↓", 0: "·", None: "—"}
    agree = {True: " ✓", False: " ✗", None: ""}[d["agree"]]
    return f"{mark[d['ours']]} / {mark[d['thesis']]}{agree}"


def _ours_cells(e: dict[str, Any]) -> str:
    """SI, DI, error and both told signs of a summary's row, as table cells."""
    o, d = e["ours"] or {}, e.get("direction") or {}
    return (f"{_pm(o.get('SI'), o.get('SI_half_width_95'))} | "
            f"{_pm(o.get('DI'), o.get('DI_half_width_95'))} | "
            f"{_pct(o.get('relative_error_eq67_percent'))} | {_arrow(d.get('SI'))} | "
            f"{_arrow(d.get('DI'))} |")


def _dagger(e: dict[str, Any], steady: dict[str, Any]) -> str:
    return " †" if e["ours"] and steady.get(e["case"]) is False else ""


def _table9_row(e: dict[str, Any], steady: dict[str, Any]) -> str:
    t = e["thesis"]
    change = e["change"] + (f" (on {_form_text(e['form'])}, told against "
                            f"{e['reference'] or 'its base on that form, not recorded'})"
                            if "reference" in e else "")
    return (f"| {e['case']} | {change}{_dagger(e, steady)} | {t['SI']:.3f} | {t['DI']:.3f} | "
            f"{t['relative_error']:.1f} % | {_ours_cells(e)}")


def _beyond_row(e: dict[str, Any], steady: dict[str, Any]) -> str:
    """A member the thesis did not run: its changes, its form and its reference."""
    if e.get("changes"):
        told = e.get("reference") or "its base on that form, not recorded"
        on = f"on {_form_text(e['form'])}, " if e["form"] else ""
        change = f"{_form_text(e['changes'])} ({on}told against {told}; not in Table 9)"
    else:
        change = f"base on {_form_text(e['form'])} (not in Table 9)"
    return f"| {e['case']} | {change}{_dagger(e, steady)} | — | — | — | {_ours_cells(e)}"


def table8_markdown(study: dict[str, Any]) -> str:
    lines = ["# Table 8 at tank scale: the thesis's sensitivity matrix", "",
             f"![Eq. 67 error against cost]({ERROR_COST_PNG})", "",
             f"{study['n_members']} member(s) recorded. SI and DI are means over each "
             "member's steady window with 95 % half-widths (the frames' correlation "
             "counted); the error is Eq. 67 against the experiment at 550 RPM (SI 0.947, "
             "DI 0.693). Thesis values as its Table 9.", "",
             "| case | change | SI thesis | DI thesis | error thesis | SI ours | DI ours | "
             "error ours | SI dir. ours / thesis | DI dir. ours / thesis |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    steady = {r["member"]: r.get("steady") for r in study["members"]}
    lines += [_table9_row(e, steady) for e in study["table9"]]
    lines += [_beyond_row(e, steady) for e in study.get("beyond_table9", [])]
    dirs, cost = study["directions"], study["cost"]
    if any(v is False for v in steady.values()):
        lines += ["", "† the member's window was not steady when it reached the cap: its "
                  "indexes were still moving, and its mean is where they had got to."]
    lines += ["", f"Directions against the base 1C told by our half-widths: {dirs['told']}; "
              f"the same as the thesis's: {dirs['agree']} (↑ up, ↓ down, · not told; "
              f"{dirs['rule']}).", "", "| member | start | window (s) | wall (h) | "
              "transient / averaging (h) | core-hours |", "|---|---|---|---|---|---|"]
    for r in study["members"]:
        start = r["start"]
        how = "rest" if start.get("from") != "fork" else \
            f"fork of {start.get('parent_case')} at {start.get('time')} s"
        split = r.get("wall_time_split_s") or {}
        window = r["steady_window_s"] or [None, None]
        lines.append(f"| {r['member']} | {how} | {_f(window[0], 2)}–{_f(window[1], 2)} | "
                     f"{_f((r['wall_time_s'] or 0) / 3600, 2)} | "
                     f"{_f((split.get('transient') or 0) / 3600, 2)} / "
                     f"{_f((split.get('averaging') or 0) / 3600, 2)} | "
                     f"{_f(r['core_hours'], 2)} |")
    c = cost["cluster"]
    lines += ["", f"Cost: {_f(cost['core_hours_here'], 1)} core-hours and "
              f"{_f(cost['wall_hours_here'], 1)} h of wall time here; on a 64-core Slurm "
              f"cluster ({c['members_at_once']} members × {c['ranks_per_member']} ranks, "
              f"{c['model']}, E2 = {c['efficiency_np2']}) about {_f(c['wall_hours'], 1)} h.",
              ""]
    return "\n".join(lines)


def _form_text(form: dict[str, Any]) -> str:
    """Settings as the sweep file writes them (booleans as TOML's true / false)."""
    return ", ".join(f"{k.split('.')[-1]} {str(v).lower() if isinstance(v, bool) else v}"
                     for k, v in form.items()) or "the base's forms"


def write_table8_study(folder: Path) -> Path:
    check = fork_check(folder)
    if check is not None:
        (folder / "fork_check.json").write_text(json.dumps(check, indent=2) + "\n")
    study = table8_study(folder)
    (folder / "summary.json").write_text(json.dumps(study, indent=2) + "\n")
    (folder / "summary.md").write_text(table8_markdown(study))
    if study["members"]:
        forked = [r for r in study["members"] if r["start"].get("from") == "fork"]
        rest = [r for r in study["members"] if r["start"].get("from") != "fork"]
        # the fork check's runs from rest too: what forking saved, at what error
        rest += [member_row(n, r) for n, r in load_records(folder / FROM_REST).items()] \
            if (folder / FROM_REST).is_dir() else []
        error_cost_figure({"forked": forked, "from rest": rest}, folder / ERROR_COST_PNG,
                          thesis_data()["table9"][BASE]["relative_error"])
    return folder / "summary.json"


def level_off_speed(points: list[dict[str, Any]]) -> float | None:
    """The lowest speed from which SI stays within the uncertainty of the highest SI:
    SI(N') >= SI_max - sqrt(h(N')^2 + h_max^2) for every N' >= N."""
    pts = sorted((p for p in points if p.get("SI") is not None), key=lambda p: p["rpm"])
    if len(pts) < 2:
        return None
    top = max(pts, key=lambda p: p["SI"])
    h_top = top.get("SI_half_width_95") or 0.0
    level = None
    for p in reversed(pts):
        if p["SI"] >= top["SI"] - math.hypot(p.get("SI_half_width_95") or 0.0, h_top):
            level = p["rpm"]
        else:
            break
    return level


#: the shipped sweeps whose records make the speed study, one force set each
RPM_STUDIES = ("thesis-rpm", "thesis-rpm-pinelli-vm")


def rpm_study(folder: Path) -> dict[str, Any]:
    """summary.json of the speed study: per force set (sub-folder), each speed's record."""
    data = thesis_data()
    sets = {}
    for sub in sorted(p for p in folder.iterdir() if p.is_dir()):
        points = []
        for name, rec in load_records(sub).items():
            if not name.startswith("rpm-"):
                continue
            row = member_row(name, rec)
            points.append({**row, "rpm": float(name[4:])})
        points.sort(key=lambda p: p["rpm"])
        if points:
            sets[sub.name] = {"points": points, "level_off_rpm": level_off_speed(points),
                              "cost": study_cost(points)}
    exp = data["experiment"]["550"]
    return {"study": "thesis-rpm", "force_sets": sets,
            "experiment_550": {"rpm": 550, "SI": exp["SI"], "DI": exp["DI"]},
            "thesis": {"max_SI": data["simulation_max_SI"],
                       "plateau": "SI and DI rise with speed, then plateau at their maxima, "
                                  "reached at higher speeds than in the experiment (§5.1)"},
            "level_off_rule": "the lowest speed from which SI stays within "
                              "sqrt(h^2 + h_max^2) of the highest SI"}


def error_cost_figure(groups: dict[str, list[dict[str, Any]]], path: Path,
                      thesis_error: float | None = None) -> Path:
    """Each member's Eq. 67 error against its core-hours here, one marker per group
    (forked or from rest, or a force set), labelled; the thesis's base error as a line."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.8))
    for (label, rows), mark in zip(groups.items(), "osD^v", strict=False):
        rows = [r for r in rows if r.get("relative_error_eq67_percent") is not None]
        ax.plot([r["core_hours"] for r in rows],
                [r["relative_error_eq67_percent"] for r in rows], mark, label=label)
        for r in rows:
            ax.annotate(r["member"], (r["core_hours"], r["relative_error_eq67_percent"]),
                        fontsize=7, xytext=(3, 3), textcoords="offset points")
    if thesis_error is not None:
        ax.axhline(thesis_error, color="grey", ls="--", label="thesis 1C (Table 9)")
    ax.set_xlabel("cost here (core-hours)")
    ax.set_ylabel("Eq. 67 error (%)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def rpm_figure(study: dict[str, Any], path: Path) -> Path:
    """SI and DI against speed for each force set, the experiment at 550 RPM and the
    thesis's simulated maximum SI."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6), sharex=True)
    for name, s in study["force_sets"].items():
        n = [p["rpm"] for p in s["points"]]
        for ax, k in zip(axes, ("SI", "DI"), strict=True):
            ax.errorbar(n, [p[k] for p in s["points"]],
                        yerr=[p[f"{k}_half_width_95"] or 0 for p in s["points"]],
                        marker="o", capsize=3, label=name)
    e = study["experiment_550"]
    for ax, k in zip(axes, ("SI", "DI"), strict=True):
        ax.plot([e["rpm"]], [e[k]], "ks", label="experiment (ERT)")
        ax.set_xlabel("impeller speed (RPM)")
        ax.set_ylabel(k)
        ax.grid(alpha=0.3)
    axes[0].axhline(study["thesis"]["max_SI"], color="grey", ls="--",
                    label="thesis: simulated max SI")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def rpm_markdown(study: dict[str, Any]) -> str:
    lines = ["# The speed study at tank scale (the thesis's Fig. 16)", "",
             f"Experiment at 550 RPM: SI {study['experiment_550']['SI']}, DI "
             f"{study['experiment_550']['DI']}. Thesis: simulated maximum SI "
             f"{study['thesis']['max_SI']}; {study['thesis']['plateau']}.", "",
             "![SI and DI against speed](si_di_vs_rpm.png)", "",
             f"![Eq. 67 error against cost]({ERROR_COST_PNG})", ""]
    for name, s in study["force_sets"].items():
        lines += [f"## {name}", "", "| RPM | SI | DI | error | start | wall (h) |",
                  "|---|---|---|---|---|---|"]
        for p in s["points"]:
            start = p["start"]
            how = "rest" if start.get("from") != "fork" else \
                f"fork of {start.get('parent_case')} at {start.get('time')} s"
            lines.append(f"| {p['rpm']:g} | {_pm(p['SI'], p['SI_half_width_95'])} | "
                         f"{_pm(p['DI'], p['DI_half_width_95'])} | "
                         f"{_pct(p['relative_error_eq67_percent'])} | {how} | "
                         f"{_f((p['wall_time_s'] or 0) / 3600, 2)} |")
        lo = s["level_off_rpm"]
        lines += ["", f"SI levels off from {lo:g} RPM ({study['level_off_rule']})."
                  if lo is not None else "Too few speeds to tell where SI levels off.", ""]
    return "\n".join(lines)


def write_rpm_study(folder: Path) -> Path:
    study = rpm_study(folder)
    (folder / "summary.json").write_text(json.dumps(study, indent=2) + "\n")
    if study["force_sets"]:
        rpm_figure(study, folder / "si_di_vs_rpm.png")
        error_cost_figure({name: s["points"] for name, s in study["force_sets"].items()},
                          folder / ERROR_COST_PNG)
    (folder / "summary.md").write_text(rpm_markdown(study))
    return folder / "summary.json"
