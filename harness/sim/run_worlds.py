"""Runs a scenario: builds each world and its planner, flies them through the one loop (harness/sim/loop.py).

``run_scenario(scn)`` flies the linear twin (the planner's own model) and the JSBSim world with the same
planner and seed and returns a :class:`RunResult`. The two worlds are independent given the scenario:
each gets fresh random streams derived from the one seed, so a world gives the same result alone, after
the other, or beside it in another process.
"""
from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from harness.scenario.model import AircraftSpec, Scenario
from harness.sim.child_processes import spawn_pool
from harness.sim.loop import Timeline, run_world
from harness.sim.results import RunResult, WorldResult
from harness.worlds import WORLDS
from harness.worlds.protocol import World
from planners.contract import PlannerSetup, VehicleLimits, capabilities_of, validate_options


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
    """Each aircraft's profile, with the scenario's planner.disturbance_bound_mps2 (if set) as its F_w."""
    from dataclasses import replace

    from aircraft.profile import load_profile

    out = {a.id: load_profile(a.profile) for a in scn.aircraft}
    fw = scn.planner.disturbance_bound_mps2
    if fw is not None:
        for i, a in enumerate(scn.aircraft):
            p = out[a.id]
            if fw >= p.f_max_mps2 / (3 * 2 ** 0.5):
                raise ValueError(f"planner.disturbance_bound_mps2={fw:g}: leaves aircraft.{i} ({p.name}) no force to "
                                 f"plan with: the robust margin 3 sqrt2 F_w must stay below its F = {p.f_max_mps2:g} "
                                 f"m/s^2 (allowed: F_w < {p.f_max_mps2 / (3 * 2 ** 0.5):.4g})")
            out[a.id] = replace(p, f_w_mps2=float(fw), f_w_rationale=f"the scenario's planner.disturbance_bound_mps2 "
                                f"(the profile's calibrated f_w_mps2 is {p.f_w_mps2:g})")
    return out


def vehicle_limits(profiles: dict) -> dict[str, VehicleLimits]:
    return {
        vid: VehicleLimits(v_max_mps=p.v_max_mps, f_max_mps2=p.f_max_mps2, f_w_mps2=p.f_w_mps2, v_min_mps=p.v_min_mps)
        for vid, p in profiles.items()
    }


def planner_setup(scn: Scenario, limits: dict[str, VehicleLimits], seed: int, link: bool = False,
                  realtime: bool = False, wind: bool = False) -> PlannerSetup:
    """The planner's setup for one world. link: that world carries the planner's own messages over the
    MAVLink link. realtime: the world is paced to the wall clock, so the wall-clock solve limit applies
    (otherwise solves are bounded by the planner's deterministic work budgets). wind: the world has the
    scenario's steady wind (the JSBSim world; the linear twin has none)."""
    ps = scn.planner
    ids = scn.ordered_ids()
    if ps.order == "scenario":
        order = ids
    elif ps.order == "random":
        order = tuple(np.random.default_rng(seed).permutation(list(ids)).tolist())
    else:
        order = tuple(ps.order)
    return PlannerSetup(
        vehicles=ids, limits=limits, T_s=ps.T_s, horizon=ps.horizon, separation_L_m=ps.separation_L_m,
        goal_tolerance_m=ps.goal_tolerance_m, order=order, time_limit_s=ps.time_limit_s if realtime else None,
        mip_rel_gap=ps.mip_rel_gap, seed=seed, options=dict(ps.options), link_available=link,
        wind_mps=(scn.simulation.wind.east_mps, scn.simulation.wind.north_mps) if wind else (0.0, 0.0),
    )


def initial_speed(spec: AircraftSpec, profile) -> float:
    return float(spec.speed_mps if spec.speed_mps is not None else profile.cruise_mps)


def timeline(scn: Scenario, realtime: bool = False) -> Timeline:
    fdm = scn.simulation.fdm_hz
    return Timeline(
        realtime=realtime, hold_ticks=int(round(fdm / scn.simulation.autopilot_hz)),
        ids=scn.ordered_ids(),
        plan_ticks=int(round(scn.planner.T_s * fdm)),
        end_tick=int(round(scn.simulation.duration_s * fdm)),
        goals={a.id: np.array([a.goal.x_m, a.goal.y_m]) for a in scn.aircraft},
        goal_changes={a.id: [(g.t_s, np.array([g.x_m, g.y_m])) for g in sorted(a.goal_changes, key=lambda g: g.t_s)]
                      for a in scn.aircraft},
        membership={a.id: (a.join_s, a.drop_out_s) for a in scn.aircraft},
        routes={a.id: np.array([[w.x_m, w.y_m] for w in a.route]) for a in scn.aircraft if a.route},
    )


