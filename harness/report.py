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
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from harness import analysis
from harness.result import RunResult, WorldResult
from planners.base import VehicleLimits

SCHEMA_VERSION = 1
LINK_SUMMARY_KEYS = ("sent", "received", "lost", "corrupted", "crc_failures", "duplicated", "reordered",
                     "rejected_unsigned", "rejected_wrong_key", "rejected_replayed")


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


def _clean(x: Any) -> Any:
    """JSON-safe: numpy to Python, non-finite floats to None."""
    if isinstance(x, dict):
        return {str(k): _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    if isinstance(x, np.ndarray):
        return _clean(x.tolist())
    if isinstance(x, (np.floating, float)):
        f = float(x)
        return f if math.isfinite(f) else None
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, (np.bool_,)):
        return bool(x)
    return x


def world_report(world: WorldResult, L_m: float, T_s: float, limits: Mapping[str, VehicleLimits],
                 assigned_z_m: Mapping[str, float] | None = None, guarantees_separation: bool = True) -> dict[str, Any]:
    series = analysis.pair_series(world)
    pairs = analysis.pair_metrics(series, L_m)
    mins = [p["min_separation_m"] for p in pairs if p["min_separation_m"] is not None]
    min_sep = min(mins) if mins else None
    worst = min((p for p in pairs if p["min_separation_m"] is not None), key=lambda p: p["min_separation_m"], default=None)
    dseries = analysis.disturbance_series(world, T_s, limits)
    audit = analysis.disturbance_audit(dseries, limits)
    health = analysis.planner_health(world)
    v = analysis.verdict(min_sep, L_m, audit, health, world.diverged, world.link, guarantees_separation)
    sep_events = analysis.separation_events(series, L_m)
    rep: dict[str, Any] = {
        "verdict": v["verdict"],
        "explanation": v["explanation"],
        "broken_assumptions": v["broken_assumptions"],
        "min_separation_m": min_sep,
        "worst_pair": [worst["a"], worst["b"]] if worst else None,
        "time_inside_L_s": float(sum(p["time_inside_L_s"] for p in pairs)),
        "nmac": any(p["nmac"] for p in pairs),
        "pairs": pairs,
        "arrivals": {vid: {"t_s": t, "reached": t is not None} for vid, t in world.arrivals_s.items()},
        "diverged": world.diverged,
        "disturbance_audit": audit,
        "planner_health": health,
        "separation_events": sep_events,
        "events": [{"t_s": e.t_s, "kind": e.kind, "vehicle": e.vehicle, "text": e.text} for e in world.events],
        "sim_time_s": float(max((tr.t_s[-1] for tr in world.tracks.values() if tr.t_s.size), default=0.0)),
        "wall_time_s": world.wall_time_s,
        "info": world.info,
    }
    rep["flight"] = flight_envelope(world, assigned_z_m)
    if world.link is not None:
        rep["link"] = world.link
    return rep


def flight_envelope(world: WorldResult, assigned_z_m: Mapping[str, float] | None) -> dict[str, Any]:
    """Per aircraft: worst altitude deviation from the assigned altitude (m), min/max airspeed (m/s),
    max bank (deg), min height above ground (m), from the truth samples while in the problem."""
    out = {}
    for vid, tr in world.tracks.items():
        m = tr.active
        if not m.any():
            continue
        row: dict[str, Any] = {}
        ch = tr.channels
        if assigned_z_m and vid in assigned_z_m:
            # Height above the flat ground is what the autopilot holds (ENU z sags by d^2/2R with range).
            z = ch["agl_m"][m] if "agl_m" in ch else tr.pos_m[m, 2]
            row["max_altitude_error_m"] = float(np.max(np.abs(z - assigned_z_m[vid])))
        if "airspeed_mps" in ch:
            row["min_airspeed_mps"] = float(ch["airspeed_mps"][m].min())
            row["max_airspeed_mps"] = float(ch["airspeed_mps"][m].max())
        if tr.att_rad is not None:
            row["max_bank_deg"] = float(np.degrees(np.max(np.abs(tr.att_rad[m, 0]))))
        if "agl_m" in ch:
            row["min_agl_m"] = float(ch["agl_m"][m].min())
        out[vid] = row
    return out


