"""Separation analysis, disturbance audit and verdict: pure functions of a WorldResult.

Separation is analysed on the dense truth samples (truth_hz, >= 10 Hz), not only at planner steps, and
only while both aircraft of a pair are active (in the problem). The planner's metric is the inf-norm
of the horizontal offset (the box of side 2L the MILP keeps clear); operational figures are the
horizontal (Euclidean) and vertical distances, with NMAC = 500 ft horizontal and 100 ft vertical.
"""
from __future__ import annotations

import math
from itertools import combinations
from typing import Any, Mapping

import numpy as np

from harness.result import WorldResult
from planners.base import VehicleLimits

NMAC_HORIZONTAL_M = 500 * 0.3048
NMAC_VERTICAL_M = 100 * 0.3048


def _aligned(world: WorldResult, a: str, b: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Indices into tracks a and b at common sample times (the tracks share the truth clock)."""
    ta, tb = world.tracks[a].t_s, world.tracks[b].t_s
    # Round to microseconds: both tracks come from one integer tick clock.
    ka, kb = np.round(ta * 1e6).astype(np.int64), np.round(tb * 1e6).astype(np.int64)
    common, ia, ib = np.intersect1d(ka, kb, assume_unique=False, return_indices=True)
    return common / 1e6, ia, ib


def pair_series(world: WorldResult) -> dict[tuple[str, str], dict[str, np.ndarray]]:
    """Per pair (a, b): t_s, sep_inf_m (planner metric), horizontal_m, vertical_m, active (both in problem).

    Samples where either aircraft is inactive are kept with active=False so a plot shows the whole run.
    """
    out: dict[tuple[str, str], dict[str, np.ndarray]] = {}
    for a, b in combinations(world.tracks, 2):
        t, ia, ib = _aligned(world, a, b)
        A, B = world.tracks[a], world.tracks[b]
        d = A.pos_m[ia] - B.pos_m[ib]
        out[(a, b)] = {
            "t_s": t,
            "sep_inf_m": np.max(np.abs(d[:, :2]), axis=1),
            "horizontal_m": np.hypot(d[:, 0], d[:, 1]),
            "vertical_m": np.abs(d[:, 2]),
            "active": A.active[ia] & B.active[ib],
        }
    return out


def _runs_inside(t: np.ndarray, inside: np.ndarray) -> float:
    """Time (s) spent inside: each sample inside counts its sample interval."""
    if t.size < 2 or not inside.any():
        return 0.0
    dt = np.diff(t, append=t[-1] + (t[-1] - t[-2]))
    return float(np.sum(dt[inside]))


def pair_metrics(series: Mapping[tuple[str, str], Mapping[str, np.ndarray]], L_m: float) -> list[dict[str, Any]]:
    """Per pair: minimum separation (planner metric), time of closest approach, time inside L, and the
    operational minima. Pairs never active together get None figures."""
    rows = []
    for (a, b), s in series.items():
        act = s["active"]
        row: dict[str, Any] = {"a": a, "b": b}
        if not act.any():
            row.update(min_separation_m=None, t_closest_s=None, time_inside_L_s=0.0,
                       min_horizontal_m=None, min_vertical_m=None, nmac=False, samples=0)
            rows.append(row)
            continue
        sep = np.where(act, s["sep_inf_m"], np.inf)
        hz = np.where(act, s["horizontal_m"], np.inf)
        # The inf-norm has plateaus (a pass abeam keeps it constant): break ties by horizontal distance.
        i = int(np.lexsort((hz, sep))[0])
        vt = np.where(act, s["vertical_m"], np.inf)
        nmac = bool(np.any(act & (s["horizontal_m"] < NMAC_HORIZONTAL_M) & (s["vertical_m"] < NMAC_VERTICAL_M)))
        row.update(
            min_separation_m=float(sep[i]),
            t_closest_s=float(s["t_s"][i]),
            time_inside_L_s=_runs_inside(s["t_s"], act & (s["sep_inf_m"] < L_m)),
            min_horizontal_m=float(np.min(hz)),
            min_vertical_m=float(np.min(vt)),
            nmac=nmac,
            samples=int(act.sum()),
        )
        rows.append(row)
    return rows


def separation_events(series, L_m: float) -> list[dict[str, Any]]:
    """Times at which a pair's separation fell below L and came back (for the event log)."""
    ev = []
    for (a, b), s in series.items():
        inside = s["active"] & (s["sep_inf_m"] < L_m)
        edges = np.flatnonzero(np.diff(inside.astype(np.int8)))
        state = bool(inside[0]) if inside.size else False
        if state:
            ev.append({"t_s": float(s["t_s"][0]), "kind": "separation_lost", "pair": [a, b]})
        for e in edges:
            state = not state
            t = float(s["t_s"][e + 1])
            ev.append({"t_s": t, "kind": "separation_lost" if state else "separation_regained", "pair": [a, b]})
    return sorted(ev, key=lambda r: r["t_s"])


def zoh_double_integrator(T_s: float) -> tuple[np.ndarray, np.ndarray]:
    """A (4x4), B (4x2) of the 2-D ZOH double integrator for step T_s (s); x = (r, v)."""
    I = np.eye(2)
    Z = np.zeros((2, 2))
    A = np.block([[I, T_s * I], [Z, I]])
    B = np.vstack([0.5 * T_s**2 * I, T_s * I])
    return A, B


def _state_at(track, t_s: float) -> np.ndarray | None:
    """Truth state (x, y, vx, vy) at t_s, linearly interpolated; None when outside the track or inactive."""
    t = track.t_s
    if t.size == 0 or t_s < t[0] - 1e-9 or t_s > t[-1] + 1e-9:
        return None
    i = int(np.clip(np.searchsorted(t, t_s), 1, t.size - 1))
    if not (track.active[i - 1] and track.active[i]):
        return None
    f = (t_s - t[i - 1]) / (t[i] - t[i - 1]) if t[i] > t[i - 1] else 0.0
    pos = track.pos_m[i - 1, :2] + f * (track.pos_m[i, :2] - track.pos_m[i - 1, :2])
    vel = track.vel_mps[i - 1, :2] + f * (track.vel_mps[i, :2] - track.vel_mps[i - 1, :2])
    return np.concatenate([pos, vel])


def disturbance_series(world: WorldResult, T_s: float, limits: Mapping[str, VehicleLimits]) -> dict[str, dict[str, np.ndarray]]:
    """Equivalent disturbance per vehicle and planner step from the truth trajectory:
    w_k = B^+ (x_{k+1} - A x_k) - u_k, u_k the first input of the plan made at step k.

    Returns per vehicle: t_s (step times), w_mps2 (n, 2), w_inf_mps2 (n,), ratio (w_inf / F_w),
    speed_mps (n,) at t_k, accel_inf_mps2 (n,) = ||u_k + w_k||_inf (the acceleration actually flown).
    """
    A, B = zoh_double_integrator(T_s)
    Bp = np.linalg.pinv(B)
    out: dict[str, dict[str, list]] = {}
    for step in world.steps:
        for vid, plan in step.plans.items():
            tr = world.tracks.get(vid)
            if tr is None or plan.n_steps == 0:
                continue
            x0 = _state_at(tr, step.t_s)
            x1 = _state_at(tr, step.t_s + T_s)
            if x0 is None or x1 is None:
                continue
            u = plan.accels_mps2[0]
            w = Bp @ (x1 - A @ x0) - u
            d = out.setdefault(vid, {"t_s": [], "w_mps2": [], "speed_mps": [], "accel_inf_mps2": []})
            d["t_s"].append(step.t_s)
            d["w_mps2"].append(w)
            d["speed_mps"].append(float(np.hypot(x0[2], x0[3])))
            d["accel_inf_mps2"].append(float(np.max(np.abs(u + w))))
    res = {}
    for vid, d in out.items():
        w = np.array(d["w_mps2"]).reshape(-1, 2)
        winf = np.max(np.abs(w), axis=1) if w.size else np.zeros(0)
        fw = limits[vid].f_w_mps2
        res[vid] = {
            "t_s": np.array(d["t_s"]),
            "w_mps2": w,
            "w_inf_mps2": winf,
            "ratio": winf / fw if fw > 0 else np.full_like(winf, np.inf),
            "speed_mps": np.array(d["speed_mps"]),
            "accel_inf_mps2": np.array(d["accel_inf_mps2"]),
        }
    return res


def disturbance_audit(series: Mapping[str, Mapping[str, np.ndarray]], limits: Mapping[str, VehicleLimits]) -> dict[str, Any]:
    """Audit of the planner's assumptions: the disturbance bound, the speed band and the force bound."""
    first = None
    steps_exceeding = 0
    max_ratio = 0.0
    worst = None
    per_vehicle = {}
    speed_exc = []
    for vid, s in series.items():
        lim = limits[vid]
        r = s["ratio"]
        exceed = np.flatnonzero(r > 1.0)
        steps_exceeding += int(exceed.size)
        if r.size and float(r.max()) > max_ratio:
            max_ratio = float(r.max())
            worst = vid
        if exceed.size:
            i = int(exceed[0])
            cand = {"t_s": float(s["t_s"][i]), "vehicle": vid, "ratio": float(r[i]),
                    "w_inf_mps2": float(s["w_inf_mps2"][i])}
            if first is None or cand["t_s"] < first["t_s"]:
                first = cand
        sp = s["speed_mps"]
        lo = np.flatnonzero(sp < lim.v_min_mps - 1e-6) if lim.v_min_mps > 0 else np.zeros(0, int)
        hi = np.flatnonzero(sp > lim.v_max_mps + 1e-6)
        for idx, kind in ((lo, "below_v_min"), (hi, "above_v_max")):
            if idx.size:
                speed_exc.append({"vehicle": vid, "kind": kind, "steps": int(idx.size),
                                  "first_t_s": float(s["t_s"][idx[0]]),
                                  "worst_speed_mps": float(sp[idx].min() if kind == "below_v_min" else sp[idx].max())})
        per_vehicle[vid] = {
            "bound_mps2": lim.f_w_mps2,
            "max_w_inf_mps2": float(s["w_inf_mps2"].max()) if r.size else 0.0,
            "max_ratio": float(r.max()) if r.size else 0.0,
            "steps": int(r.size),
            "steps_exceeding": int(exceed.size),
            "max_accel_inf_mps2": float(s["accel_inf_mps2"].max()) if r.size else 0.0,
            "force_bound_mps2": lim.f_max_mps2,
        }
    bounds = sorted({limits[v].f_w_mps2 for v in series}) if series else []
    return {
        "bound": bounds[0] if len(bounds) == 1 else {v: limits[v].f_w_mps2 for v in series},
        "max_ratio": max_ratio,
        "worst_vehicle": worst,
        "steps_exceeding": steps_exceeding,
        "steps": int(sum(s["ratio"].size for s in series.values())),
        "first_exceedance": first,
        "speed_excursions": speed_exc,
        "per_vehicle": per_vehicle,
    }


def planner_health(world: WorldResult) -> dict[str, Any]:
    stats = [s for step in world.steps for s in step.stats]
    times = np.array([s.time_s for s in stats]) if stats else np.zeros(0)
    # Per-step time = sum over the sequential sub-problems of that step (what one DMPC step costs).
    per_step = np.array([sum(s.time_s for s in step.stats) for step in world.steps if step.stats])
    return {
        "steps": len(world.steps),
        "subproblems": len(stats),
        "step_time_s": _summary(per_step),
        "subproblem_time_s": _summary(times),
        "timeouts": sum(1 for s in stats if "time" in s.status.lower() and "limit" in s.status.lower()),
        "fallbacks": sum(1 for s in stats if s.fallback),
        "infeasible": sum(1 for s in stats if s.infeasible),
        "candidate_infeasible": sum(1 for s in stats if s.candidate_feasible is False),
    }


def _summary(x: np.ndarray) -> dict[str, float | None]:
    if x.size == 0:
        return {"mean": None, "max": None, "min": None, "p95": None}
    return {"mean": float(x.mean()), "max": float(x.max()), "min": float(x.min()),
            "p95": float(np.percentile(x, 95))}


def verdict(min_sep: float | None, L_m: float, audit: Mapping[str, Any] | None, health: Mapping[str, Any],
            diverged: Mapping[str, str], link: Mapping[str, Any] | None = None,
            guarantees_separation: bool = True) -> dict[str, Any]:
    """The run's answer: held / held_although_assumption_broke / lost_assumption_broke /
    lost_assumptions_held (a defect) / diverged, with the broken assumptions listed.

    guarantees_separation=False (a planner that makes no separation claim, e.g. consensus arrival):
    a loss is reported as lost_no_guarantee, not as a defect."""
    broken: list[dict[str, Any]] = []
    if audit:
        if audit.get("steps_exceeding", 0) > 0:
            fe = audit["first_exceedance"]
            broken.append({"assumption": "disturbance bound F_w", "first_t_s": fe["t_s"], "vehicle": fe["vehicle"],
                           "by": f"{audit['max_ratio']:.2f}x the bound at worst ({audit['steps_exceeding']} steps)"})
        for e in audit.get("speed_excursions", []):
            broken.append({"assumption": f"speed band ({e['kind']})", "first_t_s": e["first_t_s"],
                           "vehicle": e["vehicle"], "by": f"{e['worst_speed_mps']:.1f} m/s over {e['steps']} steps"})
    if health.get("infeasible", 0):
        broken.append({"assumption": "sub-problem feasibility", "first_t_s": None, "vehicle": None,
                       "by": f"{health['infeasible']} infeasible sub-problems"})
    pred = sum((link or {}).get("planner_inputs", {}).get("used_predicted_plans", {}).values())
    if pred:
        broken.append({"assumption": "plans exchanged every step", "first_t_s": None, "vehicle": None,
                       "by": f"{pred} uses of a predicted (older) plan"})
    if diverged:
        return {"verdict": "diverged", "explanation": "; ".join(f"{k}: {v}" for k, v in diverged.items()),
                "broken_assumptions": broken}
    if min_sep is None or not math.isfinite(min_sep):
        held = True
    else:
        held = min_sep >= L_m
    if held:
        v = "held_although_assumption_broke" if broken else "held"
        text = ("separation held" + (" although: " + "; ".join(b["assumption"] for b in broken) if broken else ""))
    elif not guarantees_separation:
        return {"verdict": "lost_no_guarantee", "broken_assumptions": broken,
                "explanation": "separation lost; this planner does not avoid collisions, so there was no guarantee to keep"}
    else:
        v = "lost_assumption_broke" if broken else "lost_assumptions_held"
        text = ("separation lost; broken: " + "; ".join(f"{b['assumption']} (first at {b['first_t_s']}s, {b['vehicle']}, {b['by']})" for b in broken)
                if broken else "separation lost while every audited assumption held: a defect to investigate")
    return {"verdict": v, "explanation": text, "broken_assumptions": broken}
