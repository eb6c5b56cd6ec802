"""The linear world: exact ZOH sampling, exact minimum separation, events, stopping, bad input."""
from __future__ import annotations

import numpy as np
import pytest

from harness.sim.linear_twin import min_separation_exact, run_linear_world
from planners.contract import Plan, PlannerOutput, PlannerSetup, SolveStats, VehicleLimits


class ConstantAccel:
    """Applies a fixed acceleration forever; declares arrival at a given step (for world tests)."""

    def __init__(self, setup: PlannerSetup, accel=(0.1, 0.0), arrive_at=None):
        self.setup, self.accel, self.arrive_at = setup, np.asarray(accel, float), arrive_at or {}

    def step(self, inp):
        s = self.setup
        plans = {}
        arrived = tuple(v for v in inp.active if self.arrive_at.get(v) == inp.step)
        for v in inp.active:
            if v in arrived:
                continue
            st = inp.states[v]
            accs = np.tile(self.accel, (s.horizon, 1))
            pos, vel = [st.position_m], [st.velocity_mps]
            for j in range(s.horizon):
                pos.append(pos[-1] + vel[-1] * s.T_s + 0.5 * accs[j] * s.T_s**2)
                vel.append(vel[-1] + accs[j] * s.T_s)
            plans[v] = Plan(v, inp.t_s, s.T_s, np.array(pos), np.array(vel), accs)
        return PlannerOutput(plans, [SolveStats(v, inp.step, 0.0, "ok") for v in plans], arrived)


def setup2(fw=0.0):
    names = ("a", "b")
    lim = VehicleLimits(v_max_mps=5.0, f_max_mps2=1.0, f_w_mps2=fw)
    return PlannerSetup(vehicles=names, limits={v: lim for v in names}, T_s=2.0, horizon=4,
                        separation_L_m=1.0, goal_tolerance_m=0.5)


def test_dense_tracks_are_the_exact_zoh_trajectory():
    s = setup2()
    x0 = {"a": np.array([0.0, 0.0, 1.0, 0.0]), "b": np.array([0.0, 5.0, 0.0, 0.0])}
    res = run_linear_world(s, ConstantAccel(s), x0, {"a": np.zeros(2) + 100, "b": np.zeros(2) + 100},
                           altitudes_m={"a": 100.0, "b": 200.0}, goal_changes={}, disturbance="none",
                           fraction=1.0, rng=np.random.default_rng(0), duration_s=6.0, truth_hz=10.0)
    tr = res.tracks["a"]
    t = tr.t_s
    assert np.isclose(t[1] - t[0], 0.1) and np.isclose(t[-1], 6.0)
    assert np.allclose(tr.pos_m[:, 0], 1.0 * t + 0.5 * 0.1 * t**2)
    assert np.allclose(tr.vel_mps[:, 0], 1.0 + 0.1 * t)
    assert np.all(tr.pos_m[:, 2] == 100.0) and np.all(res.tracks["b"].pos_m[:, 2] == 200.0)
    # planner steps at 0, 2, 4; at 6 s (the end) only the truth is recorded, to audit the step at 4 s
    assert [(st.k, st.final) for st in res.steps] == [(0, False), (1, False), (2, False), (3, True)]


def test_disturbance_bounds_and_worst_case_vertices():
    s = setup2(fw=0.2)
    x0 = {"a": np.array([0.0, 0.0, 0.0, 0.0]), "b": np.array([3.0, 4.0, 0.0, 0.0])}
    goals = {"a": np.full(2, 100.0), "b": np.full(2, 100.0)}
    for mode in ("random", "worst_case"):
        res = run_linear_world(s, ConstantAccel(s, (0.0, 0.0)), x0, goals, altitudes_m={"a": 0, "b": 0},
                               goal_changes={}, disturbance=mode, fraction=0.5, rng=np.random.default_rng(1),
                               duration_s=10.0, truth_hz=1.0)
        w = np.array(res.info["w"]["a"])
        assert np.all(np.abs(w) <= 0.1 + 1e-12)
        if mode == "worst_case":
            assert np.allclose(np.abs(w), 0.1)
            assert np.all(w[0] > 0)  # first push: towards b, which is up and to the right
    with pytest.raises(ValueError, match="disturbance mode"):
        run_linear_world(s, ConstantAccel(s), x0, goals, altitudes_m={"a": 0, "b": 0}, goal_changes={},
                         disturbance="gusty", fraction=1.0, rng=np.random.default_rng(0), duration_s=1, truth_hz=1)


