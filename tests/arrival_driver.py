"""A small pure closed-loop driver for the arrival planner (the tests' stand-in for the harness loop).
A helper module for tests/planners/test_arrival.py (``from tests.arrival_driver import fly``), not a test module.

Each vehicle is a 2-D point mass with the planner's own limits: speed clipped to [v_min, v_max],
along-track acceleration clipped to [a_min, a_max], lateral acceleration clipped to a_lat. An autopilot
tracks Plan.reference(t) (feed-forward acceleration plus PD on position and velocity) at ``ctrl_hz``; the
planner is stepped every T_s with the measured states (truth, or truth plus noise). Joins and drop-outs
follow the scenario's join_s / drop_out_s. Arrival: the first time a vehicle comes within the goal
tolerance (interpolated between control ticks); it then leaves the problem and flies on straight.

Returns a harness.sim.results.WorldResult (world 'linear') so harness.analysis.arrival_metrics.arrival_metrics reads it.
Imports the harness's scenario and result types only (no JSBSim, no link).
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from harness.scenario.model import Scenario
from harness.sim.results import PlannerStep, Track, WorldResult
from planners.arrival import ArrivalPlanner
from planners.contract import PlannerInput, PlannerSetup, VehicleLimits, VehicleState


def setup_from_scenario(scn: Scenario, options: dict[str, Any] | None = None) -> PlannerSetup:
    """PlannerSetup for the point-mass world: limits from the planner options (the profile's envelope
    is the harness's business; here the options' band is the envelope)."""
    opts = dict(scn.planner.options)
    if options:
        opts.update(options)
    vmin = float(opts.get("speed_min_mps") or 150.0)
    vmax = float(opts.get("speed_max_mps") or 250.0)
    amax = float(opts.get("accel_max_mps2") or 8.0)
    lim = VehicleLimits(v_max_mps=vmax, f_max_mps2=amax, f_w_mps2=0.0, v_min_mps=vmin)
    ids = scn.ordered_ids()
    return PlannerSetup(
        vehicles=ids,
        limits={v: lim for v in ids},
        T_s=scn.planner.T_s,
        horizon=scn.planner.horizon,
        separation_L_m=scn.planner.separation_L_m,
        goal_tolerance_m=scn.planner.goal_tolerance_m,
        seed=scn.seed,
        options=opts,
    )


def heading_to_unit(heading_deg: float) -> np.ndarray:
    """Unit vector (east, north) of a heading clockwise from north."""
    h = math.radians(heading_deg)
    return np.array([math.sin(h), math.cos(h)])


def fly(
    scn: Scenario,
    options: dict[str, Any] | None = None,
    duration_s: float | None = None,
    ctrl_hz: float = 10.0,
    wn_radps: float = 0.5,
    zeta: float = 0.9,
    noise_m: float = 0.0,
    rng: np.random.Generator | None = None,
    vehicle_accel_mps2: float | None = None,
) -> WorldResult:
    """Fly the scenario with the arrival planner in the point-mass world; see the module docstring.
    vehicle_accel_mps2: along-track acceleration the vehicle really has (default: the planner's)."""
    setup = setup_from_scenario(scn, options)
    opts = setup.options
    planner = ArrivalPlanner(setup)
    rng = rng if rng is not None else np.random.default_rng(scn.seed + 1000)
    ids = scn.ordered_ids()
    spec = {a.id: a for a in scn.aircraft}
    vmin = setup.limits[ids[0]].v_min_mps
    vmax = setup.limits[ids[0]].v_max_mps
    a_up = float(opts.get("accel_max_mps2") or 8.0)
    a_dn = -float(opts.get("accel_min_mps2") or -8.0)
    if vehicle_accel_mps2 is not None:  # an airframe slower along track than the planner assumes
        a_up = a_dn = float(vehicle_accel_mps2)
    a_lat = float(opts.get("lateral_accel_mps2") or 20.0) * 1.5  # the airframe has some margin over the plan
    G = setup.goal_tolerance_m
    pos = {v: np.array([spec[v].start.x_m, spec[v].start.y_m], float) for v in ids}
    vel = {v: heading_to_unit(spec[v].heading_deg) * float(spec[v].speed_mps or 200.0) for v in ids}
    goals = {v: np.array([spec[v].goal.x_m, spec[v].goal.y_m], float) for v in ids}
    dt = 1.0 / ctrl_hz
    n_per_plan = int(round(setup.T_s * ctrl_hz))
    T_end = duration_s if duration_s is not None else scn.simulation.duration_s
    n_ticks = int(round(T_end * ctrl_hz))
    arrivals: dict[str, float | None] = {v: None for v in ids}
    dropped: set[str] = set()
    plans: dict = {}
    steps: list[PlannerStep] = []
    log_t, log_p, log_v, log_a = [], {v: [] for v in ids}, {v: [] for v in ids}, {v: [] for v in ids}
    k_plan = 0
    for tick in range(n_ticks + 1):
        t = tick * dt
        for v in ids:
            d = spec[v].drop_out_s
            if d is not None and t >= d - 1e-9 and arrivals[v] is None:
                dropped.add(v)
        active = tuple(
            v for v in ids if arrivals[v] is None and v not in dropped and t >= spec[v].join_s - 1e-9
        )
        log_t.append(t)
        for v in ids:
            log_p[v].append(pos[v].copy())
            log_v[v].append(vel[v].copy())
            log_a[v].append(v in active)
        if not active and all(arrivals[v] is not None or v in dropped for v in ids):
            break
        if tick % n_per_plan == 0 and active:
            states = {}
            for v in active:
                p_meas = pos[v] + (noise_m * rng.standard_normal(2) if noise_m > 0 else 0.0)
                states[v] = VehicleState(p_meas, vel[v].copy(), t)
            out = planner.step(PlannerInput(t, k_plan, states, goals, dict(plans), active))
            plans.update(out.plans)
            steps.append(
                PlannerStep(k_plan, t, {v: states[v].as_vector() for v in active}, out.plans, out.stats, out.info)
            )
            k_plan += 1
        # Control and integrate every vehicle still flying (arrived/dropped ones fly on straight).
        for v in ids:
            p, u = pos[v], vel[v]
            if v in active and v in plans:
                pr, vr, ar = plans[v].reference(t)
                a = ar + wn_radps**2 * (pr - p) + 2 * zeta * wn_radps * (vr - u)
            else:
                a = np.zeros(2)
            sp = float(np.linalg.norm(u))
            e = u / max(sp, 1e-6)
            n = np.array([-e[1], e[0]])
            a_al = float(np.clip(a @ e, -a_dn, a_up))
            a_la = float(np.clip(a @ n, -a_lat, a_lat))
            a = a_al * e + a_la * n
            u_new = u + a * dt
            sp_new = float(np.linalg.norm(u_new))
            u_new = u_new / max(sp_new, 1e-6) * min(max(sp_new, vmin), vmax)
            p_new = p + 0.5 * (u + u_new) * dt
            if v in active and arrivals[v] is None:
                d0 = float(np.linalg.norm(p - goals[v]))
                d1 = float(np.linalg.norm(p_new - goals[v]))
                if d1 <= G < d0 or d0 <= G:
                    f = 0.0 if d0 <= G else (d0 - G) / (d0 - d1)
                    arrivals[v] = t + f * dt
            pos[v], vel[v] = p_new, u_new
    tracks = {}
    for v in ids:
        P = np.array(log_p[v])
        V = np.array(log_v[v])
        tracks[v] = Track(
            t_s=np.array(log_t),
            pos_m=np.column_stack([P, np.full(len(P), spec[v].altitude_m)]),
            vel_mps=np.column_stack([V, np.zeros(len(V))]),
            active=np.array(log_a[v], bool),
        )
    return WorldResult(
        world="linear", tracks=tracks, steps=steps, arrivals_s=arrivals, info={"dropped": sorted(dropped)}
    )
