"""The audit of the planner's assumptions and its health, from the loop's planner steps.

Disturbance: at each planner step k the equivalent disturbance of each aircraft in the problem is
w_k = B^+ (x_{k+1} - A x_k) - u_k, from the exact truth states x_k, x_{k+1} the loop recorded at the two
steps and the input u_k of the plan the aircraft was given for [t_k, t_k + T) (its newest plan: the one
made at k, or an older one when step k was skipped). It is compared with the bound F_w the planner
assumed. The last step before an aircraft arrives is audited like any other (the loop records the
truth at the arrival step before the aircraft leaves).

A ratio counts as exceeding the bound only beyond a relative tolerance (:data:`RATIO_TOL`): the linear
twin's worst-case disturbance sits exactly on the bound, and rounding must not call that broken.
Units: m, s, m/s, m/s^2.
"""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from harness.sim.results import WorldResult
from planners.contract import Plan, VehicleLimits, held_input
from planners.model.linear_model import double_integrator

RATIO_TOL = 1e-6  # relative: ||w|| / F_w > 1 + RATIO_TOL is an exceedance
# With a bound of zero (a nominal planner, no margins) a ratio has no scale: a step exceeds it when its
# disturbance is above rounding of the state propagation (m/s^2), and is exactly on it (ratio 0) otherwise.
ZERO_BOUND_TOL_MPS2 = 1e-9
SPEED_TOL = 1e-6  # relative, for the speed band


def phase_of(t_s: float, first_t_s: float, last_t_s: float | None) -> str:
    """'start-up' (the aircraft's first planner step), 'at arrival' (its last step before it arrived)
    or 'in flight'."""
    if abs(t_s - first_t_s) < 1e-9:
        return "start-up"
    if last_t_s is not None and abs(t_s - last_t_s) < 1e-9:
        return "at arrival"
    return "in flight"


def disturbance_series(world: WorldResult, T_s: float, limits: Mapping[str, VehicleLimits],
                       wind_mps: tuple[float, float] = (0.0, 0.0)) -> dict[str, dict[str, np.ndarray]]:
    """Per aircraft: t_s (step times), w_mps2 (n, 2), w_inf_mps2, ratio (w_inf / F_w), speed_mps at t_k
    (relative to the world's steady wind, east and north in m/s, as the planner bounds it),
    accel_inf_mps2 = ||u_k + w_k||_inf (the acceleration actually flown), phase per step."""
    A, B = double_integrator(T_s)
    Bp = np.linalg.pinv(B)
    steps = world.steps
    last_plan: dict[str, Plan] = {}
    rows: dict[str, dict[str, list]] = {}
    first: dict[str, float] = {}
    for k, st in enumerate(steps):
        last_plan.update(st.plans)
        nxt = steps[k + 1] if k + 1 < len(steps) else None
        for v in st.active:
            first.setdefault(v, st.t_s)
            if v in st.arrived or nxt is None or v not in st.truth or v not in nxt.truth:
                continue
            if abs(nxt.t_s - st.t_s - T_s) > 1e-6:
                continue
            x0, x1 = st.truth[v], nxt.truth[v]
            u = held_input(last_plan.get(v), st.t_s)
            w = Bp @ (x1 - A @ x0) - u
            d = rows.setdefault(v, {"t_s": [], "w_mps2": [], "speed_mps": [], "accel_inf_mps2": []})
            d["t_s"].append(st.t_s)
            d["w_mps2"].append(w)
            d["speed_mps"].append(float(np.hypot(x0[2] - wind_mps[0], x0[3] - wind_mps[1])))
            d["accel_inf_mps2"].append(float(np.max(np.abs(u + w))))
    res = {}
    for v, d in rows.items():
        w = np.array(d["w_mps2"]).reshape(-1, 2)
        winf = np.max(np.abs(w), axis=1)
        fw = limits[v].f_w_mps2
        t = np.array(d["t_s"])
        arr = world.arrivals_s.get(v)
        last = (arr - T_s) if arr is not None else None
        res[v] = {"t_s": t, "w_mps2": w, "w_inf_mps2": winf,
                  "ratio": winf / fw if fw > 0 else np.where(winf > ZERO_BOUND_TOL_MPS2, np.inf, 0.0),
                  "speed_mps": np.array(d["speed_mps"]), "accel_inf_mps2": np.array(d["accel_inf_mps2"]),
                  "phase": [phase_of(x, first[v], last) for x in t]}
    return res


def _event(v: str, s: Mapping[str, Any], i: int) -> dict[str, Any]:
    return {"vehicle": v, "t_s": float(s["t_s"][i]), "ratio": float(s["ratio"][i]),
            "w_inf_mps2": float(s["w_inf_mps2"][i]), "phase": s["phase"][i]}


