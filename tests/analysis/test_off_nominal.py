"""Known answers on the analysis's off-nominal paths: an accelerating pair between truth samples, the
audit of a skipped step, and the verdict when the planner worked on an older plan's continuation.

Every expected value is worked out by hand in the test (closed forms of a parabola, injected
disturbances), never taken from the code under test."""
import numpy as np

from harness.analysis.audit import disturbance_audit, disturbance_series, planner_health
from harness.analysis.separation import intersample_lower_bound
from harness.analysis.verdict import BrokenAssumption, broken_assumptions, decide
from harness.analysis.world_analysis import AnalysisContext, analyse
from harness.sim.results import PlannerStep, Track, WorldResult
from planners.contract import Plan, SolveStats, VehicleLimits
from planners.model.linear_model import double_integrator

T = 5.0
LIM = {"a": VehicleLimits(60, 2, 0.3), "b": VehicleLimits(60, 2, 0.3)}


def _parabola_track(c, sign, accel=2.0, h=1.0):
    """x(t) = sign (c + accel/2 (t - h/2)^2), y = 0, sampled at t = 0 and h: the samples sit at
    sign (c + accel h^2 / 8) and the path dips to sign c at t = h/2, between them."""
    t = np.array([0.0, h])
    x = sign * (c + 0.5 * accel * (t - h / 2) ** 2)
    vx = sign * accel * (t - h / 2)
    pos = np.stack([x, 0 * t, np.full(2, 1000.0)], axis=1)
    vel = np.stack([vx, 0 * t, 0 * t], axis=1)
    return Track(t, pos, vel, np.ones(2, bool))


def test_between_sample_bound_subtracts_the_curvature_of_an_accelerating_pair():
    # a: x = 10 + (t - 1/2)^2 (2 m/s^2), b at rest at the origin: samples 10.25 m apart, closest 10.0 m
    # at t = 0.5 s. Chord minimum 10.25 minus A h^2 / 8 = 2 * 1 / 8 = 0.25: the bound is exactly 10.0.
    still = Track(np.array([0.0, 1.0]), np.array([[0.0, 0, 1000], [0.0, 0, 1000]]), np.zeros((2, 3)), np.ones(2, bool))
    lb = intersample_lower_bound(WorldResult("jsbsim", {"a": _parabola_track(10.0, 1), "b": still}, []))
    assert abs(lb[("a", "b")] - 10.0) < 1e-9
    # both accelerate away from each other's path: offset 20 + 2 (t - 1/2)^2, samples 20.5, closest 20.0;
    # the bound subtracts (A_a + A_b) h^2 / 8 = 4 / 8 = 0.5
    lb = intersample_lower_bound(WorldResult("jsbsim", {"a": _parabola_track(10.0, 1), "b": _parabola_track(10.0, -1)}, []))
    assert abs(lb[("a", "b")] - 20.0) < 1e-9


def _plan(v, t0, accels):
    n = len(accels)
    return Plan(v, t0, T, np.zeros((n + 1, 2)), np.zeros((n + 1, 2)), np.array(accels, float))


def test_a_skipped_step_is_audited_against_the_newest_plan_flown():
    """The plan made at t = 0 holds u0 over [0, 5) and u1 over [5, 10); step 1 (t = 5) is skipped, so the
    aircraft flies u1 of the t = 0 plan there, and the audit must subtract u1, not a zero input."""
    A, B = double_integrator(T)
    u0, u1 = np.array([0.2, -0.1]), np.array([0.5, -0.4])
    w0, w1 = np.array([0.05, 0.1]), np.array([0.1, 0.2])
    x0 = np.array([0.0, 0.0, 50.0, 0.0])
    x1 = A @ x0 + B @ (u0 + w0)
    x2 = A @ x1 + B @ (u1 + w1)
    steps = [PlannerStep(0, 0.0, {"a": x0}, {"a": _plan("a", 0.0, [u0, u1])}, [SolveStats("a", 0, 0.0, "Optimal")],
                         truth={"a": x0}, active=("a",)),
             PlannerStep(1, T, {}, {}, [], truth={"a": x1}, active=("a",), skipped=True),
             PlannerStep(2, 2 * T, {}, {}, [], truth={"a": x2}, active=("a",), final=True)]
    d = disturbance_series(WorldResult("jsbsim", {}, steps), T, LIM)["a"]
    assert np.allclose(d["w_mps2"], [w0, w1], atol=1e-9)
    assert np.allclose(d["w_inf_mps2"], [0.1, 0.2], atol=1e-9)