# Key paths the linear twin never reads (see run_one_world): the labels, the JSBSim world's air and lead-in,
# the link, the outputs and the analysis settings. Two scenarios alike but for these fly the same twin.
TWIN_FREE_PATHS = ("name", "description", "simulation.turbulence", "simulation.wind", "simulation.settle_s",
                   "link", "outputs", "analysis")


# Key paths the JSBSim world's start never reads (its state at t = 0 and its planner's setup, so the first
# planner input): the labels, the turbulence (switched on after the trim), the outputs and the analysis.
START_FREE_PATHS = ("name", "description", "simulation.turbulence", "outputs", "analysis")


def _within(path: str, paths: tuple[str, ...]) -> bool:
    return any(path == p or path.startswith(p + ".") for p in paths)


def twin_free(path: str) -> bool:
    """Whether the linear twin never reads the scenario key path ``path`` (nor anything under it)."""
    return _within(path, TWIN_FREE_PATHS)


def start_free(path: str) -> bool:
    """Whether the JSBSim world's start never reads the scenario key path ``path`` (nor anything under it)."""
    return _within(path, START_FREE_PATHS)


def twin_view(scn: Scenario) -> str:
    """The scenario as the linear twin sees it (canonical JSON): equal views fly equal twins."""
    import json

    exclude: dict = {}
    for p in TWIN_FREE_PATHS:
        head, _, tail = p.partition(".")
        if tail:
            exclude.setdefault(head, set()).add(tail)
        else:
            exclude[head] = True
    return json.dumps(scn.model_dump(mode="json", exclude=exclude), sort_keys=True)


def run_one_world(scn: Scenario, world: str, profiles: dict, run_dir: Path | None = None,
                  progress: Callable[[float], None] | None = None, mirror: str | None = None,
                  realtime: bool = False, limits: dict[str, VehicleLimits] | None = None,
                  planner_wind: bool = False, start_memo=None) -> WorldResult:
    """Build one world of the scenario with fresh seeded streams and fly it through the loop.
    limits: the planner's envelope per aircraft instead of the profiles' (a counterfactual bound).
    planner_wind: the linear twin's planner bounds airspeed in the scenario's steady wind, as the JSBSim
    world's does (the twin itself flies in still air): the planning problem of the JSBSim run.
    start_memo: a harness.sim.shared_start.StartMemo the JSBSim world's first planner step is shared through."""
    seeds = derive_seeds(scn.seed, len(scn.aircraft))
    limits = vehicle_limits(profiles) if limits is None else limits
    sim = scn.simulation
    t0 = time.perf_counter()
    w: World
    if world == "linear":
        from harness.worlds.linear_world import LinearWorld

        x0 = {}
        for a in scn.aircraft:
            v = heading_velocity(a.heading_deg, initial_speed(a, profiles[a.id]))
            x0[a.id] = np.array([a.start.x_m, a.start.y_m, v[0], v[1]])
        w = LinearWorld(x0, {a.id: a.altitude_m - scn.origin.alt_m for a in scn.aircraft}, limits,
                        sim.linear_disturbance.mode, sim.linear_disturbance.fraction, seeds.linear,
                        sim.fdm_hz, int(round(sim.fdm_hz / sim.truth_hz)), bound_mps2=sim.linear_disturbance.bound_mps2,
                        sequence=sim.linear_disturbance.sequence, sequence_frame=sim.linear_disturbance.sequence_frame)
        setup = planner_setup(scn, limits, seeds.planner, link=False, realtime=False, wind=planner_wind)
    elif world == "jsbsim":
        from harness.worlds.jsbsim_world import build_jsbsim_world

        w = build_jsbsim_world(scn, profiles, seeds.turbulence, seeds.link, run_dir, mirror, realtime)
        setup = planner_setup(scn, limits, seeds.planner, link=scn.link.enabled, realtime=realtime, wind=True)
    else:
        raise ValueError(f"unknown world {world!r}; allowed: {', '.join(WORLDS)}")
    planner = scn.planner.planner_class()(setup)
    if start_memo is not None and world == "jsbsim":
        planner = start_memo.wrap(planner, setup)
    res = run_world(w, planner, timeline(scn, realtime=realtime and world == "jsbsim"), progress)
    res.wall_time_s = time.perf_counter() - t0
    return res


