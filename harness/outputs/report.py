"""Reports: report.json (stable keys), report.md with plots, truth.csv per world; all written atomically.

A run directory is marked partial (a ``PARTIAL`` file) from its creation until the last output is in
place, so a run killed midway is never mistaken for a complete one.
"""
from __future__ import annotations

import csv
import io
import math
import os
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from harness.analysis.world_analysis import WorldAnalysis
from harness.outputs import plots
from harness.sim.results import RunResult, WorldResult
from planners.contract import VehicleLimits

SCHEMA_VERSION = 2


def atomic_write(path: Path, data: bytes | str) -> None:
    """Write a file so that readers see the old file or the whole new one, never a truncated one."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data.encode() if isinstance(data, str) else data)
        # mkstemp creates 0600; a result file should be as readable as any other the user writes
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def json_ready(x: Any) -> Any:
    """JSON-safe: numpy to Python, non-finite floats to None."""
    if isinstance(x, dict):
        return {str(k): json_ready(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [json_ready(v) for v in x]
    if isinstance(x, np.ndarray):
        return json_ready(x.tolist())
    if isinstance(x, (np.floating, float)):
        f = float(x)
        return f if math.isfinite(f) else None
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, (np.bool_,)):
        return bool(x)
    return x


def build_report(result: RunResult, analyses: Mapping[str, WorldAnalysis], limits: Mapping[str, VehicleLimits],
                 baselines: Mapping[str, WorldAnalysis] | None = None) -> dict[str, Any]:
    """report.json: a function of the run's analyses (no wall-clock figure: the caller adds ``timing``)."""
    scn = result.scenario
    worlds = {name: an.to_dict() for name, an in analyses.items()}
    rep = {
        "schema_version": SCHEMA_VERSION,
        "scenario": scn.name,
        "seed": scn.seed,
        "separation_L_m": scn.planner.separation_L_m,
        "vertical_separation_H_m": scn.analysis.vertical_separation_m,
        "frame": "local ENU about the scenario origin (x east, y north, z up), metres",
        "planner": {"name": scn.planner.name, "T_s": scn.planner.T_s, "horizon": scn.planner.horizon,
                    "options": scn.planner.options,
                    "per_world": {name: w["planner_health"] for name, w in worlds.items()},
                    "init": next((s.info.get("init") for w in result.worlds.values() for s in w.steps[:1] if s.info.get("init")), None)},
        "limits": {vid: vars(lim) for vid, lim in limits.items()},
        "worlds": worlds,
    }
    if "linear" in worlds and "jsbsim" in worlds:
        from harness.outputs.compare import pair_rows

        rep["comparison"] = pair_rows(worlds["linear"], worlds["jsbsim"])
    if baselines:
        from planners.contract import capabilities_of

        caps = capabilities_of(scn.planner.planner_class())
        rep["baseline"] = {"what": caps.baseline_label or f"planner options {dict(caps.baseline or {})}",
                           "options": dict(caps.baseline or {}),
                           "worlds": {name: {"arrival": an.arrival, "min_separation_m": an.min_separation_m,
                                             "verdict": an.verdict.verdict} for name, an in baselines.items()}}
    return json_ready(rep)


def truth_csv(world: WorldResult) -> str:
    """t_s,aircraft,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps in the planner's local ENU frame, active samples only,
    in time order (aircraft by id within a time)."""
    rows: list[tuple[Any, ...]] = []
    for vid, tr in world.tracks.items():
        act = np.flatnonzero(tr.active)
        field = _csv_field(vid)
        # Python floats from tolist(): formatting numpy scalars one by one costs twice as much (a long
        # route's truth is 100,000 rows and more)
        pv = np.hstack([tr.pos_m[act], tr.vel_mps[act]]).tolist()
        rows.extend((t, vid, field, *r) for t, r in zip(tr.t_s[act].tolist(), pv))
    rows.sort(key=lambda r: (round(r[0], 6), r[1]))
    fmt = "%.3f,%s,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f\n"
    return "t_s,aircraft,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps\n" + "".join(fmt % (r[0], *r[2:]) for r in rows)


def _csv_field(text: str) -> str:
    """``text`` as one CSV field, quoted as the csv module quotes it where it must be."""
    buf = io.StringIO()
    csv.writer(buf, lineterminator="").writerow([text])
    return buf.getvalue()


def _fmt(x: Any, nd: int = 1) -> str:
    return "n/a" if x is None else f"{x:.{nd}f}"