def _straight(y, vx, t):
    pos = np.stack([-2000.0 + vx * t, np.full_like(t, y), np.full_like(t, 1000.0)], axis=1)
    vel = np.tile([vx, 0.0, 0.0], (t.size, 1))
    return Track(t, pos, vel, np.ones(t.size, bool))


def _exchange_world(ya, yb, predicted_at=None):
    """a and b fly east at 50 m/s on y = ya and y = yb, planned every 5 s with zero inputs (no disturbance);
    at step ``predicted_at`` the planner used b's older plan's continuation."""
    t = np.arange(0.0, 20.01, 1.0)
    tracks = {"a": _straight(ya, 50.0, t), "b": _straight(yb, 50.0, t)}
    steps = []
    for k in range(5):
        tk = k * T
        truth = {v: np.array([tr.pos_m[int(tk), 0], tr.pos_m[int(tk), 1], 50.0, 0.0]) for v, tr in tracks.items()}
        final = k == 4
        steps.append(PlannerStep(
            k, tk, {} if final else dict(truth), {} if final else {v: _plan(v, tk, [[0.0, 0.0]]) for v in tracks},
            [] if final else [SolveStats(v, k, 0.0, "Optimal") for v in tracks], truth=truth, active=("a", "b"),
            predicted=("b",) if k == predicted_at else (), final=final))
    return WorldResult("jsbsim", tracks, steps)


def _ctx():
    return AnalysisContext(500.0, 300.0, T, LIM, {"a": 1000.0, "b": 1000.0})


def test_predicted_plans_break_the_exchange_assumption_in_the_verdict():
    held = analyse(_exchange_world(0.0, 800.0), _ctx())
    assert held.verdict.verdict == "held" and held.verdict.broken == []
    an = analyse(_exchange_world(0.0, 800.0, predicted_at=2), _ctx())
    assert an.verdict.verdict == "held_although_assumption_broke"
    (b,) = an.verdict.broken
    assert (b.assumption, b.count, b.vehicle, b.first_t_s, b.phase) == ("plans exchanged every step", 1, "b", 10.0, "in flight")
    # 100 m apart (L = 500 m): lost; with the older plan flown, an assumption broke, not the planner
    assert analyse(_exchange_world(0.0, 100.0), _ctx()).verdict.verdict == "lost_assumptions_held"
    assert analyse(_exchange_world(0.0, 100.0, predicted_at=1), _ctx()).verdict.verdict == "lost_assumption_broke"


def test_every_broken_assumption_is_named_with_its_first_occurrence():
    """A hand-built run that breaks each assumption once (or twice) at known times: the list names each,
    in order, with its count, first time, vehicle and phase (a, b in the problem from t = 0)."""
    lim = {"a": VehicleLimits(60, 2, 0.3, v_min_mps=40.0)}
    series = {"a": {"t_s": np.array([0.0, 5.0, 10.0, 15.0]), "ratio": np.array([0.5, 0.5, 2.0, 3.0]),
                    "w_inf_mps2": np.array([0.15, 0.15, 0.6, 0.9]), "speed_mps": np.array([50.0, 50.0, 35.0, 30.0]),
                    "accel_inf_mps2": np.zeros(4), "phase": ["start-up", "in flight", "in flight", "in flight"]}}
    aud = disturbance_audit(series, lim)

    def stats(k, **flags):
        return [SolveStats(v, k, 0.0, "Optimal", **flags.get(v, {})) for v in ("a", "b")]

    plans = {v: _plan(v, 0.0, [[0.0, 0.0]]) for v in ("a", "b")}
    steps = [PlannerStep(0, 0.0, {}, plans, stats(0, a={"infeasible": True}), info={"start": {"message": "boxed in"}},
                         active=("a", "b")),
             PlannerStep(1, 5.0, {}, {}, [], active=("a", "b"), skipped=True),
             PlannerStep(2, 10.0, {}, plans, stats(2, b={"candidate_feasible": False}), active=("a", "b"), stale=("a",)),
             PlannerStep(3, 15.0, {}, plans, stats(3), active=("a", "b"), predicted=("b",)),
             PlannerStep(4, 20.0, {}, {}, [], active=("a", "b"), final=True)]
    got = [(b.assumption, b.count, b.first_t_s, b.vehicle, b.phase) for b in
           broken_assumptions(WorldResult("jsbsim", {}, steps), aud, T)]
    assert got == [("a feasible start", 1, 0.0, "a", "start-up"),
                   ("disturbance bound F_w", 2, 10.0, "a", "in flight"),
                   ("speed band (below_v_min)", 2, 10.0, "a", "in flight"),
                   ("sub-problem feasibility", 1, 0.0, "a", "start-up"),
                   ("candidate feasibility", 1, 10.0, "b", "in flight"),
                   ("every planner step runs", 1, 5.0, None, None),
                   ("fresh states", 1, 10.0, "a", "in flight"),
                   ("plans exchanged every step", 1, 15.0, "b", "in flight")]
    br = broken_assumptions(WorldResult("jsbsim", {}, steps), aud, T)
    assert "boxed in" in br[0].sentence
    assert (br[1].worst_vehicle, br[1].worst_t_s, br[1].size) == ("a", 15.0, 3.0)
    assert (br[2].worst_t_s, br[2].size) == (15.0, 30.0)
    # a run whose planner never produced a plan
    never = [PlannerStep(0, 0.0, {}, {}, [], active=("a",)), PlannerStep(1, 5.0, {}, {}, [], active=("a",), final=True)]
    assert [b.assumption for b in broken_assumptions(WorldResult("jsbsim", {}, never), {}, T)] == ["the planner ran"]
    # the arrival phase: the last step before an aircraft arrived
    arrived = WorldResult("jsbsim", {}, steps, arrivals_s={"b": 15.0 + T})
    assert broken_assumptions(arrived, aud, T)[-1].phase == "at arrival"


