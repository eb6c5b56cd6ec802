"""``harness compare``: a run's linear twin against its 6-DOF world, or two runs side by side, read from
their report.json (the analysis, never recomputed)."""
from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from harness.scenario.model import ScenarioError


def load_report(run: str) -> dict:
    p = Path(run) / "report.json"
    if not p.is_file():
        hint = " (the run did not finish: PARTIAL marker present)" if (Path(run) / "PARTIAL").exists() else ""
        raise ScenarioError(f"{run}: no report.json{hint}")
    try:
        return json.loads(p.read_text())
    except (ValueError, OSError) as exc:
        raise ScenarioError(f"{p}: not a readable report ({exc})") from None


def pair_rows(a: Mapping[str, Any], b: Mapping[str, Any]) -> list[dict[str, Any]]:
    """Per pair of world a: its minimum separation in a and in b and the difference (b - a), m."""
    pb = {(p["a"], p["b"]): p for p in b["pairs"]}
    rows = []
    for p in a["pairs"]:
        q = pb.get((p["a"], p["b"]))
        sa, sb = p["min_separation_m"], (q["min_separation_m"] if q else None)
        rows.append({"a": p["a"], "b": p["b"], "min_separation_a_m": sa, "min_separation_b_m": sb,
                     "difference_m": (sb - sa) if (sa is not None and sb is not None) else None})
    return rows


def _f(x, nd=1, w=10) -> str:
    return f"{'n/a':>{w}}" if x is None else f"{x:{w}.{nd}f}"


def _world_of(rep: dict, run: str, world: str | None) -> str:
    ws = rep["worlds"]
    if world is not None:
        if world not in ws:
            raise ScenarioError(f"{run}: no world {world!r}; it has: {', '.join(ws)}")
        return world
    return "jsbsim" if "jsbsim" in ws else next(iter(ws))


def compare(runs: list[str], world: str | None = None) -> str:
    """The comparison as text (what ``harness compare`` prints)."""
    if not 1 <= len(runs) <= 2:
        raise ScenarioError("compare takes RUN (linear vs 6-DOF) or RUN_A RUN_B")
    reps = [load_report(r) for r in runs]
    lines = []
    if len(reps) == 1:
        rep = reps[0]
        if not {"linear", "jsbsim"} <= set(rep["worlds"]):
            raise ScenarioError(f"{runs[0]}: needs both worlds to compare them; it has {', '.join(rep['worlds'])}")
        cols = [(f"{runs[0]} linear", rep["worlds"]["linear"], rep), (f"{runs[0]} jsbsim", rep["worlds"]["jsbsim"], rep)]
    else:
        cols = [(f"{r} {_world_of(rep, r, world)}", rep["worlds"][_world_of(rep, r, world)], rep) for r, rep in zip(runs, reps)]
        (_, _, ra), (_, _, rb) = cols
        for key in ("scenario", "seed", "separation_L_m"):
            if ra.get(key) != rb.get(key):
                lines.append(f"warning: the runs differ in {key}: {ra.get(key)!r} vs {rb.get(key)!r}")
        if ra.get("planner", {}).get("options") != rb.get("planner", {}).get("options"):
            lines.append("warning: the runs' planner options differ")
    (na, a, ra), (nb, b, rb) = cols
    lines += [f"A = {na}  (L = {ra['separation_L_m']:g} m)", f"B = {nb}  (L = {rb['separation_L_m']:g} m)",
              "", f"{'pair':<16}{'A (m)':>10}{'B (m)':>10}{'B - A':>10}"]
    for row in pair_rows(a, b):
        lines.append(f"{row['a'] + '-' + row['b']:<16}{_f(row['min_separation_a_m'])}{_f(row['min_separation_b_m'])}"
                     f"{_f(row['difference_m'])}")
    lines.append(f"{'minimum':<16}{_f(a['min_separation_m'])}{_f(b['min_separation_m'])}")
    lines.append(f"{'max w/F_w':<16}{_f(a['disturbance_audit']['max_ratio'], 2)}{_f(b['disturbance_audit']['max_ratio'], 2)}")
    lines.append(f"{'infeasible':<16}{a['planner_health']['infeasible']:>10}{b['planner_health']['infeasible']:>10}")
    def mean(w, key):
        xs = [r[key] for r in (w.get("path_efficiency") or {}).values() if r.get(key) is not None]
        return sum(xs) / len(xs) if xs else None

    lines.append(f"{'extra path %':<16}{_f(mean(a, 'extra_pct'), 2)}{_f(mean(b, 'extra_pct'), 2)}  (mean per aircraft)")
    lines.append(f"{'delay (s)':<16}{_f(mean(a, 'delay_s'))}{_f(mean(b, 'delay_s'))}  (mean, against the route flown alone at V)")
    if "arrival" in a or "arrival" in b:
        sa, sb = (a.get("arrival") or {}).get("spread_s"), (b.get("arrival") or {}).get("spread_s")
        lines.append(f"{'arrival spread':<16}{_f(sa, 3)}{_f(sb, 3)}  (s)")
    lines += ["", f"verdict A: {a['verdict']}", f"verdict B: {b['verdict']}"]
    return "\n".join(lines)