def disturbance_audit(series: Mapping[str, Mapping[str, Any]], limits: Mapping[str, VehicleLimits]) -> dict[str, Any]:
    """The disturbance bound, the speed band and the force bound, audited per step."""
    first = worst = None
    steps_exceeding = 0
    per_vehicle: dict[str, Any] = {}
    speed_exc = []
    for v, s in series.items():
        lim = limits[v]
        r = s["ratio"]
        exceed = np.flatnonzero(r > 1.0 + RATIO_TOL)
        steps_exceeding += int(exceed.size)
        if exceed.size:
            cand = _event(v, s, int(exceed[0]))
            if first is None or cand["t_s"] < first["t_s"]:
                first = cand
        if r.size:
            i = int(np.argmax(r))
            if worst is None or r[i] > worst["ratio"]:
                worst = _event(v, s, i)
        sp = s["speed_mps"]
        lo = np.flatnonzero(sp < lim.v_min_mps * (1 - SPEED_TOL)) if lim.v_min_mps > 0 else np.zeros(0, int)
        hi = np.flatnonzero(sp > lim.v_max_mps * (1 + SPEED_TOL))
        for idx, kind in ((lo, "below_v_min"), (hi, "above_v_max")):
            if idx.size:
                j = int(idx[np.argmin(sp[idx])] if kind == "below_v_min" else idx[np.argmax(sp[idx])])
                speed_exc.append({"vehicle": v, "kind": kind, "steps": int(idx.size),
                                  "first_t_s": float(s["t_s"][idx[0]]), "phase": s["phase"][int(idx[0])],
                                  "worst_speed_mps": float(sp[j]), "worst_t_s": float(s["t_s"][j]),
                                  "limit_mps": lim.v_min_mps if kind == "below_v_min" else lim.v_max_mps})
        per_vehicle[v] = {
            "bound_mps2": lim.f_w_mps2,
            "max_w_inf_mps2": float(s["w_inf_mps2"].max()) if r.size else 0.0,
            "max_ratio": float(r.max()) if r.size else 0.0,
            "t_max_ratio_s": float(s["t_s"][int(np.argmax(r))]) if r.size else None,
            "p99_w_inf_mps2": float(np.percentile(s["w_inf_mps2"], 99)) if r.size else 0.0,
            "steps": int(r.size),
            "steps_exceeding": int(exceed.size),
            "max_accel_inf_mps2": float(s["accel_inf_mps2"].max()) if r.size else 0.0,
            "force_bound_mps2": lim.f_max_mps2,
        }
    bounds = sorted({limits[v].f_w_mps2 for v in series})
    return {
        "bound": bounds[0] if len(bounds) == 1 else {v: limits[v].f_w_mps2 for v in series},
        "ratio_tolerance": RATIO_TOL,
        "max_ratio": worst["ratio"] if worst else 0.0,
        "worst": worst,
        "steps_exceeding": steps_exceeding,
        "steps": int(sum(s["ratio"].size for s in series.values())),
        "first_exceedance": first,
        "speed_excursions": speed_exc,
        "per_vehicle": per_vehicle,
    }


def planner_health(world: WorldResult) -> dict[str, Any]:
    """Deterministic counts of the planner's work (no wall-clock figure: those are in :func:`solve_timing`)."""
    stats = [s for step in world.steps for s in step.stats]
    work = [s.work for s in stats]
    return {
        "steps": sum(1 for s in world.steps if not s.final),
        "steps_skipped": sum(1 for s in world.steps if s.skipped),
        "subproblems": len(stats),
        "timeouts": sum(1 for s in stats if s.timed_out),
        "fallbacks": sum(1 for s in stats if s.fallback),
        "infeasible": sum(1 for s in stats if s.infeasible),
        "candidate_infeasible": sum(1 for s in stats if s.candidate_feasible is False),
        "stale_states": sum(len(s.stale) for s in world.steps),
        "predicted_plans": sum(len(s.predicted) for s in world.steps),
        "work_total": int(sum(work)),
        "work_max": int(max(work, default=0)),
    }


def _summary(x: np.ndarray) -> dict[str, float | None]:
    if x.size == 0:
        return {"mean": None, "max": None, "min": None, "p95": None}
    return {"mean": float(x.mean()), "max": float(x.max()), "min": float(x.min()), "p95": float(np.percentile(x, 95))}


def solve_timing(world: WorldResult) -> dict[str, Any]:
    """Wall-clock solve figures (s): per step (sum over the sequential sub-problems) and per sub-problem.
    Measurements of this machine, reported under ``timing`` only."""
    per_step = np.array([sum(s.time_s for s in st.stats) for st in world.steps if st.stats])
    per_sub = np.array([s.time_s for st in world.steps for s in st.stats])
    return {"step_time_s": _summary(per_step), "subproblem_time_s": _summary(per_sub), "wall_time_s": world.wall_time_s}