def test_no_pair_together_is_held_and_a_broken_assumption_still_says_so():
    w = WorldResult("jsbsim", {}, [])
    br = [BrokenAssumption("fresh states", 1, 5.0, "a", "in flight", sentence="stale")]
    assert decide(w, None, 500.0, [], True).verdict == "held"
    assert decide(w, None, 500.0, br, True).verdict == "held_although_assumption_broke"
    assert decide(w, 600.0, 500.0, [], True, non_finite=["a"]).verdict == "diverged"
    lost = decide(w, 300.0, 500.0, br, False)
    assert lost.verdict == "lost_no_guarantee" and "stale" in lost.explanation


def test_audit_series_at_arrival_across_a_gap_and_in_the_wind():
    """Steps at 0, 5, 10, 20 (no record at 15), the aircraft arrives at 20: the step at 10 is not audited
    (its successor is 10 s on, not T), nor the arrival step; speed is relative to the wind."""
    A, B = double_integrator(T)
    us = [np.array([0.2, -0.1]), np.array([-0.3, 0.4])]
    ws = [np.array([0.05, 0.1]), np.array([-0.2, 0.0])]
    x = [np.array([0.0, 0.0, 50.0, 5.0])]
    for u, w in zip(us, ws):
        x.append(A @ x[-1] + B @ (u + w))
    x.append(A @ A @ x[-1])  # 10 s of drift to the arrival step
    plan = _plan("a", 0.0, us)
    steps = [PlannerStep(0, 0.0, {}, {"a": plan}, [], truth={"a": x[0]}, active=("a",)),
             PlannerStep(1, 5.0, {}, {}, [], truth={"a": x[1]}, active=("a",), predicted=("a",)),
             PlannerStep(2, 10.0, {}, {}, [], truth={"a": x[2]}, active=("a",)),
             PlannerStep(3, 20.0, {}, {}, [], truth={"a": x[3]}, active=("a",), arrived=("a",))]
    world = WorldResult("jsbsim", {}, steps, arrivals_s={"a": 10.0 + T})
    d = disturbance_series(world, T, LIM, wind_mps=(10.0, -3.0))["a"]
    assert list(d["t_s"]) == [0.0, 5.0]
    assert np.allclose(d["w_mps2"], ws, atol=1e-9)
    assert np.allclose(d["accel_inf_mps2"], [0.25, 0.5], atol=1e-9)  # ||u + w||_inf: 0.25 and 0.5
    assert abs(d["speed_mps"][0] - np.hypot(40.0, 8.0)) < 1e-9  # (50 - 10, 5 + 3)
    assert np.allclose(d["ratio"], [0.1 / 0.3, 0.2 / 0.3])
    assert d["phase"] == ["start-up", "in flight"]
    # the step at 10 s is the last before the arrival at 15 s (arrival - T): its phase says so
    steps[3] = PlannerStep(3, 15.0, {}, {}, [], truth={"a": A @ x[2]}, active=("a",), arrived=("a",))
    d = disturbance_series(WorldResult("jsbsim", {}, steps, arrivals_s={"a": 15.0}), T, LIM)["a"]
    assert list(d["t_s"]) == [0.0, 5.0, 10.0] and d["phase"][-1] == "at arrival"