def build_report(result: RunResult, limits: Mapping[str, VehicleLimits]) -> dict[str, Any]:
    scn = result.scenario
    L = scn.planner.separation_L_m
    assigned = {a.id: a.altitude_m - scn.origin.alt_m for a in scn.aircraft}
    claims = scn.planner.name != "arrival"  # user planners are held to separation: that is what is validated
    worlds = {name: world_report(w, L, scn.planner.T_s, limits, assigned, claims) for name, w in result.worlds.items()}
    planner = {name: w["planner_health"] for name, w in worlds.items()}
    rep = {
        "schema_version": SCHEMA_VERSION,
        "scenario": scn.name,
        "seed": scn.seed,
        "separation_L_m": L,
        "frame": "local ENU about the scenario origin (x east, y north, z up), metres",
        "planner": {"name": scn.planner.name, "T_s": scn.planner.T_s, "horizon": scn.planner.horizon,
                    "per_world": planner,
                    "init": next((s.info.get("init") for w in result.worlds.values() for s in w.steps[:1] if s.info.get("init")), None)},
        "limits": {vid: vars(lim) for vid, lim in limits.items()},
        "worlds": worlds,
    }
    if "linear" in worlds and "jsbsim" in worlds:
        rep["comparison"] = compare_worlds(worlds["linear"], worlds["jsbsim"])
    if scn.planner.name == "arrival":
        from harness.arrival_report import arrival_metrics

        for name, w in result.worlds.items():
            worlds[name]["arrival"] = arrival_metrics(w)
        rep["baseline"] = {
            "what": "the same scenario flown with planner.options.coordination=false (own path, own speed)",
            "worlds": {name: {"arrival": arrival_metrics(w),
                              "min_separation_m": world_report(w, L, scn.planner.T_s, limits, assigned, False)["min_separation_m"]}
                       for name, w in result.baselines.items()},
        }
    return _clean(rep)


def compare_worlds(a: Mapping[str, Any], b: Mapping[str, Any]) -> list[dict[str, Any]]:
    """Per pair: minimum separation in world a and world b and their difference (b - a)."""
    pb = {(p["a"], p["b"]): p for p in b["pairs"]}
    rows = []
    for p in a["pairs"]:
        q = pb.get((p["a"], p["b"]))
        sa, sb = p["min_separation_m"], q["min_separation_m"] if q else None
        rows.append({"a": p["a"], "b": p["b"], "min_separation_a_m": sa, "min_separation_b_m": sb,
                     "difference_m": (sb - sa) if (sa is not None and sb is not None) else None})
    return rows


