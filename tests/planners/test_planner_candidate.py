"""The robust-feasibility guarantee, property-tested on short random instances in the linear world.

With the disturbance inside its bound (random or worst-case vertices), DMPC's explicitly built candidate
must be feasible at every step (if it is not, the margins are wrong), no sub-problem may be infeasible,
and the exact continuous-time separation must stay >= L. Also: the time-out path (a tiny time limit:
the run completes on candidates and stays safe) and a disturbance far outside the bound (the planner
must not raise; it reports infeasibility).
"""
from __future__ import annotations

import dataclasses
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from harness.sim.linear_twin import exact_min_separation, run_linear_world
from planners.contract import PlannerSetup, VehicleLimits
from planners.dmpc.centralized import CentralizedPlanner
from planners.dmpc.decentralized import DMPCPlanner
from planners.dmpc.subproblem import SOLVED_STATUSES
from planners.model.margins import sampled_separation

L = 0.6
# L' for two of these vehicles: per-axis force extent 0.2 m/s^2 (8-gon) and F_w = 0.02 m/s^2 each
L_SAMPLED = sampled_separation(L, 1.0, 0.2, 0.2, 0.02, 0.02)
CHECK_TOL = 1e-6  # the planners' check tolerance here (1e-6 of the 1 m length scale)


def small_instance(n: int, goal_ys, start_speed: float, f_w_frac: float = 0.1, horizon: int = 14,
                   time_limit_s: float | None = None, options=None):
    """A shrunken version of the paper's geometry: starts on x = -2.5, goals on x = +2.5."""
    names = tuple(f"v{i + 1}" for i in range(n))
    lim = VehicleLimits(v_max_mps=0.8, f_max_mps2=0.2, f_w_mps2=f_w_frac * 0.2)
    setup = PlannerSetup(vehicles=names, limits={v: lim for v in names}, T_s=1.0, horizon=horizon,
                         separation_L_m=L, goal_tolerance_m=0.3, time_limit_s=time_limit_s, mip_rel_gap=0.05,
                         options=dict(options or {}))
    ys = np.linspace(2.5, -2.5, n)
    x0 = {v: np.array([-2.5, ys[i], start_speed, 0.0]) for i, v in enumerate(names)}
    goals = {v: np.array([2.5, goal_ys[i]]) for i, v in enumerate(names)}
    return setup, x0, goals


def fly(setup, planner, x0, goals, disturbance, seed, fraction=1.0, duration_s=40.0, goal_changes=None):
    return run_linear_world(setup, planner, x0, goals, altitudes_m={v: 100.0 for v in setup.vehicles},
                            goal_changes=goal_changes or {}, disturbance=disturbance, fraction=fraction,
                            rng=np.random.default_rng(seed), duration_s=duration_s, truth_hz=4.0)