def markdown(rep: Mapping[str, Any], plots: list[str]) -> str:
    L = rep["separation_L_m"]
    lines = [f"# Run report: {rep['scenario']} (seed {rep['seed']})", "",
             f"Separation L = {L:g} m (inf-norm box, the planner's metric). Frame: {rep['frame']}.", ""]
    lines += ["| world | verdict | min separation (m) | vs L | time inside L (s) | worst pair | NMAC | max w/F_w |",
              "|---|---|---|---|---|---|---|---|"]
    for name, w in rep["worlds"].items():
        ms = w["min_separation_m"]
        lines.append(f"| {name} | {w['verdict']} | {_fmt(ms)} | {_fmt(ms - L if ms is not None else None)} | "
                     f"{_fmt(w['time_inside_L_s'])} | {'-'.join(w['worst_pair']) if w['worst_pair'] else 'n/a'} | "
                     f"{'yes' if w['nmac'] else 'no'} | {_fmt(w['disturbance_audit']['max_ratio'], 2)} |")
    lines.append("")
    for name, w in rep["worlds"].items():
        lines += [f"## {name}", "", f"**{w['verdict']}**", ""] + [f"- {x}" for x in w["explanation"]] + [""]
        lines += ["| pair | min sep (m) | t closest (s) | inside L (s) | min horiz (m) | min vert (m) |", "|---|---|---|---|---|---|"]
        for p in w["pairs"]:
            lines.append(f"| {p['a']}-{p['b']} | {_fmt(p['min_separation_m'])} | {_fmt(p['t_closest_s'])} | "
                         f"{_fmt(p['time_inside_L_s'])} | {_fmt(p['min_horizontal_m'])} | {_fmt(p['min_vertical_m'])} |")
        h = w["planner_health"]
        lines += ["", f"Planner: {h['steps']} steps ({h['steps_skipped']} skipped), {h['subproblems']} sub-problems; "
                      f"budget stops {h['timeouts']}, fallbacks {h['fallbacks']}, infeasible {h['infeasible']}, "
                      f"infeasible candidates {h['candidate_infeasible']}.",
                  "Arrivals: " + ", ".join(f"{v}: {_fmt(a['t_s'])} s" if a["reached"] else f"{v}: not reached"
                                           for v, a in w["arrivals"].items()), ""]
        pe = w.get("path_efficiency") or {}
        if pe:
            lines += ["Path: " + "; ".join(f"{v}: {_fmt(r['extra_m'], 0)} m extra ({_fmt(r['extra_pct'], 2)} %), "
                                           f"delay {_fmt(r['delay_s'])} s" for v, r in pe.items()), ""]
        fl = w.get("flight", {})
        if fl and any("min_airspeed_mps" in r for r in fl.values()):
            lines += ["Flight: " + "; ".join(
                f"{v}: alt err max {_fmt(r.get('max_altitude_error_m'))} m, airspeed {_fmt(r.get('min_airspeed_mps'))}"
                f"..{_fmt(r.get('max_airspeed_mps'))} m/s, bank max {_fmt(r.get('max_bank_deg'))} deg" for v, r in fl.items()), ""]
        if w["diverged"]:
            lines += ["Diverged: " + "; ".join(f"{k}: {v}" for k, v in w["diverged"].items()), ""]
        if w.get("never_arrived"):
            lines += [f"- **{v} never arrived**: {why}." for v, why in w["never_arrived"].items()] + [""]
        ops = w.get("operational_losses") or []
        lines += [f"Losses of separation as ATC counts them (horizontal < L and vertical < H = "
                  f"{w.get('vertical_separation_H_m', 0):g} m): " + ("none." if not ops else "; ".join(
                      f"{o['a']}-{o['b']} from {o['first_t_s']:.1f} s for {o['duration_s']:.1f} s "
                      f"({o['min_horizontal_m']:.0f} m horizontal, {o['min_vertical_m']:.0f} m vertical)" for o in ops)), ""]
        if "link" in w:
            lines += [link_summary(w["link"]), ""]
        if w.get("counterfactual", {}).get("statement"):
            lines += [f"Counterfactual: {w['counterfactual']['statement']}", ""]
    if "baseline" in rep:
        lines += ["## Simultaneous arrival: coordinated against the uncoordinated baseline", "",
                  "| world | coordinated spread (s) | baseline spread (s) | coordinated arrivals (s) |", "|---|---|---|---|"]
        for name, w in rep["worlds"].items():
            a = w.get("arrival", {})
            b = rep["baseline"]["worlds"].get(name, {}).get("arrival", {})
            arr = ", ".join(f"{v}: {_fmt(t, 2)}" for v, t in a.get("arrival_s", {}).items())
            lines.append(f"| {name} | {_fmt(a.get('spread_s'), 3)} | {_fmt(b.get('spread_s'), 3)} | {arr} |")
        lines.append("")
    for p in plots:
        lines += [f"![{p}]({p})", ""]
    return "\n".join(lines)


def link_summary(link: Mapping[str, Any]) -> str:
    """One sentence of what matters on the link: what was lost, late or rejected."""
    parts = []
    for d, name in (("vehicle_to_ground", "telemetry"), ("ground_to_vehicle", "commands")):
        t = link.get(d, {}).get("total", {})
        if not t:
            continue
        bits = [f"{t.get('lost', 0)} of {t.get('sent', 0)} lost"]
        lat = t.get("latency_s") or {}
        if lat.get("max"):
            bits.append(f"latency mean {lat.get('mean', 0):.2f} s, max {lat['max']:.2f} s")
        rej = sum(v for k, v in t.items() if k.startswith("rejected") and isinstance(v, (int, float)))
        bad = t.get("crc_failures", 0)
        if rej or bad:
            bits.append(f"{rej} rejected, {bad} failed CRC")
        parts.append(f"{name} {', '.join(bits)}")
    return "Link: " + "; ".join(parts) + "." if parts else "Link: no traffic."


def plot(result: RunResult, analyses: Mapping[str, WorldAnalysis], run_dir: Path) -> list[str]:
    """The report's figures (harness/outputs/plots.py), written atomically into run_dir; returns their names."""

    return save_figures(run_dir, plots.figures(result, analyses))


def save_figures(run_dir: Path, figures: list[tuple[str, bytes]]) -> list[str]:
    """Write (name, PNG bytes) figures atomically into run_dir; returns their names."""
    return [_save(run_dir, name, data) for name, data in figures]


def _save(run_dir: Path, name: str, data: bytes) -> str:
    atomic_write(run_dir / name, data)
    return name