def _series(speeds, w_inf, fw=0.3):
    n = len(speeds)
    return {"t_s": 5.0 * np.arange(n), "ratio": np.asarray(w_inf) / fw, "w_inf_mps2": np.asarray(w_inf, float),
            "speed_mps": np.asarray(speeds, float), "accel_inf_mps2": np.linspace(0.0, 1.0, n),
            "phase": ["in flight"] * n}


def test_audit_speed_band_edges_and_per_vehicle_figures():
    lim = {"a": VehicleLimits(60.0, 2, 0.3, v_min_mps=40.0), "b": VehicleLimits(60.0, 2, 0.2)}
    # exactly on the band's edges: not an excursion; 2e-6 beyond (tolerance 1e-6): an excursion
    on = disturbance_audit({"a": _series([40.0, 60.0, 50.0], [0.1, 0.1, 0.1])}, lim)
    assert on["speed_excursions"] == []
    out = disturbance_audit({"a": _series([40.0 * (1 - 2e-6), 50.0, 60.0 * (1 + 2e-6), 61.0], [0.1] * 4)}, lim)
    got = [(e["kind"], e["steps"], e["first_t_s"], e["worst_t_s"], e["limit_mps"]) for e in out["speed_excursions"]]
    assert got == [("below_v_min", 1, 0.0, 0.0, 40.0), ("above_v_max", 2, 10.0, 15.0, 60.0)]
    # b has no minimum speed: 0 m/s is not below it
    assert disturbance_audit({"b": _series([0.0, 10.0], [0.0, 0.0], 0.2)}, lim)["speed_excursions"] == []
    w = np.linspace(0.0, 0.3, 101)  # percentile 99 of 0 .. 0.3 in 100 steps: 0.297
    aud = disturbance_audit({"a": _series(np.full(101, 50.0), w), "b": _series(np.full(3, 50.0), [0.1, 0.3, 0.0], 0.2)}, lim)
    pa, pb = aud["per_vehicle"]["a"], aud["per_vehicle"]["b"]
    assert abs(pa["p99_w_inf_mps2"] - 0.297) < 1e-12 and pa["max_w_inf_mps2"] == 0.3 and pa["steps"] == 101
    assert pa["steps_exceeding"] == 0 and pa["max_accel_inf_mps2"] == 1.0 and pa["t_max_ratio_s"] == 500.0
    assert abs(pb["max_ratio"] - 1.5) < 1e-12 and (pb["t_max_ratio_s"], pb["steps_exceeding"]) == (5.0, 1)
    assert aud["bound"] == {"a": 0.3, "b": 0.2} and aud["steps"] == 104 and aud["steps_exceeding"] == 1
    assert aud["worst"]["vehicle"] == "b" and abs(aud["worst"]["ratio"] - 1.5) < 1e-12


def test_planner_health_counts_a_hand_built_run():
    plans = {"a": _plan("a", 0.0, [[0.0, 0.0]])}
    steps = [PlannerStep(0, 0.0, {}, plans, [SolveStats("a", 0, 0.1, "Optimal", work=7),
                                             SolveStats("b", 0, 0.2, "x", infeasible=True, work=3)]),
             PlannerStep(1, 5.0, {}, {}, [], skipped=True),
             PlannerStep(2, 10.0, {}, plans, [SolveStats("a", 2, 0.3, "x", timed_out=True, fallback=True, work=11),
                                              SolveStats("b", 2, 0.4, "x", candidate_feasible=False)],
                         stale=("a", "b"), predicted=("b",)),
             PlannerStep(3, 15.0, {}, {}, [], final=True)]
    h = planner_health(WorldResult("jsbsim", {}, steps))
    assert h == {"steps": 3, "steps_skipped": 1, "subproblems": 4, "timeouts": 1, "fallbacks": 1, "infeasible": 1,
                 "candidate_infeasible": 1, "stale_states": 2, "predicted_plans": 1, "work_total": 21, "work_max": 11}