def test_arrival_ends_the_track_at_the_arrival_instant_and_stops_when_all_arrived():
    s = setup2()
    x0 = {"a": np.array([0.0, 0.0, 1.0, 0.0]), "b": np.array([0.0, 5.0, 1.0, 0.0])}
    pl = ConstantAccel(s, arrive_at={"a": 1, "b": 3})
    seen = []
    res = run_linear_world(s, pl, x0, {"a": np.zeros(2), "b": np.zeros(2)}, altitudes_m={"a": 0, "b": 0},
                           goal_changes={"b": [(2.0, np.array([1.0, 1.0]))]}, disturbance="none", fraction=1.0,
                           rng=np.random.default_rng(0), duration_s=100.0, truth_hz=2.0, progress=seen.append)
    assert res.arrivals_s == {"a": 2.0, "b": 6.0}
    ta = res.tracks["a"]
    # the arrival instant is the track's last sample, still in the problem: it counts for separation
    assert ta.t_s[-1] == 2.0 and ta.active.all()
    assert seen == [0.0, 2.0, 4.0, 6.0]
    kinds = [e.kind for e in res.events]
    assert kinds.count("arrival") == 2 and "goal_change" in kinds


def test_min_separation_exact_against_dense_sampling():
    rng = np.random.default_rng(3)
    T = 1.5
    for _ in range(300):
        xa, xb = rng.normal(size=4) * 2, rng.normal(size=4) * 2
        aa, ab = rng.normal(size=2), rng.normal(size=2)
        m, tm = min_separation_exact(xa, aa, xb, ab, T)
        t = np.linspace(0, T, 4001)[:, None]
        ra = xa[:2] + xa[2:] * t + 0.5 * aa * t**2
        rb = xb[:2] + xb[2:] * t + 0.5 * ab * t**2
        dense = np.max(np.abs(ra - rb), axis=1).min()
        assert dense >= m - 1e-12, "exact minimum above a sampled value"
        assert dense - m <= 0.01
        assert 0 <= tm <= T
        d_tm = xa[:2] - xb[:2] + (xa[2:] - xb[2:]) * tm + 0.5 * (aa - ab) * tm**2
        assert np.isclose(np.max(np.abs(d_tm)), m)


def test_exact_separation_covers_the_last_interval_before_arrival():
    """Two aircraft converge during the interval that ends with one's arrival: the exact minimum of
    that interval must be in the analysis (it used to be dropped with the arrival step)."""
    from harness.sim.linear_twin import exact_min_separation

    s = setup2()
    x0 = {"a": np.array([0.0, 0.0, 1.0, 0.0]), "b": np.array([4.0, 0.05, -1.0, 0.0])}
    res = run_linear_world(s, ConstantAccel(s, (0.0, 0.0), arrive_at={"a": 1, "b": 1}), x0,
                           {"a": np.zeros(2), "b": np.zeros(2)}, altitudes_m={"a": 0, "b": 0}, disturbance="none",
                           duration_s=10.0, truth_hz=1.0)
    m, tm = exact_min_separation(res)[("a", "b")]
    # they meet at t = 2 (x = 2 each), 0.05 m apart in y: the arrival instant itself
    assert np.isclose(m, 0.05) and np.isclose(tm, 2.0)


def test_non_finite_state_is_divergence_not_held():
    from harness.analysis.world_analysis import AnalysisContext, analyse

    s = setup2()
    x0 = {"a": np.array([np.nan, 0.0, 1.0, 0.0]), "b": np.array([0.0, 5.0, 1.0, 0.0])}
    res = run_linear_world(s, ConstantAccel(s), x0, {"a": np.zeros(2) + 50, "b": np.zeros(2) + 50},
                           altitudes_m={"a": 0, "b": 0}, disturbance="none", duration_s=10.0, truth_hz=1.0)
    an = analyse(res, AnalysisContext(1.0, 300.0, s.T_s, s.limits, {"a": 0, "b": 0}))
    assert "a" in res.diverged and an.verdict.verdict == "diverged"
