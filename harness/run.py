"""The run loop: the only place that knows the order and the rates of planner, link, autopilot and FDM.

``run_scenario(scn)`` flies the linear twin (the planner's own model) and the JSBSim world with the same
planner and seed and returns a :class:`RunResult`. Clocks: everything runs on integer FDM ticks;
the autopilot, truth logging and planner fire on exact multiples (the scenario schema rejects rates
that do not divide).
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from aircraft.state import AircraftState, Reference
from harness.result import Event, PlannerStep, RunResult, Track, WorldResult, update_membership
from harness.scenario import AircraftSpec, Scenario
from planners.base import Plan, PlannerInput, PlannerSetup, VehicleLimits, VehicleState, resolve_planner


# A decoded state older than this at a planner step counts as stale (GLOBAL_POSITION_INT comes at 5 Hz).
STALE_STATE_S = 1.0


@dataclass(frozen=True)
class Seeds:
    """Independent streams derived from the scenario's one seed (numpy SeedSequence spawning)."""

    planner: int
    linear: np.random.Generator
    link: np.random.Generator
    turbulence: tuple[int, ...]


def derive_seeds(seed: int, n_aircraft: int) -> Seeds:
    ss = np.random.SeedSequence(seed)
    planner_ss, linear_ss, link_ss, turb_ss = ss.spawn(4)
    # JSBSim seeds 0 and 1 give the same turbulence sequence: keep every aircraft's seed >= 2.
    turb = tuple(int(x) % 2_000_000_000 + 2 for x in turb_ss.generate_state(n_aircraft))
    return Seeds(
        planner=int(planner_ss.generate_state(1)[0]),
        linear=np.random.default_rng(linear_ss),
        link=np.random.default_rng(link_ss),
        turbulence=turb,
    )


def heading_velocity(heading_deg: float, speed_mps: float) -> np.ndarray:
    """ENU horizontal velocity (m/s) for a heading clockwise from north."""
    h = np.radians(heading_deg)
    return np.array([speed_mps * np.sin(h), speed_mps * np.cos(h)])


def load_profiles(scn: Scenario) -> dict:
    from aircraft.profile import load_profile

    return {a.id: load_profile(a.profile) for a in scn.aircraft}


def vehicle_limits(profiles: dict) -> dict[str, VehicleLimits]:
    return {
        vid: VehicleLimits(v_max_mps=p.v_max_mps, f_max_mps2=p.f_max_mps2, f_w_mps2=p.f_w_mps2, v_min_mps=p.v_min_mps)
        for vid, p in profiles.items()
    }


def planner_setup(scn: Scenario, limits: dict[str, VehicleLimits], seed: int, link: bool = False) -> PlannerSetup:
    """The planner's setup for one world. link: that world has the MAVLink link, which then carries the
    arrival planner's coordination messages (``exchange: link``) unless the scenario says otherwise."""
    ps = scn.planner
    ids = scn.ordered_ids()
    if ps.order == "scenario":
        order = ids
    elif ps.order == "random":
        order = tuple(np.random.default_rng(seed).permutation(list(ids)).tolist())
    else:
        order = tuple(ps.order)
    options = dict(ps.options)
    if ps.name in ("dmpc", "centralized"):
        options.setdefault("init", ps.init)
    if ps.name == "arrival":
        if link:
            options.setdefault("exchange", "link")
        elif options.get("exchange") == "link":
            options["exchange"] = "internal"  # this world has no link (the linear twin, or link.enabled false)
    return PlannerSetup(
        vehicles=ids,
        limits=limits,
        T_s=ps.T_s,
        horizon=ps.horizon,
        separation_L_m=ps.separation_L_m,
        goal_tolerance_m=ps.goal_tolerance_m,
        order=order,
        time_limit_s=ps.time_limit_s,
        mip_rel_gap=ps.mip_rel_gap,
        seed=seed,
        options=options,
    )


def initial_speed(spec: AircraftSpec, profile) -> float:
    return float(spec.speed_mps if spec.speed_mps is not None else profile.cruise_mps)


def goal_schedule(scn: Scenario) -> dict[str, list[tuple[float, np.ndarray]]]:
    return {a.id: [(g.t_s, np.array([g.x_m, g.y_m])) for g in sorted(a.goal_changes, key=lambda g: g.t_s)]
            for a in scn.aircraft}


def membership(scn: Scenario) -> dict[str, tuple[float, float | None]]:
    """Per aircraft (join_s, drop_out_s): when it enters and leaves the problem."""
    return {a.id: (a.join_s, a.drop_out_s) for a in scn.aircraft}