# derandomize: CI runs the same 110 instances every time (a failure is reproducible from the log)
@settings(max_examples=110, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(n=st.integers(2, 3), goal_ys=st.lists(st.floats(-2.5, 2.5), min_size=3, max_size=3),
       speed=st.floats(0.2, 0.6), disturbance=st.sampled_from(["random", "worst_case"]),
       seed=st.integers(0, 2**31 - 1))
@pytest.mark.slow  # ~8-10 s: in the full suite, not the fast tier
def test_candidate_feasible_every_step_and_separation_held(n, goal_ys, speed, disturbance, seed):
    setup, x0, goals = small_instance(n, goal_ys, speed)
    res = fly(setup, DMPCPlanner(setup), x0, goals, disturbance, seed)
    stats = [s for step in res.steps[1:] for s in step.stats]
    bad = [(s.step, s.vehicle, s.extra.get("candidate_violations")) for s in stats if s.candidate_feasible is False]
    assert not bad, f"candidate infeasible with the disturbance in bounds (margins wrong?): {bad[:3]}"
    assert not [s for s in stats if s.infeasible], "infeasible sub-problem"
    assert not [(s.step, s.vehicle, s.status) for s in stats if s.fallback], "a sub-problem fell back"
    assert all(s.status in SOLVED_STATUSES and not s.timed_out for s in stats), {s.status for s in stats}
    assert all(s.candidate_feasible is not None for s in stats), "a vehicle had no candidate"
    assert all(t is not None for t in res.arrivals_s.values()), f"goal not reached: {res.arrivals_s}"
    seps = exact_min_separation(res, setup)
    worst = min(v[0] for v in seps.values())
    assert worst >= L - 1e-9, f"separation lost: {worst} < {L}"
    # the sampled separation L' > L is what the MILP enforced at the samples: every pair of measured
    # states at a planner step is >= L' apart (the margins b absorb the disturbance since the last plan)
    assert L_SAMPLED > L + 0.05
    for step in res.steps:
        xs = list(step.states.values())
        for i in range(len(xs)):
            for j in range(i + 1, len(xs)):
                assert np.max(np.abs(xs[i][:2] - xs[j][:2])) >= L_SAMPLED - CHECK_TOL


def test_time_out_path_completes_on_candidates_and_stays_safe():
    # the initialisation keeps a real wall-clock limit (init_time_limit_s): the on-line steps time out
    setup, x0, goals = small_instance(3, [-2.0, 2.0, 0.0], 0.4, options={"init_time_limit_s": 30.0})
    setup = dataclasses.replace(setup, time_limit_s=1e-4)
    planner = DMPCPlanner(setup)
    res = fly(setup, planner, x0, goals, "worst_case", 3)
    stats = [s for step in res.steps[1:] for s in step.stats]
    assert any(s.extra.get("timed_out") for s in stats), "a 0.1 ms limit should time out"
    # every sub-problem is exactly one of: solved before the limit (bounds, LPs, presolve, the anchored LP
    # proven optimal), a timed-out MILP that flew the candidate, or one that flew the better plan the
    # candidate-anchored LP found
    def kind(s):
        anchored = s.extra.get("anchored_arrival") is not None
        if s.status in SOLVED_STATUSES and not s.fallback:
            return "solved"
        return {(True, False): "candidate", (False, True): "improved"}.get((s.fallback, anchored))
    kinds = [kind(s) for s in stats]
    assert None not in kinds, [(s.status, s.fallback, s.extra.get("anchored_arrival"), s.extra) for s, k in zip(stats, kinds) if k is None]
    assert all(s.status == "Time limit reached" for s, k in zip(stats, kinds) if k != "solved")
    assert "candidate" in kinds
    anchored = [s for s in stats if s.extra.get("anchored_arrival") is not None]
    assert all(s.extra["anchored_arrival"] < s.extra["horizon"] for s in anchored)
    assert not any(s.infeasible for s in stats)
    assert all(s.candidate_feasible for s in stats)
    assert any(e.kind == "fallback" for e in res.events)
    assert all(t is not None for t in res.arrivals_s.values())
    assert min(v[0] for v in exact_min_separation(res, setup).values()) >= L - 1e-9


def test_disturbance_outside_the_bound_does_not_raise_and_is_reported():
    setup, x0, goals = small_instance(3, [-2.0, 2.0, 0.0], 0.4)
    res = fly(setup, DMPCPlanner(setup), x0, goals, "worst_case", 5, fraction=25.0, duration_s=25.0)
    stats = [s for step in res.steps[1:] for s in step.stats]
    broken = [s for s in stats if s.candidate_feasible is False]
    assert broken, "a 25x disturbance should break the candidate"
    # reported: which constraint the candidate broke, and every active vehicle still got a plan each step
    assert all(s.extra.get("candidate_violations") for s in broken)
    for step in res.steps:
        arrived_now = {v for v in step.states if res.arrivals_s[v] == step.t_s}
        assert set(step.plans) == set(step.states) - arrived_now
    assert len(res.steps) >= 10


def test_centralized_candidate_feasible_and_safe():
    setup, x0, goals = small_instance(3, [1.5, -1.5, 0.3], 0.4)
    res = fly(setup, CentralizedPlanner(setup), x0, goals, "worst_case", 11)
    stats = [s for step in res.steps[1:] for s in step.stats]
    assert stats and all(s.candidate_feasible for s in stats) and not any(s.infeasible for s in stats)
    assert not any(s.fallback for s in stats) and all(s.status == "Optimal" for s in stats)
    assert all(t is not None for t in res.arrivals_s.values())
    assert min(v[0] for v in exact_min_separation(res, setup).values()) >= L - 1e-9


def test_infeasible_candidate_is_repaired_when_the_bound_is_exceeded():
    """Beyond the bound (as on 6-DOF) the candidate often breaks; the LP repair (its binaries kept, the
    continuous part re-optimised) should win most of those steps back, and the run must go on."""
    setup, x0, goals = small_instance(3, [-2.0, 2.0, 0.5], 0.4)
    # the paper's polygon (as this test was designed with): the inscribed one is slower, and under 3x
    # worst-case pushes some vehicles then need longer than the flight time the test allows. A push
    # beyond the bound can also undo the last step to the goal box every step (the plan aims at its
    # tightened edge): the terminal margin is the planner's remedy for that, as on 6-DOF.
    setup = replace(setup, options={**setup.options, "speed_polygon": "circumscribed", "terminal_margin_m": 0.05})
    res = fly(setup, DMPCPlanner(setup), x0, goals, "worst_case", 2, fraction=3.0)
    stats = [s for step in res.steps[1:] for s in step.stats]
    broken = [s for s in stats if s.candidate_feasible is False]
    assert broken, "a 3x worst-case disturbance should break some candidates"
    won_back = [s for s in broken if s.extra.get("repaired") and not s.infeasible]
    assert 2 * len(won_back) >= len(broken), f"repair won back {len(won_back)} of {len(broken)}"
    assert all(t is not None for t in res.arrivals_s.values())
