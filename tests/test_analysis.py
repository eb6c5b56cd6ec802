"""Known-answer tests of the separation analysis and the verdict."""
import numpy as np

from harness import analysis
from harness.result import Track, WorldResult
from planners.base import VehicleLimits


def _track(t, x, y, z=1000.0, active=None):
    pos = np.stack([x, y, np.full_like(t, z)], axis=1)
    vel = np.gradient(pos, t, axis=0)
    return Track(t, pos, vel, np.ones_like(t, bool) if active is None else active)


def test_head_on_pass_closest_approach_and_time_inside():
    t = np.arange(0, 100.01, 0.1)
    # a flies east at 50 m/s along y=0, b west along y=200: they pass at t=50 at 200 m (inf-norm 200).
    a = _track(t, -2500 + 50 * t, 0 * t)
    b = _track(t, 2500 - 50 * t, 200 + 0 * t)
    w = WorldResult("linear", {"a": a, "b": b}, [])
    (row,) = analysis.pair_metrics(analysis.pair_series(w), L_m=500.0)
    assert abs(row["min_separation_m"] - 200.0) < 1e-6
    assert abs(row["t_closest_s"] - 50.0) < 0.11
    # inside 500 m in the inf-norm while |x_a - x_b| = |100 t - 5000| < 500: t in (45, 55): 10 s
    assert abs(row["time_inside_L_s"] - 10.0) < 0.25
    assert abs(row["min_horizontal_m"] - 200.0) < 1e-6
    assert row["nmac"] is False  # 200 m > 152.4 m horizontally


def test_inactive_samples_are_ignored():
    t = np.arange(0, 100.01, 0.1)
    act = t < 40
    a = _track(t, -2500 + 50 * t, 0 * t, active=act)
    b = _track(t, 2500 - 50 * t, 0 * t)
    (row,) = analysis.pair_metrics(analysis.pair_series(WorldResult("x", {"a": a, "b": b}, [])), 500.0)
    assert row["min_separation_m"] > 900  # a left the problem before the pass


def test_verdicts():
    h = {"infeasible": 0}
    audit_ok = {"steps_exceeding": 0, "speed_excursions": []}
    audit_bad = {"steps_exceeding": 3, "max_ratio": 2.5, "first_exceedance": {"t_s": 40.0, "vehicle": "a", "ratio": 1.3},
                 "speed_excursions": []}
    assert analysis.verdict(600, 500, audit_ok, h, {})["verdict"] == "held"
    assert analysis.verdict(600, 500, audit_bad, h, {})["verdict"] == "held_although_assumption_broke"
    v = analysis.verdict(300, 500, audit_bad, h, {})
    assert v["verdict"] == "lost_assumption_broke" and "disturbance bound" in v["explanation"]
    assert analysis.verdict(300, 500, audit_ok, h, {})["verdict"] == "lost_assumptions_held"
    assert analysis.verdict(600, 500, audit_ok, h, {"a": "stall"})["verdict"] == "diverged"


def test_disturbance_audit_recovers_injected_disturbance():
    from harness.result import PlannerStep
    from planners.base import Plan

    T = 5.0
    A, B = analysis.zoh_double_integrator(T)
    rng = np.random.default_rng(0)
    x = np.array([0.0, 0.0, 50.0, 0.0])
    xs, us, ws = [x], [], []
    for _ in range(10):
        u = rng.uniform(-1, 1, 2)
        w = rng.uniform(-0.3, 0.3, 2)
        x = A @ x + B @ (u + w)
        xs.append(x)
        us.append(u)
        ws.append(w)
    t = np.arange(11) * T
    xs = np.array(xs)
    tr = Track(t, np.column_stack([xs[:, :2], np.zeros(11)]), np.column_stack([xs[:, 2:], np.zeros(11)]), np.ones(11, bool))
    steps = [PlannerStep(k, k * T, {}, {"a": Plan("a", k * T, T, np.zeros((2, 2)), np.zeros((2, 2)), us[k][None, :])}, [])
             for k in range(10)]
    d = analysis.disturbance_series(WorldResult("x", {"a": tr}, steps), T, {"a": VehicleLimits(60, 2, 0.3)})
    assert np.allclose(d["a"]["w_mps2"], np.array(ws), atol=1e-9)
    assert d["a"]["ratio"].max() <= 1.0 + 1e-9