def straight_plan(vid: str, t0: float, pos: np.ndarray, vel: np.ndarray, T_s: float) -> Plan:
    """Constant-velocity plan: what an aircraft flies before its first plan arrives."""
    return Plan(vid, t0, T_s, np.array([pos, pos + vel * T_s]), np.array([vel, vel]), np.zeros((1, 2)))


# --------------------------------------------------------------------------------------------- linear


def run_linear(scn: Scenario, profiles: dict, seeds: Seeds, progress: Callable[[float], None] | None = None) -> WorldResult:
    from harness.linear_world import run_linear_world

    limits = vehicle_limits(profiles)
    setup = planner_setup(scn, limits, seeds.planner)
    planner = resolve_planner(scn.planner.name)(setup)
    x0 = {}
    for a in scn.aircraft:
        v = heading_velocity(a.heading_deg, initial_speed(a, profiles[a.id]))
        x0[a.id] = np.array([a.start.x_m, a.start.y_m, v[0], v[1]])
    dist = scn.simulation.linear_disturbance
    t0 = time.perf_counter()
    world = run_linear_world(
        setup,
        planner,
        x0,
        {a.id: np.array([a.goal.x_m, a.goal.y_m]) for a in scn.aircraft},
        altitudes_m={a.id: a.altitude_m - scn.origin.alt_m for a in scn.aircraft},  # ENU z, as the JSBSim tracks
        goal_changes=goal_schedule(scn),
        disturbance=dist.mode,
        fraction=dist.fraction,
        rng=seeds.linear,
        duration_s=scn.simulation.duration_s,
        truth_hz=scn.simulation.truth_hz,
        progress=progress,
        membership=membership(scn),
    )
    world.wall_time_s = time.perf_counter() - t0
    return world


# --------------------------------------------------------------------------------------------- jsbsim


class _TrackLog:
    """Growing per-aircraft truth log; turned into a Track at the end."""

    def __init__(self) -> None:
        self.rows: list[tuple] = []

    def add(self, s: AircraftState, bank_cmd: float, active: bool = True) -> None:
        self.rows.append((float(active), s.t_s, *s.pos_enu_m, *s.vel_enu_mps, s.roll_rad, s.pitch_rad, s.yaw_rad,
                          s.airspeed_mps, s.throttle_norm, s.aileron_norm, s.elevator_norm, s.rudder_norm,
                          bank_cmd, s.alpha_rad, s.agl_m))

    def track(self) -> Track:
        full = np.array(self.rows, dtype=float).reshape(-1, 19)
        act, a = full[:, 0] > 0.5, full[:, 1:]
        names = ["airspeed_mps", "throttle_norm", "aileron_norm", "elevator_norm", "rudder_norm",
                 "bank_cmd_rad", "alpha_rad", "agl_m"]
        return Track(
            t_s=a[:, 0], pos_m=a[:, 1:4], vel_mps=a[:, 4:7], active=act,
            att_rad=a[:, 7:10], channels={n: a[:, 10 + i] for i, n in enumerate(names)},
        )


