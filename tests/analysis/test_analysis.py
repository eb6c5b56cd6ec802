"""Known-answer tests of the separation analysis, the disturbance audit and the verdict."""
import numpy as np

from harness.analysis.audit import disturbance_audit, disturbance_series
from harness.analysis.separation import chord_min_inf, intersample_lower_bound
from harness.analysis.verdict import BrokenAssumption, decide
from harness.analysis.world_analysis import AnalysisContext, analyse
from harness.sim.results import PlannerStep, Track, WorldResult
from planners.contract import Plan, SolveStats, VehicleLimits
from planners.model.linear_model import double_integrator

LIM = {"a": VehicleLimits(60, 2, 0.3), "b": VehicleLimits(60, 2, 0.3)}


def _ctx(L=500.0, H=300.0, z=None):
    return AnalysisContext(L, H, 5.0, LIM, z or {"a": 1000.0, "b": 1000.0})


def _track(t, x, y, z=1000.0, active=None):
    pos = np.stack([x, y, np.full_like(t, z)], axis=1)
    vel = np.gradient(pos, t, axis=0)
    return Track(t, pos, vel, np.ones_like(t, bool) if active is None else active)


def _world(a, b, steps=()):
    return WorldResult("jsbsim", {"a": a, "b": b}, list(steps))


def test_head_on_pass_closest_approach_and_time_inside():
    t = np.arange(0, 100.01, 0.1)
    # a flies east at 50 m/s along y=0, b west along y=200: they pass at t=50 at 200 m (inf-norm 200).
    an = analyse(_world(_track(t, -2500 + 50 * t, 0 * t), _track(t, 2500 - 50 * t, 200 + 0 * t)), _ctx())
    (row,) = an.pairs
    assert abs(row["min_separation_m"] - 200.0) < 1e-6
    assert abs(row["t_closest_s"] - 50.0) < 0.11
    # inside 500 m in the inf-norm while |x_a - x_b| = |100 t - 5000| < 500: t in (45, 55): 10 s
    assert abs(row["time_inside_L_s"] - 10.0) < 0.25
    assert abs(row["min_horizontal_m"] - 200.0) < 1e-6
    assert row["nmac"] is False  # 200 m > 152.4 m horizontally
    # straight lines: the inter-sample bound is the chord minimum itself (no acceleration)
    assert abs(row["lower_bound_m"] - 200.0) < 1e-6


def test_inactive_samples_are_ignored():
    t = np.arange(0, 100.01, 0.1)
    an = analyse(_world(_track(t, -2500 + 50 * t, 0 * t, active=t < 40), _track(t, 2500 - 50 * t, 0 * t)), _ctx())
    assert an.pairs[0]["min_separation_m"] > 900  # a left the problem before the pass


def test_intersample_bound_sees_a_pass_between_samples():
    """Samples 1 s apart straddle a crossing: the sampled minimum misses it, the bound does not."""
    t = np.arange(0, 20.01, 1.0)
    a = _track(t, -1000 + 100 * t + 50, 0 * t)  # at x = 0 at t = 9.5, between samples
    b = _track(t, 0 * t, 1000 - 100 * t - 50)
    w = _world(a, b)
    an = analyse(w, _ctx())
    sampled = an.pairs[0]["min_separation_sampled_m"]
    assert sampled >= 50.0 - 1e-9  # the samples see 50 m at best
    # the truth passes through 0 m inf-norm... (x_a = 0 at t=9.5 when y_b = 0): the bound must be <= 0
    assert an.pairs[0]["lower_bound_m"] <= 1e-9
    assert chord_min_inf(np.array([[-50.0, 50.0]]), np.array([[50.0, -50.0]]))[0] == 0.0
    lb = intersample_lower_bound(w)[("a", "b")]
    assert lb <= 1e-9


def test_vertical_separation_by_assigned_levels_is_not_an_operational_loss():
    t = np.arange(0, 100.01, 0.5)
    a = _track(t, -2500 + 50 * t, 0 * t, z=3000.0)
    b = _track(t, 2500 - 50 * t, 0 * t, z=3300.0 - 5.0)  # 295 m below its pair: still "at its level"
    an = analyse(_world(a, b), _ctx(z={"a": 3000.0, "b": 3300.0}))
    assert an.pairs[0]["min_horizontal_m"] < 1.0 and an.operational_losses == []
    # the same pair assigned the same level: a loss of separation as ATC counts it
    an2 = analyse(_world(a, _track(t, 2500 - 50 * t, 0 * t, z=3100.0)), _ctx(z={"a": 3000.0, "b": 3100.0}))
    assert len(an2.operational_losses) == 1 and an2.operational_losses[0]["min_vertical_m"] < 300.0


