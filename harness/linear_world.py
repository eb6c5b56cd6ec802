"""The linear world: a planner in closed loop with the ZOH double integrator and a bounded disturbance.

This is the world the DMPC theorem speaks about (the "linear twin" of a 6-DOF run). Every planner step
T_s each active vehicle applies the first input of its plan plus a disturbance w, constant over the step,
with ||w||_inf <= fraction * F_w of that vehicle:

* 'random'     : w uniform in the box (one seeded numpy Generator, drawn in vehicle order);
* 'worst_case' : a vertex of the box every step, chosen adversarially: each axis pushes towards the
                 nearest other active vehicle (towards the own goal's far side when alone), which is the
                 direction that eats the avoidance margin; the sign flips on every other step when the
                 neighbour is level on that axis, so both vertex orderings are exercised;
* 'none'       : w = 0.

Between planner steps the trajectory is the exact ZOH parabola, sampled densely at truth_hz into the
tracks (and :func:`min_separation_exact` gives the exact continuous-time minimum of the inf-norm
separation). A vehicle leaves the problem when the planner reports it arrived: its track goes on at
constant velocity with active=False. The run stops when every vehicle has arrived or at duration_s.
"""
from __future__ import annotations

import time
from typing import Callable

import numpy as np

from harness.result import Event, PlannerStep, Track, WorldResult, update_membership
from planners.base import Plan, PlannerInput, PlannerSetup, VehicleState