def run_jsbsim(scn: Scenario, profiles: dict, seeds: Seeds, run_dir: Path | None,
               progress: Callable[[float], None] | None = None, mirror: str | None = None,
               realtime: bool = False) -> WorldResult:
    """Fly the scenario with JSBSim aircraft, the inner autopilot and (by default) the MAVLink link."""
    from aircraft.autopilot import Autopilot
    from aircraft.jsbsim_aircraft import JSBSimAircraft

    sim = scn.simulation
    limits = vehicle_limits(profiles)
    setup = planner_setup(scn, limits, seeds.planner, link=scn.link.enabled)
    planner = resolve_planner(scn.planner.name)(setup)
    ids = scn.ordered_ids()
    fdm_hz = sim.fdm_hz
    n_ap = int(round(fdm_hz / sim.autopilot_hz))
    n_truth = int(round(fdm_hz / sim.truth_hz))
    n_plan = int(round(scn.planner.T_s * fdm_hz))
    n_end = int(round(sim.duration_s * fdm_hz))
    wind_ned = (sim.wind.north_mps, sim.wind.east_mps, sim.wind.down_mps)

    aircraft = {}
    autopilots = {}
    for i, a in enumerate(scn.aircraft):
        prof = profiles[a.id]
        aircraft[a.id] = JSBSimAircraft(
            prof,
            origin_lat_deg=scn.origin.lat_deg,
            origin_lon_deg=scn.origin.lon_deg,
            ground_alt_m=scn.origin.alt_m,
            start_enu_m=(a.start.x_m, a.start.y_m),
            alt_msl_m=a.altitude_m,
            heading_deg=a.heading_deg,
            speed_mps=initial_speed(a, prof),
            fdm_hz=fdm_hz,
            seed=seeds.turbulence[i],
            wind_ned_mps=wind_ned,
            turbulence_severity=sim.turbulence.severity,
            turbulence_windspeed_20ft_mps=sim.turbulence.windspeed_20ft_mps,
        )
        autopilots[a.id] = Autopilot(prof, n_ap / fdm_hz)

    link = None
    if scn.link.enabled:
        from harness.link import MavLinkNetwork

        tlog = (run_dir / "link.tlog") if (run_dir is not None and scn.outputs.tlog) else None
        link = MavLinkNetwork(scn.link, ids, scn.origin, seeds.link, tlog, mirror=mirror or scn.link.mirror,
                              realtime=realtime or scn.link.realtime)

    goals = {a.id: np.array([a.goal.x_m, a.goal.y_m]) for a in scn.aircraft}
    changes = goal_schedule(scn)
    altitude = {a.id: a.altitude_m - scn.origin.alt_m for a in scn.aircraft}  # ENU z of the assigned altitude
    logs = {vid: _TrackLog() for vid in ids}
    own_plans: dict[str, Plan] = {}
    for a in scn.aircraft:
        s0 = aircraft[a.id].state()
        own_plans[a.id] = straight_plan(a.id, 0.0, s0.pos_enu_m[:2], s0.vel_enu_mps[:2], scn.planner.T_s)
    member = membership(scn)
    waiting = [vid for vid in ids if member[vid][0] > 1e-9]  # flying, but not yet in the problem
    active = [vid for vid in ids if vid not in waiting]
    steps: list[PlannerStep] = []
    events: list[Event] = []
    arrivals: dict[str, float | None] = {vid: None for vid in ids}
    diverged: dict[str, str] = {}
    skipped_steps = 0
    k = 0
    wall0 = time.perf_counter()
    bank_cmd = {vid: 0.0 for vid in ids}

    n = 0
    while n <= n_end and (active or waiting):
        t = n / fdm_hz
        flying = active + waiting
        states = {vid: aircraft[vid].state() for vid in flying}
        for vid in list(flying):
            why = aircraft[vid].divergence()
            if why:
                diverged[vid] = f"{why} at t={t:.1f}s"
                events.append(Event(t, "divergence", vid, f"{vid} diverged: {why}"))
                (active if vid in active else waiting).remove(vid)
        if not (active or waiting):
            break
        if n % n_truth == 0:
            for vid in active:
                logs[vid].add(states[vid], bank_cmd[vid])
            for vid in waiting:
                logs[vid].add(states[vid], bank_cmd[vid], active=False)
        if link is not None:
            for vid in active + waiting:
                link.vehicle_tick(t, vid, states[vid])
            link.advance(t)

        if n % n_plan == 0:
            # a dropped aircraft leaves the sector: no longer simulated, as an arrived one
            events.extend(update_membership(t, member, waiting, active))
            for vid, sched in changes.items():
                while sched and sched[0][0] <= t + 1e-9:
                    _, g = sched.pop(0)
                    goals[vid] = g
                    events.append(Event(t, "goal_change", vid, f"goal of {vid} moved to ({g[0]:.0f}, {g[1]:.0f}) m"))
            if link is not None:
                heard = link.ground_states(t)
                pstates = {vid: heard[vid] for vid in active if vid in heard}
                heard_plans = link.heard_plans()
                plans_in = {vid: heard_plans.get(vid, own_plans[vid]) for vid in ids}
                # A plan older than the newest one sent means the planner works on its predicted continuation.
                predicted = [v for v in active if plans_in[v].t0_s < own_plans[v].t0_s - 1e-9]
                fix_t = link.ground_fix_times()
                stale = [v for v in active if v in fix_t and t - fix_t[v] > STALE_STATE_S]
                link.note_planner_inputs(t, predicted, stale)
            else:
                pstates = {vid: VehicleState(states[vid].pos_enu_m[:2].copy(), states[vid].vel_enu_mps[:2].copy(), t)
                           for vid in active}
                plans_in = dict(own_plans)
            if len(pstates) < len(active):
                skipped_steps += 1  # some aircraft never heard yet: they keep flying what they have
            else:
                inp = PlannerInput(t_s=t, step=k, states=pstates, goals=dict(goals), plans=plans_in,
                                   active=tuple(active),
                                   messages=tuple(link.take_coordination()) if link is not None else ())
                out = planner.step(inp)
                steps.append(PlannerStep(k, t, {v: s.as_vector() for v, s in pstates.items()}, dict(out.plans),
                                         list(out.stats), dict(out.info)))
                for st in out.stats:
                    if st.fallback:
                        events.append(Event(t, "fallback", st.vehicle, f"{st.vehicle}: fell back to the candidate ({st.status})"))
                    if st.infeasible:
                        events.append(Event(t, "infeasible", st.vehicle, f"{st.vehicle}: sub-problem infeasible ({st.status})"))
                own_plans.update(out.plans)
                if link is not None:
                    link.send_coordination(t, out.info.get("broadcast") or {})
                    link.send_plans(t, out.plans)
                    link.advance(t)  # a zero-latency link delivers the new plan on this tick
                for vid in out.arrived:
                    if vid in active:
                        active.remove(vid)
                        arrivals[vid] = t
                        events.append(Event(t, "arrival", vid, f"{vid} reached its goal and left the problem"))
                k += 1
            if progress:
                progress(t)

        for vid in active + waiting:
            plan = (link.vehicle_plan(vid) if link is not None else None) or own_plans[vid]
            p, v, acc = plan.reference(t)
            ref = Reference(np.array([p[0], p[1], altitude[vid]]), np.array([v[0], v[1], 0.0]),
                            np.array([acc[0], acc[1], 0.0]))
            ap = autopilots[vid]
            aircraft[vid].apply(ap.step(states[vid], ref))
            bank_cmd[vid] = float(getattr(ap, "last_debug", {}).get("bank_cmd_rad", 0.0))
            aircraft[vid].advance(n_ap)
        n += n_ap

    link_stats = None
    if link is not None:
        link.close()  # first: in-flight and tlog counts are final only after close
        link_stats = link.stats()
    tracks = {vid: logs[vid].track() for vid in ids if logs[vid].rows}
    return WorldResult(
        world="jsbsim", tracks=tracks, steps=steps, events=sorted(events, key=lambda e: e.t_s),
        arrivals_s=arrivals, diverged=diverged, link=link_stats,
        info={"planner_steps_skipped_no_state": skipped_steps, "sim_time_s": n / fdm_hz,
              "unfinished": [v for v in active]},
        wall_time_s=time.perf_counter() - wall0,
    )


