"""Simultaneous-arrival metrics: a pure function of a WorldResult flown with the 'arrival' planner.

Arrival time per vehicle: the first time its dense truth track (while active) comes within the goal
tolerance of its goal, interpolated between truth samples; the goals and the tolerance are read from
the planner steps' info (``info['goals']``, ``info['goal_tolerance_m']``). When the track never gets
there (or no goal is known) the world's own ``arrivals_s`` (planner-step resolution) is used. Vehicles
that dropped out without arriving are listed apart and do not enter the spread.

Convergence: per planner step, the spread (max - min over active vehicles) of the coordination variable
``info['consensus_s']`` and of the predicted arrival times ``info['predicted_arrival_s']``; the
convergence time is the first step after which the consensus spread stays below ``tol_s``.

Time at a speed limit: per vehicle, planner-step time whose speed command sat on a band edge
(``info['at_speed_limit']``), and truth time whose horizontal speed was within ``limit_tol_mps`` of an edge.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from harness.sim.results import WorldResult


def _first_crossing(t: np.ndarray, d: np.ndarray, G: float) -> float | None:
    idx = np.nonzero(d <= G)[0]
    if len(idx) == 0:
        return None
    k = int(idx[0])
    if k == 0:
        return float(t[0])
    d0, d1 = float(d[k - 1]), float(d[k])
    f = (d0 - G) / (d0 - d1) if d0 != d1 else 1.0
    return float(t[k - 1] + f * (t[k] - t[k - 1]))


def arrival_metrics(world: WorldResult, tol_s: float = 0.5, limit_tol_mps: float = 0.5) -> dict[str, Any]:
    """Arrival times (s), spread (s), convergence series and time at speed limits of one world.

    tol_s: consensus spread counted as converged (s). limit_tol_mps: how near a band edge counts as at
    the limit for the truth speed (m/s). Returns a JSON-ready dict with stable keys.
    """
    goals, limits, G, coordination = _planner_facts(world)
    vehicles = sorted(set(world.tracks) | set(world.arrivals_s) | set(goals))
    arrival = {v: _arrival_time(world, v, goals, G) for v in vehicles}
    arrived = {v: t for v, t in arrival.items() if t is not None}
    spread = (max(arrived.values()) - min(arrived.values())) if len(arrived) >= 2 else (0.0 if arrived else None)
    t_steps, cons_spread, pred_spread, conv_t = _convergence(world, tol_s)
    cmd_limit, track_limit = _time_at_limits(world, vehicles, limits, t_steps, limit_tol_mps)
    dropped = sorted(v for v in vehicles if arrival.get(v) is None)
    return {
        "world": world.world,
        "coordination": coordination,
        "arrival_s": arrival,
        "arrived": sorted(arrived),
        "not_arrived": dropped,
        "earliest_s": min(arrived.values()) if arrived else None,
        "latest_s": max(arrived.values()) if arrived else None,
        "spread_s": spread,
        "convergence": {
            "t_s": t_steps,
            "consensus_spread_s": cons_spread,
            "predicted_arrival_spread_s": pred_spread,
            "converged_at_s": conv_t,
            "tol_s": tol_s,
            "initial_consensus_spread_s": cons_spread[0] if cons_spread else None,
        },
        "time_at_speed_limit_cmd_s": cmd_limit,
        "time_at_speed_limit_track_s": track_limit,
    }


def side_by_side(coordinated: dict[str, Any], baseline: dict[str, Any]) -> str:
    """A small markdown table of two arrival_metrics results (coordinated vs uncoordinated baseline)."""
    vs = sorted(set(coordinated["arrival_s"]) | set(baseline["arrival_s"]))

    def f(x: float | None) -> str:
        return "-" if x is None else f"{x:.2f}"

    rows = ["| vehicle | coordinated arrival (s) | baseline arrival (s) |", "|---|---|---|"]
    rows += [f"| {v} | {f(coordinated['arrival_s'].get(v))} | {f(baseline['arrival_s'].get(v))} |" for v in vs]
    rows.append(f"| **spread** | {f(coordinated['spread_s'])} | {f(baseline['spread_s'])} |")
    return "\n".join(rows)


def _planner_facts(world: WorldResult) -> tuple[dict[str, np.ndarray], dict[str, tuple[float, float]], float | None,
                                                bool | None]:
    """What the planner reported in its step info: goals (m), speed bands (m/s), goal tolerance (m), coordination."""
    goals: dict[str, np.ndarray] = {}
    limits: dict[str, tuple[float, float]] = {}
    G = None
    coordination = None
    for st in world.steps:
        for v, g in st.info.get("goals", {}).items():
            goals[v] = np.asarray(g, float)
        for v, b in st.info.get("speed_limits_mps", {}).items():
            limits[v] = (float(b[0]), float(b[1]))
        if G is None and "goal_tolerance_m" in st.info:
            G = float(st.info["goal_tolerance_m"])
        if coordination is None and "coordination" in st.info:
            coordination = bool(st.info["coordination"])
    return goals, limits, G, coordination


def _arrival_time(world: WorldResult, v: str, goals: dict[str, np.ndarray], G: float | None) -> float | None:
    """When v's truth first entered its goal circle (s), else the planner's reported arrival, else None."""
    tr = world.tracks.get(v)
    ta = None
    if tr is not None and v in goals and G is not None and len(tr.t_s):
        act = np.asarray(tr.active, bool)
        d = np.linalg.norm(np.asarray(tr.pos_m)[:, :2] - goals[v][None, :], axis=1)
        d = np.where(act, d, np.inf)
        # The sample on which the vehicle was marked arrived counts too: include the first inactive one.
        first_off = np.nonzero(~act)[0]
        if len(first_off) and first_off[0] > 0:
            k = first_off[0]
            d[k] = float(np.linalg.norm(np.asarray(tr.pos_m)[k, :2] - goals[v]))
        ta = _first_crossing(np.asarray(tr.t_s, float), d, G)
    if ta is None:
        w = world.arrivals_s.get(v)
        ta = None if w is None or (isinstance(w, float) and math.isnan(w)) else float(w)
    return ta


def _convergence(world: WorldResult, tol_s: float) -> tuple[list[float], list[float], list[float], float | None]:
    """Per planner step: its time, the consensus spread and the predicted-arrival spread (s); and the time from
    which the consensus spread stays within tol_s (s), or None."""
    t_steps, cons_spread, pred_spread = [], [], []
    for st in world.steps:
        c = [x for x in st.info.get("consensus_s", {}).values() if x is not None and math.isfinite(x)]
        p = [x for x in st.info.get("predicted_arrival_s", {}).values() if x is not None and math.isfinite(x)]
        t_steps.append(float(st.t_s))
        cons_spread.append(float(max(c) - min(c)) if len(c) >= 2 else 0.0)
        pred_spread.append(float(max(p) - min(p)) if len(p) >= 2 else 0.0)
    conv_t = None
    for k in range(len(cons_spread)):
        if all(x <= tol_s for x in cons_spread[k:]):
            conv_t = t_steps[k]
            break
    return t_steps, cons_spread, pred_spread, conv_t


def _time_at_limits(world: WorldResult, vehicles: list[str], limits: dict[str, tuple[float, float]],
                    t_steps: list[float], limit_tol_mps: float) -> tuple[dict[str, float], dict[str, float]]:
    """Seconds each vehicle spent at a speed-band edge: as commanded, and as flown (truth within limit_tol_mps)."""
    dt_steps: np.ndarray | list[float] = np.diff(t_steps, append=t_steps[-1] + (t_steps[-1] - t_steps[-2] if len(t_steps) > 1 else 0.0)) if t_steps else []
    cmd_limit = {v: 0.0 for v in vehicles}
    for st, dt in zip(world.steps, dt_steps):
        for v, at in st.info.get("at_speed_limit", {}).items():
            if at:
                cmd_limit[v] = cmd_limit.get(v, 0.0) + float(dt)
    track_limit: dict[str, float] = {}
    for v, tr in world.tracks.items():
        if v not in limits or len(tr.t_s) < 2:
            continue
        lo, hi = limits[v]
        sp = np.linalg.norm(np.asarray(tr.vel_mps)[:, :2], axis=1)
        dts = np.diff(np.asarray(tr.t_s, float), append=float(tr.t_s[-1]))
        on = ((sp <= lo + limit_tol_mps) | (sp >= hi - limit_tol_mps)) & np.asarray(tr.active, bool)
        track_limit[v] = float(np.sum(dts[on]))
    return cmd_limit, track_limit