def _still(x, active):
    n = len(active)
    return Track(np.arange(n, dtype=float), np.tile([x, 0.0, 1000.0], (n, 1)) + 0.0, np.zeros((n, 3)), np.array(active))


def test_between_sample_bound_counts_only_samples_where_both_are_in_the_problem():
    # b at rest 300 m from a, a moving: separations 300, 200, 100, 50 m at t = 0..3
    t = np.arange(4.0)
    xa = np.array([0.0, 100.0, 200.0, 250.0])
    a = Track(t, np.stack([xa, 0 * t, 1000 + 0 * t], axis=1), np.zeros((4, 3)), np.array([True, True, False, True]))
    b = _still(300.0, [True, True, True, True])
    # together on [0, 1] (one interval, straight chord: 200 m at its end) and alone at t = 3 (50 m)
    w = WorldResult("jsbsim", {"a": a, "b": b}, [])
    # the finite-difference accelerations are 0 (no velocities): only the samples matter
    assert abs(intersample_lower_bound(w)[("a", "b")] - 50.0) < 1e-9
    a.active[:] = [False, True, False, False]  # together at one sample only: its separation
    assert abs(intersample_lower_bound(w)[("a", "b")] - 200.0) < 1e-9
    a.active[:] = [True, False, False, False]
    b.active[:] = [False, True, True, True]  # never together
    assert intersample_lower_bound(w)[("a", "b")] == float("inf")


def test_one_exceedance_and_ties_name_the_first_vehicle_in_order():
    lim = {"a": VehicleLimits(60, 2, 0.3), "b": VehicleLimits(60, 2, 0.3)}
    one = disturbance_audit({"a": _series([50.0] * 3, [0.1, 0.4, 0.1])}, lim)
    assert one["bound"] == 0.3 and one["steps_exceeding"] == 1
    assert [b.assumption for b in broken_assumptions(WorldResult("x", {}, []), one, T)] == [
        "disturbance bound F_w", "the planner ran"]
    # a and b exceed first at the same step by the same ratio: the first in order is named, both times
    tie = disturbance_audit({"a": _series([50.0] * 2, [0.1, 0.6]), "b": _series([50.0] * 2, [0.1, 0.6])}, lim)
    assert tie["first_exceedance"]["vehicle"] == "a" and tie["worst"]["vehicle"] == "a"


def test_a_skipped_first_step_is_not_the_start_the_first_planner_call_is():
    stuck = [SolveStats("a", 1, 0.0, "Infeasible", infeasible=True)]
    steps = [PlannerStep(0, 0.0, {}, {}, [], active=("a",), skipped=True),
             PlannerStep(1, 5.0, {}, {"a": _plan("a", 5.0, [[0.0, 0.0]])}, stuck, active=("a",)),
             PlannerStep(2, 10.0, {}, {}, [], active=("a",), final=True)]
    br = broken_assumptions(WorldResult("x", {}, steps), {}, T)
    assert (br[0].assumption, br[0].first_t_s, br[0].vehicle) == ("a feasible start", 5.0, "a")
    # a start that was feasible is not named, though a later step had no plan
    steps[1] = PlannerStep(1, 5.0, {}, {"a": _plan("a", 5.0, [[0.0, 0.0]])}, [SolveStats("a", 1, 0.0, "Optimal")],
                           active=("a",))
    steps.insert(2, PlannerStep(2, 10.0, {}, {}, [SolveStats("a", 2, 0.0, "Infeasible", infeasible=True)], active=("a",)))
    assert "a feasible start" not in [b.assumption for b in broken_assumptions(WorldResult("x", {}, steps), {}, T)]


def test_sampled_acceleration_per_axis_by_hand():
    from harness.analysis.separation import max_sampled_accel

    t = np.array([0.0, 0.5, 0.5, 1.5])  # a repeated sample time (no interval) is not an acceleration
    vel = np.array([[10.0, 0.0, 0.0], [11.0, -2.0, 0.0], [50.0, 0.0, 0.0], [50.0, 3.0, 0.0]])
    one = Track(np.array([0.0]), np.zeros((1, 3)), np.ones((1, 3)), np.ones(1, bool))
    acc = max_sampled_accel(WorldResult("jsbsim", {"a": Track(t, np.zeros((4, 3)), vel, np.ones(4, bool)), "b": one}, []))
    # per axis |dv| / dt: (2, 4) over the first half second, (0, 3) over the last second: 4 m/s^2
    assert acc == {"a": 4.0, "b": 0.0}


