"""Deterministic solve budgets: without a wall-clock limit, the same seed gives the same plans and solve
statistics (all but wall times) on a machine loaded by CPU hogs, even with budgets small enough to stop
solves early."""
from __future__ import annotations

import dataclasses
import subprocess
import sys

import numpy as np
import pytest

from harness.sim.linear_twin import run_linear_world
from planners.contract import PlannerSetup, VehicleLimits
from planners.dmpc.decentralized import DMPCPlanner


def _paper_like(n: int = 7):
    names = tuple(f"v{i + 1}" for i in range(n))
    lim = VehicleLimits(v_max_mps=0.8, f_max_mps2=0.2, f_w_mps2=0.02)
    # budgets that bind: one branch-and-bound node per solve; optimal arrival asked for
    setup = PlannerSetup(vehicles=names, limits={v: lim for v in names}, T_s=1.0, horizon=24,
                         separation_L_m=0.6, goal_tolerance_m=0.3, mip_rel_gap=0.0,
                         options={"mip_max_nodes": 1, "init_mip_max_nodes": 1, "mip_abs_gap": 0.99})
    ys = np.linspace(5.0, -5.0, n)
    goal_ys = np.random.default_rng(0).uniform(-5.0, 5.0, n)  # crossing traffic that needs branching
    x0 = {v: np.array([-5.0, ys[i], 0.5, 0.0]) for i, v in enumerate(names)}
    goals = {v: np.array([5.0, goal_ys[i]]) for i, v in enumerate(names)}
    return setup, x0, goals


def _fly(setup, x0, goals):
    return run_linear_world(setup, DMPCPlanner(setup), x0, goals, altitudes_m={v: 0.0 for v in setup.vehicles},
                            goal_changes={}, disturbance="random", fraction=1.0,
                            rng=np.random.default_rng(12345), duration_s=40.0, truth_hz=1.0)


def _no_wall_times(d: dict) -> dict:
    return {k: v for k, v in d.items() if not k.endswith("time_s")}


def _fingerprint(res):
    out = []
    for step in res.steps:
        plans = {v: (p.t0_s, p.positions_m.tobytes(), p.velocities_mps.tobytes(), p.accels_mps2.tobytes(),
                     p.arrival_step) for v, p in step.plans.items()}
        stats = [(s.vehicle, s.step, s.status, repr(s.mip_gap), s.fallback, s.candidate_feasible, s.infeasible,
                  s.timed_out, s.work, repr(sorted(_no_wall_times(s.extra).items())))
                 for s in step.stats]
        out.append((step.k, plans, stats))
    return out


def _hogs(n: int):
    return [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(n)]


@pytest.mark.slow
def test_same_seed_same_plans_and_stats_under_cpu_load():
    setup, x0, goals = _paper_like()
    assert setup.time_limit_s is None
    quiet = _fly(setup, x0, goals)
    stats = [s for st in quiet.steps for s in st.stats]
    assert any(s.timed_out for s in stats), "the budgets should bind on some solves"
    assert all(s.extra["timed_out"] == s.timed_out for s in stats)
    assert all(s.work >= 1 for s in stats if s.timed_out)  # at least the node the budget stopped at
    assert all(t is not None for t in quiet.arrivals_s.values())
    hogs = _hogs(2)
    try:
        loaded = _fly(setup, x0, goals)
    finally:
        for p in hogs:
            p.kill()
            p.wait()
    assert _fingerprint(loaded) == _fingerprint(quiet)


def test_wall_clock_limit_only_when_the_run_sets_one():
    """A number in time_limit_s is a wall-clock limit: a tiny one stops solves (flagged timed out)."""
    setup, x0, goals = _paper_like(3)
    # (the initialisation keeps a generous wall-clock limit: the on-line solves are the ones cut short)
    # strategy 'full': every on-line sub-problem is a MILP (the anchored path may settle some with LPs alone,
    # and then nothing is there for the limit to stop)
    setup = dataclasses.replace(setup, time_limit_s=1e-4, options={"mip_abs_gap": 0.99, "init_time_limit_s": 30.0,
                                                                   "strategy": "full"})
    res = _fly(setup, x0, goals)
    stats = [s for st in res.steps[1:] for s in st.stats]
    assert any(s.timed_out for s in stats)
    assert not any(s.infeasible for s in stats)