def _zoh(x: np.ndarray, a: np.ndarray, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Positions and velocities (len(tau), 2) at times tau after state x under constant accel a."""
    tau = np.asarray(tau, float)[:, None]
    p = x[:2][None, :] + x[2:][None, :] * tau + 0.5 * a[None, :] * tau**2
    v = x[2:][None, :] + a[None, :] * tau
    return p, v


def _input_at(plan: Plan, t: float) -> np.ndarray:
    """The ZOH input the plan holds over [t, t + dt) (zero past its end: constant velocity)."""
    j = int(np.floor((t - plan.t0_s) / plan.dt_s + 1e-9))
    if 0 <= j < plan.n_steps:
        return np.asarray(plan.accels_mps2[j], float)
    return np.zeros(2)


def _disturbance(mode: str, bound: float, v: str, x: dict, active: list[str], goal: np.ndarray,
                 rng: np.random.Generator, k: int) -> np.ndarray:
    if mode == "none" or bound == 0.0:
        return np.zeros(2)
    if mode == "random":
        return rng.uniform(-bound, bound, size=2)
    # worst case: push towards the nearest other active vehicle
    others = [q for q in active if q != v]
    if others:
        d = np.array([x[q][:2] - x[v][:2] for q in others])
        near = d[int(np.argmin(np.max(np.abs(d), axis=1)))]
    else:
        near = x[v][:2] - goal  # away from the goal: delays arrival
    s = np.sign(near)
    s[s == 0] = 1.0 if k % 2 == 0 else -1.0
    return bound * s


def min_separation_exact(xa: np.ndarray, aa: np.ndarray, xb: np.ndarray, ab: np.ndarray, T: float) -> tuple[float, float]:
    """Exact minimum over [0, T] of ||r_a(t) - r_b(t)||_inf for two ZOH double integrators.

    xa, xb: states (4,) at the start; aa, ab: constant accelerations (2,). Returns (min, time of min).
    The minimum of max(|dx|, |dy|) of two parabolas lies at an endpoint, a root or vertex of dx or dy,
    or where dx = +-dy: all roots of quadratics, enumerated.
    """
    d = xa - xb
    da = aa - ab
    # d_axis(t) = c0 + c1 t + c2 t^2
    cx = (d[0], d[2], 0.5 * da[0])
    cy = (d[1], d[3], 0.5 * da[1])
    cand = [0.0, T]

    def roots(c0, c1, c2):
        if abs(c2) < 1e-15:
            return [-c0 / c1] if abs(c1) > 1e-15 else []
        disc = c1 * c1 - 4 * c2 * c0
        if disc < 0:
            return []
        sq = np.sqrt(disc)
        return [(-c1 - sq) / (2 * c2), (-c1 + sq) / (2 * c2)]

    for c in (cx, cy):
        cand += roots(*c)
        if abs(c[2]) > 1e-15:
            cand.append(-c[1] / (2 * c[2]))
    for sg in (1.0, -1.0):
        cand += roots(cx[0] - sg * cy[0], cx[1] - sg * cy[1], cx[2] - sg * cy[2])
    ts = np.clip(np.array([t for t in cand if np.isfinite(t)]), 0.0, T)
    dx = cx[0] + cx[1] * ts + cx[2] * ts**2
    dy = cy[0] + cy[1] * ts + cy[2] * ts**2
    vals = np.maximum(np.abs(dx), np.abs(dy))
    i = int(np.argmin(vals))
    return float(vals[i]), float(ts[i])


def run_linear_world(setup: PlannerSetup, planner, x0: dict[str, np.ndarray], goals: dict[str, np.ndarray], *,
                     altitudes_m: dict[str, float], goal_changes: dict[str, list[tuple[float, np.ndarray]]],
                     disturbance: str, fraction: float, rng: np.random.Generator, duration_s: float,
                     truth_hz: float, progress: Callable[[float], None] | None = None,
                     membership: dict[str, tuple[float, float | None]] | None = None) -> WorldResult:
    """Fly ``planner`` (already constructed with ``setup``) in the linear world; see the module doc.

    x0: (4,) = (x, y, vx, vy) ENU per vehicle (m, m/s). goals: (2,) ENU (m). altitudes_m: z of each
    track. goal_changes: vehicle -> [(t_s, new goal (2,))], applied at the first planner step at or
    after t_s. membership: vehicle -> (join_s, drop_out_s or None): a vehicle enters the problem at the
    first planner step at or after join_s and leaves it at the first at or after drop_out_s (it then
    coasts with active=False, like an arrived one). disturbance: 'random' | 'worst_case' | 'none' with per-axis bound fraction * F_w.
    Returns WorldResult(world='linear') with dense tracks (exact ZOH sampled at truth_hz), one
    PlannerStep per planner step, events and arrival times (None if not reached by duration_s).
    """
    if disturbance not in ("random", "worst_case", "none"):
        raise ValueError(f"disturbance must be 'random', 'worst_case' or 'none', got {disturbance!r}")
    if fraction < 0:
        raise ValueError(f"disturbance fraction must be >= 0, got {fraction}")
    if truth_hz <= 0 or duration_s <= 0:
        raise ValueError("truth_hz and duration_s must be > 0")
    names = list(setup.vehicles)
    for v in names:
        for what, d in (("x0", x0), ("goals", goals), ("altitudes_m", altitudes_m)):
            if v not in d:
                raise ValueError(f"run_linear_world: {what} has no entry for vehicle {v!r}")
        if np.asarray(x0[v]).shape != (4,):
            raise ValueError(f"run_linear_world: x0[{v!r}] must have shape (4,) = (x, y, vx, vy)")
    wall0 = time.perf_counter()
    T = setup.T_s
    x = {v: np.asarray(x0[v], float).copy() for v in names}
    goal = {v: np.asarray(goals[v], float).copy() for v in names}
    pending = {v: sorted(((float(t), np.asarray(g, float)) for t, g in goal_changes.get(v, [])),
                         key=lambda e: e[0]) for v in names}
    member = {v: (membership or {}).get(v, (0.0, None)) for v in names}
    waiting = [v for v in names if member[v][0] > 1e-9]  # not yet joined
    active = [v for v in names if v not in waiting]
    dt_truth = 1.0 / truth_hz
    samples: dict[str, list] = {v: [] for v in names}  # (t, pos2, vel2, active)
    next_sample = 0  # index of the next truth sample time n * dt_truth
    steps: list[PlannerStep] = []
    events: list[Event] = []
    arrivals: dict[str, float | None] = {v: None for v in names}
    plans: dict[str, Plan] = {}
    k = 0
    t = 0.0
    info: dict = {"disturbance": disturbance, "fraction": fraction, "w": {v: [] for v in names}}
    while True:
        # goal changes due by now
        for v in names:
            while pending[v] and pending[v][0][0] <= t + 1e-9:
                tg, g = pending[v].pop(0)
                goal[v] = g.copy()
                events.append(Event(t, "goal_change", v, f"goal of {v} moved to ({g[0]:.1f}, {g[1]:.1f}) m"))
        events.extend(update_membership(t, member, waiting, active))
        inp = PlannerInput(
            t_s=t, step=k,
            states={v: VehicleState(x[v][:2].copy(), x[v][2:].copy(), t) for v in active},
            goals={v: goal[v].copy() for v in names}, plans=dict(plans), active=tuple(active))
        out = planner.step(inp)
        for v in out.arrived:
            if v in active:
                active.remove(v)
                arrivals[v] = t
                events.append(Event(t, "arrival", v, f"{v} reached its goal at step {k}"))
        for st in out.stats:
            if st.extra.get("timed_out"):
                events.append(Event(t, "timeout", st.vehicle, f"sub-problem of {st.vehicle} hit its time limit"))
            if st.fallback:
                events.append(Event(t, "fallback", st.vehicle, f"{st.vehicle} flew its candidate ({st.status})"))
            if st.infeasible:
                events.append(Event(t, "infeasible", st.vehicle, f"no feasible plan for {st.vehicle} ({st.status})"))
        steps.append(PlannerStep(k=k, t_s=t, states={v: x[v].copy() for v in inp.states}, plans=dict(out.plans),
                                 stats=list(out.stats), info=dict(out.info)))
        plans = {v: p for v, p in out.plans.items() if v in active}
        done = not active and not waiting
        t_next = min(t + T, duration_s) if not done else t
        # inputs over [t, t_next)
        acc = {}
        for v in names:
            if v in active:
                pl = plans.get(v)
                u = _input_at(pl, t) if pl is not None else np.zeros(2)
                if pl is None:
                    events.append(Event(t, "infeasible", v, f"planner returned no plan for active {v}"))
                bound = fraction * setup.limits[v].f_w_mps2
                w = _disturbance(disturbance, bound, v, x, active, goal[v], rng, k)
                info["w"][v].append(w.tolist())
                acc[v] = u + w
            else:
                acc[v] = np.zeros(2)  # left the problem: coasts
        # dense samples in [t, t_next) (and t_next itself at the very end)
        while next_sample * dt_truth < t_next - 1e-9 or (done and next_sample * dt_truth <= t + 1e-9):
            ts = next_sample * dt_truth
            for v in names:
                p, vel = _zoh(x[v], acc[v], np.array([ts - t]))
                samples[v].append((ts, p[0], vel[0], v in active))
            next_sample += 1
        if done or t_next <= t:
            break
        for v in names:
            p, vel = _zoh(x[v], acc[v], np.array([t_next - t]))
            x[v] = np.concatenate([p[0], vel[0]])
        t = t_next
        k += 1
        if progress is not None:
            progress(t)
        if t >= duration_s - 1e-9:
            # final sample at duration_s
            for v in names:
                samples[v].append((t, x[v][:2].copy(), x[v][2:].copy(), v in active))
            break
    tracks = {}
    for v in names:
        s = samples[v]
        tt = np.array([e[0] for e in s])
        pos = np.array([np.r_[e[1], altitudes_m[v]] for e in s]).reshape(-1, 3)
        vel = np.array([np.r_[e[2], 0.0] for e in s]).reshape(-1, 3)
        tracks[v] = Track(t_s=tt, pos_m=pos, vel_mps=vel, active=np.array([e[3] for e in s], bool))
    info["final_states"] = {v: x[v].tolist() for v in names}
    return WorldResult(world="linear", tracks=tracks, steps=steps, events=events, arrivals_s=arrivals,
                       info=info, wall_time_s=time.perf_counter() - wall0)


def exact_min_separation(result: WorldResult, setup: PlannerSetup) -> dict[tuple[str, str], tuple[float, float]]:
    """Exact continuous-time minimum inf-norm separation (m) and its time (s) per pair, from the planner
    steps of a linear-world result (states at steps plus the inputs flown, recovered from the tracks'
    step-to-step motion), over the time both vehicles were active."""
    T = setup.T_s
    names = list(setup.vehicles)
    out = {}
    steps = result.steps
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            best = (float("inf"), float("nan"))
            for s0, s1 in zip(steps[:-1], steps[1:]):
                if a not in s0.states or b not in s0.states or a not in s1.states or b not in s1.states:
                    continue
                xa0, xa1 = s0.states[a], s1.states[a]
                xb0, xb1 = s0.states[b], s1.states[b]
                h = s1.t_s - s0.t_s
                aa = (xa1[2:] - xa0[2:]) / h
                ab = (xb1[2:] - xb0[2:]) / h
                m, tm = min_separation_exact(xa0, aa, xb0, ab, h)
                if m < best[0]:
                    best = (m, s0.t_s + tm)
            out[(a, b)] = best
    return out
