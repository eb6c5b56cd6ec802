"""The candidate-anchored path against the full MILP on real DMPC sub-problems: its bounds are valid
(never above the full MILP's optimum), its proofs exact (a sub-problem it calls optimal has the full
MILP's optimal arrival), its plans pass the constraint checks and never arrive later than the candidate;
and the LP session re-solves under changed bounds as a fresh model would."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import planners.dmpc.decentralized
from harness.sim.linear_twin import run_linear_world
from planners.contract import PlannerSetup, VehicleLimits
from planners.dmpc.anchored import own_arrival_bound
from planners.dmpc.decentralized import DMPCPlanner
from planners.dmpc.milp_options import MilpOptions
from planners.dmpc.plumbing import check_all
from planners.dmpc.subproblem import OPTIMAL, SOLVED_STATUSES, solve_single
from planners.milp.container import Budget, LpSession, Milp

LIM = VehicleLimits(v_max_mps=0.8, f_max_mps2=0.2, f_w_mps2=0.02)
EXACT = {"local_radius": None, "mip_min_gain": 1}


def _capture(monkeypatch, setup, x0, goals, disturbance, seed, steps):
    """Fly DMPC for ``steps`` planner steps and record every sub-problem it solved with a feasible
    candidate: (vm, x0, goal, G, others, cand, setup, step, tol)."""
    seen = []
    real = planners.dmpc.decentralized.solve_single

    def record(vm, x, goal, G, others, cand, cand_ok, s, opts, step, tol, **kw):
        if cand is not None and cand_ok and not kw:
            seen.append((vm, x, goal, G, others, cand, s, step, tol))
        return real(vm, x, goal, G, others, cand, cand_ok, s, opts, step, tol, **kw)

    monkeypatch.setattr(planners.dmpc.decentralized, "solve_single", record)
    run_linear_world(setup, DMPCPlanner(setup), x0, goals, altitudes_m={v: 0.0 for v in setup.vehicles},
                     goal_changes={}, disturbance=disturbance, fraction=1.0, rng=np.random.default_rng(seed),
                     duration_s=float(steps), truth_hz=1.0)
    return seen


def _instance(goal_ys, n):
    names = tuple(f"v{i + 1}" for i in range(n))
    setup = PlannerSetup(vehicles=names, limits={v: LIM for v in names}, T_s=1.0, horizon=20, separation_L_m=0.6,
                         goal_tolerance_m=0.3, mip_rel_gap=0.0, options={"mip_abs_gap": 0.99, **EXACT})
    ys = np.linspace(4.0, -4.0, n)
    x0 = {v: np.array([-4.0, ys[i], 0.5, 0.0]) for i, v in enumerate(names)}
    goals = {v: np.array([4.0, goal_ys[i]]) for i, v in enumerate(names)}
    return setup, x0, goals


@settings(max_examples=12, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(goal_ys=st.lists(st.floats(-4.0, 4.0), min_size=4, max_size=4),
       disturbance=st.sampled_from(["random", "worst_case"]), seed=st.integers(0, 2**31 - 1))
@pytest.mark.slow  # ~8-10 s: in the full suite, not the fast tier
def test_anchored_proofs_are_exact_and_bounds_valid(monkeypatch, goal_ys, disturbance, seed):
    setup, x0, goals = _instance(goal_ys, 4)
    subs = _capture(monkeypatch, setup, x0, goals, disturbance, seed, steps=4)
    assert subs
    exact = MilpOptions(strategy="anchored", **EXACT)
    fast = MilpOptions(strategy="anchored")  # the defaults: a neighbourhood MILP, small gains left
    full = MilpOptions(strategy="full")
    for vm, x, goal, G, others, cand, s, step, tol in subs:
        tr_f, st_f = solve_single(vm, x, goal, G, others, cand, True, s, full, step, tol)
        assert st_f.status == OPTIMAL and not st_f.fallback
        bound, _, stopped = own_arrival_bound(vm, x, goal, G, cand.arrival, tol, Budget())
        assert not stopped
        assert bound <= tr_f.arrival  # a relaxation: never above the optimum
        for opts in (exact, fast):
            tr, st_ = solve_single(vm, x, goal, G, others, cand, True, s, opts, step, tol)
            assert not st_.fallback and not st_.infeasible and st_.status in SOLVED_STATUSES
            assert not check_all(vm, tr, goal, G, others, tol)
            assert tr_f.arrival <= tr.arrival <= cand.arrival
            if st_.status == OPTIMAL:
                assert tr.arrival == tr_f.arrival, (st_.extra.get("solved_by"), tr.arrival, tr_f.arrival)


def test_the_bounds_settle_most_sub_problems_without_a_milp(monkeypatch):
    """Past the first steps the candidate is usually optimal already: the own-dynamics bound or the LPs
    prove it, and the MILP is the exception (what the speed of the anchored path rests on)."""
    setup, x0, goals = _instance([3.0, -3.0, 1.0, -1.0], 4)
    subs = _capture(monkeypatch, setup, x0, goals, "random", 5, steps=12)
    opts = MilpOptions(strategy="anchored")
    by = [solve_single(vm, x, goal, G, others, cand, True, s, opts, step, tol)[1].extra.get("solved_by")
          for vm, x, goal, G, others, cand, s, step, tol in subs]
    assert len(by) >= 30
    assert by.count("MILP") <= len(by) // 4, by


def test_lp_session_resolves_like_a_fresh_model():
    """min x + 2 y s.t. x + y >= 1, 0 <= x, y <= 1: bound changes apply and are undone between solves."""
    m = Milp()
    m.add_vars(2, 0.0, 1.0, cost=[1.0, 2.0])
    m.add_row([0, 1], [1.0, 1.0], lo=1.0)
    lp = LpSession(m, Budget())
    x, infeasible = lp.solve({}, {})
    assert np.allclose(x, [1.0, 0.0]) and not infeasible
    x, _ = lp.solve({}, {0: 0.25})  # x <= 0.25: y takes the rest
    assert np.allclose(x, [0.25, 0.75])
    x, infeasible = lp.solve({}, {0: 0.0, 1: 0.5})
    assert x is None and infeasible
    x, _ = lp.solve({}, {})  # every bound back at the model's
    assert np.allclose(x, [1.0, 0.0])


def test_a_budget_stop_is_no_infeasibility_proof():
    """An LP stopped by its iteration budget proves nothing: no solution, and not 'infeasible'."""
    rng = np.random.default_rng(0)
    m = Milp()
    m.add_vars(40, 0.0, 1.0, cost=rng.uniform(1.0, 2.0, 40).tolist())
    for _ in range(30):
        m.add_row(rng.choice(40, 6, replace=False), rng.uniform(0.5, 1.5, 6), lo=1.0)
    assert LpSession(m, Budget()).solve({}, {})[0] is not None
    x, infeasible = LpSession(m, Budget(lp_iterations=2)).solve({}, {})
    assert x is None and not infeasible


@pytest.mark.parametrize("wind", [(5.0, 0.0), (0.0, -4.0)])
def test_wind_makes_the_speed_band_an_airspeed_band(wind):
    """With the wind given, a fixed-wing vehicle flying downwind plans at its airspeed band, a ground speed
    above the band's top; without it the ground speed itself is held in the band (and it arrives later)."""
    lim = VehicleLimits(v_max_mps=56.0, f_max_mps2=0.78, f_w_mps2=0.05, v_min_mps=44.0)
    setup = PlannerSetup(vehicles=("a",), limits={"a": lim}, T_s=5.0, horizon=30, separation_L_m=500.0,
                         goal_tolerance_m=300.0)
    w = np.asarray(wind)
    u = w / np.linalg.norm(w)
    x0 = {"a": np.r_[0.0, 0.0, 50.0 * u + w]}  # 50 m/s airspeed, downwind
    goals = {"a": 6000.0 * u}
    band_top = 56.0 * np.cos(np.pi / 8)  # the inscribed 8-gon's faces
    arrival = {}
    for name, opts in (("air", {"wind_mps": list(wind)}), ("ground", {})):
        s = dataclasses.replace(setup, options=opts)
        pl = DMPCPlanner(s)
        res = run_linear_world(s, pl, x0, goals, altitudes_m={"a": 0.0}, goal_changes={}, disturbance="none",
                               fraction=1.0, rng=np.random.default_rng(0), duration_s=200.0, truth_hz=1.0)
        assert not any(st_.infeasible or st_.fallback for step in res.steps for st_ in step.stats)
        vm, c = pl.models["a"], pl.models["a"].margins.c
        v = res.steps[0].plans["a"].velocities_mps[1:]
        ref = v - w if name == "air" else v
        need = band_top - np.array([c[min(j, len(c) - 1)] for j in range(1, len(v) + 1)])
        assert np.all(np.max(ref @ vm.G.T, axis=1) <= need + 1e-6)
        if name == "air":
            assert np.max(np.linalg.norm(v, axis=1)) > band_top + 1.0
        arrival[name] = res.arrivals_s["a"]
    assert arrival["air"] < arrival["ground"]