def run_scenario(scn: Scenario, *, worlds: tuple[str, ...] = ("linear", "jsbsim"), run_dir: Path | None = None,
                 progress_factory=None, mirror: str | None = None, realtime: bool = False) -> RunResult:
    """Run the requested worlds of a scenario with one seed. progress_factory(world, duration_s) -> callable."""
    profiles = load_profiles(scn)
    out: dict[str, WorldResult] = {}
    for w in worlds:
        seeds = derive_seeds(scn.seed, len(scn.aircraft))  # fresh streams per world: the twin is independent
        prog = progress_factory(w, scn.simulation.duration_s) if progress_factory else None
        try:
            if w == "linear":
                out[w] = run_linear(scn, profiles, seeds, prog)
            elif w == "jsbsim":
                out[w] = run_jsbsim(scn, profiles, seeds, run_dir, prog, mirror=mirror, realtime=realtime)
            else:
                raise ValueError(f"unknown world {w!r}; allowed: linear, jsbsim")
        finally:
            if prog is not None and hasattr(prog, "close"):
                prog.close()
    baselines: dict[str, WorldResult] = {}
    if scn.planner.name == "arrival" and scn.planner.options.get("coordination", True):
        # The uncoordinated baseline: each aircraft on its own path at its own speed, same seed and worlds.
        base = scn.model_copy(update={"planner": scn.planner.model_copy(
            update={"options": {**scn.planner.options, "coordination": False}})})
        for w in worlds:
            seeds = derive_seeds(scn.seed, len(scn.aircraft))
            prog = progress_factory(f"{w[:2]}-base", scn.simulation.duration_s) if progress_factory else None
            try:
                baselines[w] = (run_linear(base, profiles, seeds, prog) if w == "linear"
                                else run_jsbsim(base, profiles, seeds, None, prog))
            finally:
                if prog is not None and hasattr(prog, "close"):
                    prog.close()
    return RunResult(scenario=scn, worlds=out, run_dir=str(run_dir) if run_dir else None, baselines=baselines)