def _steps_with_disturbance(ws, T=5.0, first_x=(0.0, 0.0, 50.0, 0.0)):
    A, B = double_integrator(T)
    rng = np.random.default_rng(0)
    x = np.array(first_x)
    xs, us = [x], []
    for w in ws:
        u = rng.uniform(-1, 1, 2)
        x = A @ x + B @ (u + w)
        xs.append(x)
        us.append(u)
    steps = [PlannerStep(k, k * T, {"a": xs[k]}, {"a": Plan("a", k * T, T, np.zeros((2, 2)), np.zeros((2, 2)), us[k][None, :])},
                         [SolveStats("a", k, 0.0, "Optimal")], truth={"a": xs[k]}, active=("a",))
             for k in range(len(ws))]
    steps.append(PlannerStep(len(ws), len(ws) * T, {}, {}, [], truth={"a": xs[-1]}, active=("a",), final=True))
    return steps, np.array(xs)


def test_disturbance_audit_recovers_injected_disturbance_from_the_truth_at_steps():
    ws = np.random.default_rng(1).uniform(-0.3, 0.3, (10, 2))
    steps, xs = _steps_with_disturbance(ws)
    d = disturbance_series(WorldResult("x", {}, steps), 5.0, LIM)
    assert np.allclose(d["a"]["w_mps2"], ws, atol=1e-9)
    assert d["a"]["phase"][0] == "start-up" and d["a"]["phase"][1] == "in flight"


def test_audit_tolerance_worst_case_vertex_is_not_broken_but_just_beyond_is():
    ws = np.tile([0.3, -0.3], (6, 1))  # exactly on the bound F_w = 0.3, as the worst-case twin flies
    steps, _ = _steps_with_disturbance(ws)
    aud = disturbance_audit(disturbance_series(WorldResult("x", {}, steps), 5.0, LIM), LIM)
    assert aud["steps_exceeding"] == 0 and abs(aud["max_ratio"] - 1.0) < 1e-9
    ws[3] = [0.3 * 1.001, 0.0]
    steps, _ = _steps_with_disturbance(ws)
    aud = disturbance_audit(disturbance_series(WorldResult("x", {}, steps), 5.0, LIM), LIM)
    assert aud["steps_exceeding"] == 1 and aud["first_exceedance"]["t_s"] == 15.0


def test_first_and_worst_exceedance_are_their_own_vehicles():
    """The F_w entry names the first vehicle to exceed and, separately, the fleet's worst ratio."""
    T = 5.0
    sa, _ = _steps_with_disturbance(np.array([[0.0, 0.0], [0.6, 0.0], [0.0, 0.0]]))
    sb, _ = _steps_with_disturbance(np.array([[0.0, 0.0], [0.0, 0.0], [3.0, 0.0]]), first_x=(1e4, 0, 50, 0))
    steps = []
    for x, y in zip(sa, sb):
        steps.append(PlannerStep(x.k, x.t_s, {**x.states, "b": y.states.get("a")} if x.states else {},
                                 {**x.plans, **({"b": y.plans["a"]} if y.plans else {})}, x.stats,
                                 truth={"a": x.truth["a"], "b": y.truth["a"]}, active=("a", "b"), final=x.final))
    lim = {"a": LIM["a"], "b": LIM["a"]}
    aud = disturbance_audit(disturbance_series(WorldResult("x", {}, steps), T, lim), lim)
    assert aud["first_exceedance"]["vehicle"] == "a" and abs(aud["first_exceedance"]["ratio"] - 2.0) < 1e-6
    assert aud["worst"]["vehicle"] == "b" and abs(aud["worst"]["ratio"] - 10.0) < 1e-6


def test_verdicts():
    w = WorldResult("linear", {}, [])
    br = [BrokenAssumption("disturbance bound F_w", 3, 40.0, "a", "in flight", sentence="x")]
    assert decide(w, 600, 500, [], True).verdict == "held"
    assert decide(w, 500.0 * (1 - 1e-12), 500, [], True).verdict == "held"  # rounding at the edge
    assert decide(w, 600, 500, br, True).verdict == "held_although_assumption_broke"
    assert decide(w, 300, 500, br, True).verdict == "lost_assumption_broke"
    assert decide(w, 300, 500, [], True).verdict == "lost_assumptions_held"
    assert decide(w, 300, 500, [], False).verdict == "lost_no_guarantee"
    assert decide(w, float("nan"), 500, [], True).verdict == "diverged"
    assert decide(WorldResult("x", {}, [], diverged={"a": "stall"}), 600, 500, [], True).verdict == "diverged"