def test_exact_separation_propagates_a_segment_to_where_the_other_starts():
    from harness.analysis.separation import exact_min_separation

    # rows (t0, t1, x, y, vx, vy, ax, ay, active). a holds (-0.9, 11) in two segments; b starts at the
    # origin northbound at 4 m/s, accelerating north at 1 m/s^2 in one segment over [0, 2]: its y is
    # 4 t + t^2 / 2, 10 m at t = 2, so the closest is max(0.9, 11 - 10) = 1.0 m at t = 2 s (in a's
    # second segment, from b's state propagated to t = 1).
    a = np.array([[0.0, 1.0, -0.9, 11.0, 0, 0, 0, 0, 1], [1.0, 2.0, -0.9, 11.0, 0, 0, 0, 0, 1]])
    b = np.array([[0.0, 2.0, 0.0, 0.0, 0.0, 4.0, 0.0, 1.0, 1]])
    m, tm = exact_min_separation(WorldResult("linear", {}, [], segments={"a": a, "b": b}))[("a", "b")]
    assert abs(m - 1.0) < 1e-9 and abs(tm - 2.0) < 1e-9


def test_a_step_without_the_next_truth_is_not_audited():
    A, B = double_integrator(T)
    x0 = np.array([0.0, 0.0, 50.0, 0.0])
    x1 = A @ x0
    steps = [PlannerStep(0, 0.0, {}, {"a": _plan("a", 0.0, [[0.0, 0.0]])}, [], truth={"a": x0}, active=("a",)),
             PlannerStep(1, T, {}, {}, [], truth={"b": x1}, active=("a",), final=True)]
    assert disturbance_series(WorldResult("jsbsim", {}, steps), T, LIM) == {}


def test_the_first_of_several_failed_sub_problems_is_named():
    plans = {"a": _plan("a", 0.0, [[0.0, 0.0]])}
    steps = [PlannerStep(0, 0.0, {}, plans, [SolveStats("a", 0, 0.0, "Optimal", candidate_feasible=True)], active=("a", "b")),
             PlannerStep(1, 5.0, {}, plans, [SolveStats("b", 1, 0.0, "x", infeasible=True, candidate_feasible=False)],
                         active=("a", "b")),
             PlannerStep(2, 10.0, {}, plans, [SolveStats("a", 2, 0.0, "x", infeasible=True, candidate_feasible=False)],
                         active=("a", "b"))]
    got = [(b.assumption, b.count, b.first_t_s, b.vehicle) for b in broken_assumptions(WorldResult("x", {}, steps), {}, T)]
    assert got == [("sub-problem feasibility", 2, 5.0, "b"), ("candidate feasibility", 2, 5.0, "b")]


def test_a_zero_bound_is_exceeded_by_a_disturbance_and_not_by_rounding():
    """A nominal planner (F_w = 0): the audit's ratio is infinite where there was a disturbance and zero where
    the state followed the plan to rounding (it used to be infinite on every step)."""
    import numpy as np

    from harness.analysis.audit import ZERO_BOUND_TOL_MPS2, disturbance_series
    from harness.sim.results import PlannerStep, Track, WorldResult
    from planners.contract import Plan, VehicleLimits

    T = 5.0
    plan = Plan("a", 0.0, T, np.array([[0.0, 0.0], [250.0, 0.0], [500.0, 0.0]]), np.array([[50.0, 0.0]] * 3),
                np.zeros((2, 2)))
    x = [np.array([0.0, 0.0, 50.0, 0.0]), np.array([250.0, 1e-12, 50.0, 0.0]), np.array([500.0, 5.0, 50.0, 2.0])]
    steps = [PlannerStep(k, k * T, {"a": x[k]}, {"a": plan} if k == 0 else {}, [], truth={"a": x[k]},
                         active=("a",)) for k in range(3)]
    tr = Track(np.array([0.0, 5.0, 10.0]), np.zeros((3, 3)), np.zeros((3, 3)), np.ones(3, bool))
    world = WorldResult("linear", {"a": tr}, steps)
    s = disturbance_series(world, T, {"a": VehicleLimits(60.0, 1.0, 0.0, 40.0)})["a"]
    assert s["w_inf_mps2"][0] < ZERO_BOUND_TOL_MPS2 and s["ratio"][0] == 0.0
    assert s["w_inf_mps2"][1] > 0.1 and s["ratio"][1] == np.inf