def truth_csv(world: WorldResult) -> str:
    """t_s,aircraft,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps in the planner's local ENU frame, active samples only."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["t_s", "aircraft", "x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps"])
    rows = []
    for vid, tr in world.tracks.items():
        for i in np.flatnonzero(tr.active):
            rows.append((tr.t_s[i], vid, *tr.pos_m[i], *tr.vel_mps[i]))
    rows.sort(key=lambda r: (round(r[0], 6), r[1]))
    for r in rows:
        w.writerow([f"{r[0]:.3f}", r[1], *(f"{x:.3f}" for x in r[2:])])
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
        lines += [f"## {name}", "", f"**{w['verdict']}**: {w['explanation']}", ""]
        lines += ["| pair | min sep (m) | t closest (s) | inside L (s) | min horiz (m) | min vert (m) |", "|---|---|---|---|---|---|"]
        for p in w["pairs"]:
            lines.append(f"| {p['a']}-{p['b']} | {_fmt(p['min_separation_m'])} | {_fmt(p['t_closest_s'])} | "
                         f"{_fmt(p['time_inside_L_s'])} | {_fmt(p['min_horizontal_m'])} | {_fmt(p['min_vertical_m'])} |")
        h = w["planner_health"]
        st = h["step_time_s"]
        lines += ["", f"Planner: {h['steps']} steps, step time mean {_fmt(st['mean'], 3)} s, max {_fmt(st['max'], 3)} s; "
                      f"timeouts {h['timeouts']}, fallbacks {h['fallbacks']}, infeasible {h['infeasible']}.",
                  "Arrivals: " + ", ".join(f"{v}: {_fmt(a['t_s'])} s" if a["reached"] else f"{v}: not reached"
                                           for v, a in w["arrivals"].items()), ""]
        fl = w.get("flight", {})
        if fl and any("min_airspeed_mps" in r for r in fl.values()):
            lines += ["Flight: " + "; ".join(
                f"{v}: alt err max {_fmt(r.get('max_altitude_error_m'))} m, airspeed {_fmt(r.get('min_airspeed_mps'))}"
                f"..{_fmt(r.get('max_airspeed_mps'))} m/s, bank max {_fmt(r.get('max_bank_deg'))} deg" for v, r in fl.items()), ""]
        if w["diverged"]:
            lines += ["Diverged: " + "; ".join(f"{k}: {v}" for k, v in w["diverged"].items()), ""]
        if "link" in w:
            lines += ["Link totals: " + "; ".join(
                f"{d}: " + ", ".join(f"{k} {v}" for k, v in w["link"].get(d, {}).get("total", {}).items()
                                     if k in LINK_SUMMARY_KEYS)
                for d in ("vehicle_to_ground", "ground_to_vehicle")), ""]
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


def plot(result: RunResult, limits: Mapping[str, VehicleLimits], run_dir: Path) -> list[str]:
    """Top-down trajectories, separation per pair against time with L, disturbance against its bound."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    scn = result.scenario
    L = scn.planner.separation_L_m
    names = list(result.worlds)
    files = []

    fig, axes = plt.subplots(1, len(names), figsize=(6 * len(names), 5.5), squeeze=False)
    for ax, name in zip(axes[0], names):
        for vid, tr in result.worlds[name].tracks.items():
            m = tr.active
            (ln,) = ax.plot(tr.pos_m[m, 0] / 1000, tr.pos_m[m, 1] / 1000, lw=1.2, label=vid)
            ax.plot(tr.pos_m[0, 0] / 1000, tr.pos_m[0, 1] / 1000, "o", color=ln.get_color())
        for a in scn.aircraft:
            ax.plot(a.goal.x_m / 1000, a.goal.y_m / 1000, "x", color="k")
        ax.set_title(f"{name}: top-down (ENU)")
        ax.set_xlabel("east (km)")
        ax.set_ylabel("north (km)")
        ax.set_aspect("equal")
        ax.legend(fontsize=7)
    fig.tight_layout()
    files.append(_savefig(fig, run_dir, "trajectories.png"))

    fig, axes = plt.subplots(len(names), 1, figsize=(9, 3.5 * len(names)), squeeze=False)
    for ax, name in zip(axes[:, 0], names):
        for (a, b), s in analysis.pair_series(result.worlds[name]).items():
            sep = np.where(s["active"], s["sep_inf_m"], np.nan)
            ax.plot(s["t_s"], sep, lw=1, label=f"{a}-{b}")
        ax.axhline(L, color="r", ls="--", label="L")
        ax.set_ylim(0, max(4 * L, 1))
        ax.set_title(f"{name}: separation (inf-norm) per pair")
        ax.set_xlabel("t (s)")
        ax.set_ylabel("m")
        ax.legend(fontsize=6, ncol=4)
    fig.tight_layout()
    files.append(_savefig(fig, run_dir, "separation.png"))

    fig, axes = plt.subplots(len(names), 1, figsize=(9, 3.2 * len(names)), squeeze=False)
    for ax, name in zip(axes[:, 0], names):
        for vid, d in analysis.disturbance_series(result.worlds[name], scn.planner.T_s, limits).items():
            ax.plot(d["t_s"], d["ratio"], ".-", lw=0.8, label=vid)
        ax.axhline(1.0, color="r", ls="--", label="bound F_w")
        ax.set_title(f"{name}: equivalent disturbance ||w||_inf / F_w")
        ax.set_xlabel("t (s)")
        ax.legend(fontsize=7)
    fig.tight_layout()
    files.append(_savefig(fig, run_dir, "disturbance.png"))
    return files


def _savefig(fig, run_dir: Path, name: str) -> str:
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.savefig(buf, dpi=90, format="png")
    plt.close(fig)
    atomic_write(run_dir / name, buf.getvalue())
    return name