def baseline_scenario(scn: Scenario) -> Scenario | None:
    """The scenario flown by the planner's declared baseline (its option overrides), or None when the
    planner declares none or the overrides change nothing (the run already is the baseline)."""
    cls = scn.planner.planner_class()
    caps = capabilities_of(cls)
    if not caps.baseline:
        return None
    opts = validate_options(cls, {**scn.planner.options, **caps.baseline})
    if opts == validate_options(cls, scn.planner.options):
        return None
    return scn.model_copy(update={"planner": scn.planner.model_copy(update={"options": opts})})


def _linear_in_child(scn: Scenario, warm_plots: bool = False) -> WorldResult:
    """Entry point of the child process that flies the linear twin (module level: it is pickled by name).
    warm_plots: then import matplotlib, while the JSBSim world still flies, for the plots drawn here next."""
    out = run_one_world(scn, "linear", load_profiles(scn))
    if warm_plots:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot  # noqa: F401
    return out


def run_scenario(scn: Scenario, *, worlds: tuple[str, ...] = WORLDS, run_dir: Path | None = None,
                 progress_factory=None, mirror: str | None = None, realtime: bool = False,
                 parallel: bool = True, pool=None, linear: WorldResult | None = None,
                 start_memo=None) -> RunResult:
    """Run the requested worlds of a scenario with one seed. progress_factory(world, duration_s) -> callable.

    parallel: with both worlds, fly the linear twin in a child process beside the JSBSim world (the
    worlds are independent given the scenario and each draws its own seeded streams, so the result is
    the same as the serial run's); the JSBSim world stays in this process, with the link, the mirror
    and the progress bar. pool: a one-process spawn executor of the caller's to fly the linear twin in
    (it is left warm for the plots), else one of its own for the run. linear: the linear twin already
    flown for a scenario with the same :func:`twin_view` (a campaign's runs that differ only in what the
    twin never reads share one); a copy of it is this run's, and only the other worlds fly (unless the
    planner declares a baseline, whose worlds all fly with the run's). start_memo: see run_one_world
    (campaign groups; the worlds then fly in this process)."""
    profiles = load_profiles(scn)
    if linear is not None and "linear" in worlds and baseline_scenario(scn) is None:
        import copy

        others = tuple(w for w in worlds if w != "linear")
        res = run_scenario(scn, worlds=others, run_dir=run_dir, progress_factory=progress_factory, mirror=mirror,
                           realtime=realtime, parallel=False, start_memo=start_memo) if others else \
            RunResult(scenario=scn, worlds={}, run_dir=str(run_dir) if run_dir else None)
        flown = {**res.worlds, "linear": copy.deepcopy(linear)}
        return RunResult(scenario=scn, worlds={w: flown[w] for w in worlds}, run_dir=res.run_dir,
                         baselines=res.baselines)

    def fly(s: Scenario, w: str, label: str, rdir: Path | None, mir: str | None, rt: bool) -> WorldResult:
        prog = progress_factory(label, s.simulation.duration_s) if progress_factory else None
        try:
            return run_one_world(s, w, profiles, rdir, prog, mir, rt, start_memo=start_memo if s is scn else None)
        finally:
            if prog is not None and hasattr(prog, "close"):
                prog.close()

    def fly_all(s: Scenario, label_of, rdir, mir, rt) -> dict[str, WorldResult]:
        if not (parallel and set(worlds) == set(WORLDS)):
            return {w: fly(s, w, label_of(w), rdir, mir, rt) for w in worlds}
        if pool is not None:  # the caller's (it draws the plots there next)
            lin = pool.submit(_linear_in_child, s, True)
            res = {"jsbsim": fly(s, "jsbsim", label_of("jsbsim"), rdir, mir, rt), "linear": lin.result()}
            return {w: res[w] for w in worlds}
        with spawn_pool(1) as own:
            lin = own.submit(_linear_in_child, s)
            jsb = fly(s, "jsbsim", label_of("jsbsim"), rdir, mir, rt)
            res = {"linear": lin.result(), "jsbsim": jsb}
        return {w: res[w] for w in worlds}

    out = fly_all(scn, lambda w: w, run_dir, mirror, realtime)
    baselines: dict[str, WorldResult] = {}
    base = baseline_scenario(scn)
    if base is not None:
        # The reference variant of the planner, same seed and worlds, no outputs of its own.
        baselines = fly_all(base, lambda w: f"{w[:2]}-base", None, None, False)
    return RunResult(scenario=scn, worlds=out, run_dir=str(run_dir) if run_dir else None, baselines=baselines)
