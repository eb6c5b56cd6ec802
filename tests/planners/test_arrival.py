"""The arrival planner: consensus, drop-outs, speed limits, the information filter, paths, metrics.

Closed-loop tests fly the point-mass driver in tests/arrival_driver.py (same limits as the planner).
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import harness.scenario.model as scenario_mod
from harness.analysis.arrival_metrics import arrival_metrics, side_by_side
from harness.sim.results import PlannerStep, Track, WorldResult
from planners.arrival import (
    AlongProfile,
    ArrivalOptions,
    ArrivalPlanner,
    Path,
    build_path,
    effective_exchange,
    lengthen,
    parse_options,
    travel_time,
    turns_long_way,
    zoh_track,
)
from planners.arrival.consensus import ConsensusAgent, DelayChannel, Message, TimedTopology, parse_topology, repair
from planners.arrival.info_filter import InformationFilter, contribution, report_covariance
from planners.contract import (
    Capabilities,
    Plan,
    PlannerInput,
    PlannerSetup,
    VehicleLimits,
    VehicleState,
    capabilities_of,
    resolve_planner,
    validate_options,
)
from tests.arrival_driver import fly, setup_from_scenario

SCEN = "scenarios/arrival4.yaml"


def _scn(path: str = SCEN, overrides: list[str] | None = None):
    return scenario_mod.load(path, overrides)


# ---------------------------------------------------------------------------------------------
# Interface and validation
# ---------------------------------------------------------------------------------------------


def test_selectable_by_name_and_scenarios_load():
    assert resolve_planner("arrival") is ArrivalPlanner
    for f in ("scenarios/arrival4.yaml", "scenarios/arrival_dropout.yaml", "scenarios/arrival_threat.yaml"):
        s = scenario_mod.load(f)
        assert s.planner.name == "arrival"
        ArrivalPlanner(setup_from_scenario(s))  # the options in the file are all accepted


def test_unknown_option_is_a_clear_error():
    setup = setup_from_scenario(_scn(), {"gian": 0.5})
    with pytest.raises(ValueError, match=r"^arrival planner: options.gian: unknown option; allowed: coordination, topology"):
        ArrivalPlanner(setup)


@pytest.mark.parametrize(
    "opts, msg",
    [
        ({"gain": 0.0}, r"options.gain: Input should be greater than 0"),
        ({"gain": 1.5}, r"options.gain: Input should be less than or equal to 1"),
        ({"topology": "star"}, r"options.topology: unknown topology 'star'; allowed: complete, ring, bidirectional_ring, line"),
        ({"topology": [["uav1", "uavX"]]}, r"options: topology edge .* unknown vehicle 'uavX'; known: uav1"),
        ({"topology_schedule": [{"t_s": 5.0, "topology": "mesh"}]}, r"options.topology_schedule.0.topology: unknown topology 'mesh'"),
        ({"topology_schedule": [{"t_s": 5.0, "topology": "ring", "when": 1}]},
         r"options.topology_schedule.0.when: unknown option; allowed: t_s, topology$"),
        ({"threats": [{"x_m": 0, "y_m": 0, "radius_m": 5.0, "z_m": 0}]},
         r"options.threats.0.z_m: unknown option; allowed: x_m, y_m, radius_m$"),
        ({"delay_s": {"uav1-uav2": 1.0}}, r"options.delay_s: delay_s key 'uav1-uav2' must be 'from->to'"),
        ({"delay_s": {"uav1->uav9": 1.0}}, r"options: delay_s key 'uav1->uav9' must be 'from->to' with known ids"),
        ({"delay_s": -0.5}, r"options.delay_s: delays must be in 0..3600 s"),
        ({"delay_s": "fast"}, r"options.delay_s: must be a number \(s\) or a mapping"),
        ({"delay_jitter_s": -1.0}, r"options.delay_jitter_s: Input should be greater than or equal to 0"),
        ({"message_loss": 1.0}, r"options.message_loss: Input should be less than 1"),
        ({"weights": {"uav1->uav2": 0.0}}, r"options.weights.uav1->uav2: Input should be greater than 0"),
        ({"speed_min_mps": 260.0}, r"vehicle uav1: empty speed band \[260, 250\] m/s"),
        ({"accel_min_mps2": 2.0}, r"options.accel_min_mps2: Input should be less than 0"),
        ({"lateral_accel_mps2": 0.0}, r"options.lateral_accel_mps2: Input should be greater than 0"),
        ({"threats": [{"x_m": 0, "y_m": 0}]}, r"options.threats.0.radius_m: Field required"),
        ({"threats": [{"x_m": 0, "y_m": 0, "radius_m": -5.0}]}, r"options.threats.0.radius_m: Input should be greater than 0"),
        ({"lengthening": "spiral"}, r"options.lengthening: Input should be 'auto', 'loiter', 'sturn' or 'none'"),
        ({"exchange": "radio"}, r"options.exchange: Input should be 'auto', 'internal' or 'link'"),
        ({"observers": "some"}, r"options.observers: Input should be 'in_neighbours', 'none' or 'all'"),
        ({"report_noise_m": 10.0, "report_noise_mps": 0.0}, r"options: report_noise_mps must be > 0 when report_noise_m > 0"),
        ({"plan_dt_s": 0.0}, r"options.plan_dt_s: Input should be greater than 0"),
    ],
)
def test_bad_options_are_rejected_in_one_line_naming_the_option(opts, msg):
    with pytest.raises(ValueError, match=msg) as exc:
        ArrivalPlanner(setup_from_scenario(_scn(), opts))
    assert "\n" not in str(exc.value)


def test_options_model_states_every_default_with_a_description():
    resolved = validate_options(ArrivalPlanner, {})
    assert resolved == ArrivalOptions().model_dump()
    assert resolved["exchange"] == "auto" and resolved["gain"] == 1.0 and resolved["topology"] == "complete"
    assert resolved["settle_tol_s"] == 2.0 and resolved["neighbour_timeout_s"] is None
    for name, f in ArrivalOptions.model_fields.items():
        assert f.description, name
    # What a scenario file holds survives the harness's validate -> resolved-scenario round trip.
    opts = _scn("scenarios/arrival_threat.yaml").planner.options
    once = validate_options(ArrivalPlanner, opts)
    assert validate_options(ArrivalPlanner, once) == once
    assert once["threats"] == [{"x_m": 9500.0, "y_m": 4000.0, "radius_m": 2000.0}] and once["threat_margin_m"] == 300.0
    # The harness's one-line message (without the vehicle ids, which only the planner knows).
    with pytest.raises(ValueError, match=r"^options.gain: Input should be greater than 0"):
        validate_options(ArrivalPlanner, {"gain": -1.0})


def test_vehicle_ids_are_checked_when_the_context_names_them():
    assert parse_options({"topology": [["a", "b"]]}, ("a", "b")).topology == [["a", "b"]]
    with pytest.raises(ValueError, match=r"unknown vehicle 'c'"):
        parse_options({"topology": [["a", "c"]]}, ("a", "b"))
    with pytest.raises(ValueError, match=r"weights key 'a->c'"):
        parse_options({"weights": {"a->c": 2.0}}, ("a", "b"))


def test_capabilities_declare_no_separation_claim_and_the_coordination_off_baseline():
    caps = capabilities_of(ArrivalPlanner)
    assert caps == Capabilities(
        claims_separation=False,
        baseline={"coordination": False},
        baseline_label="each aircraft on its own path at its own speed (coordination off)",
        exchanges_messages=True,
        arrival_metrics=True,
    )
    # The baseline overrides are valid options and do change them (so the harness flies the baseline).
    assert validate_options(ArrivalPlanner, dict(caps.baseline)) != validate_options(ArrivalPlanner, {})


@pytest.mark.parametrize(
    "exchange, link_available, expected",
    [("auto", True, "link"), ("auto", False, "internal"), ("link", True, "link"), ("link", False, "internal"),
     ("internal", True, "internal"), ("internal", False, "internal")],
)
def test_exchange_resolves_from_the_link_availability(exchange, link_available, expected):
    assert effective_exchange(exchange, link_available) == expected
    setup = replace(setup_from_scenario(_scn(), {"exchange": exchange}), link_available=link_available)
    pl = ArrivalPlanner(setup)
    out = pl.step(_first_input(_scn()))
    assert out.info["exchange"] == expected and "broadcast" not in out.info
    if expected == "link":
        assert set(out.broadcast) == set(setup.vehicles) and out.info["messages"] == []
        assert all(x == out.info["consensus_s"][v] for v, x in out.broadcast.items())
    else:
        assert out.broadcast == {} and {m[1] for m in out.info["messages"]} == set(setup.vehicles)


def _first_input(scn) -> PlannerInput:
    states = {a.id: VehicleState(np.array([a.start.x_m, a.start.y_m]), 180.0 * np.array([math.sin(math.radians(a.heading_deg)), math.cos(math.radians(a.heading_deg))])) for a in scn.aircraft}
    goals = {a.id: np.array([a.goal.x_m, a.goal.y_m]) for a in scn.aircraft}
    return PlannerInput(0.0, 0, states, goals, {}, tuple(states))


def _open_loop(setup: PlannerSetup, scn, n_steps: int, feed_back: bool) -> list:
    """Step the planner n_steps with perfect tracking (each plan flown exactly for one step). feed_back:
    hand the broadcast values back as an ideal link would (to every other vehicle, sent at the step's
    time, delivered by the next step). Returns per step (consensus values, plan positions)."""
    pl = ArrivalPlanner(setup)
    inp = _first_input(scn)
    states = dict(inp.states)
    messages: tuple = ()
    rec = []
    for k in range(n_steps):
        t = float(k) * setup.T_s
        out = pl.step(PlannerInput(t, k, states, inp.goals, {}, inp.active, messages=messages))
        rec.append((dict(out.info["consensus_s"]), {v: p.positions_m.tolist() for v, p in out.plans.items()}))
        if feed_back:
            messages = tuple((t, s, r, x) for s, x in out.broadcast.items() for r in setup.vehicles if r != s)
        for v, plan in out.plans.items():
            p, vel, _ = plan.reference(t + setup.T_s)
            states[v] = VehicleState(p, vel, t + setup.T_s)
    return rec


def test_messages_from_the_link_drive_the_consensus_like_the_internal_channel():
    # With an ideal link (every value delivered by the next step) the link mode is the internal delay
    # channel exactly: same agreed times, same plans. Without deliveries the vehicles never agree.
    scn = _scn()
    opts = {"delay_s": 0.0}
    internal = _open_loop(replace(setup_from_scenario(scn, opts), link_available=False), scn, 15, feed_back=False)
    linked = _open_loop(replace(setup_from_scenario(scn, opts), link_available=True), scn, 15, feed_back=True)
    deaf = _open_loop(replace(setup_from_scenario(scn, opts), link_available=True), scn, 15, feed_back=False)
    assert linked == internal
    assert np.ptp(list(internal[-1][0].values())) < 1.0 < np.ptp(list(internal[0][0].values()))
    assert np.ptp(list(deaf[-1][0].values())) > 10.0


# ---------------------------------------------------------------------------------------------
# Consensus core
# ---------------------------------------------------------------------------------------------


def _run_network(ins, x0, steps, delay_steps=0, gain=1.0, lo=None):
    """Agents on in-neighbour sets ``ins`` exchanging through a DelayChannel (delay in steps of 1 s)."""
    ids = list(ins)
    agents = {v: ConsensusAgent(v, float(x0[i])) for i, v in enumerate(ids)}
    ch = DelayChannel({}, float(delay_steps), 0.0, 0.0, np.random.default_rng(0))
    hist = []
    for k in range(steps):
        t = float(k)
        for m in ch.deliver(t):
            agents[m.receiver].receive(m, t)
        for v in ids:
            vals = agents[v].neighbour_values(t, ins[v], timeout_s=1e9)
            b = -math.inf if lo is None else lo[v]
            agents[v].update(vals, {}, gain, b, math.inf)
        for r in ids:
            for s in ins[r]:
                ch.send(Message(t, s, r, agents[s].xi_s - t))
        hist.append([agents[v].xi_s for v in ids])
    return np.array(hist)


def test_consensus_converges_to_the_average_on_a_fixed_directed_ring():
    ids = [f"v{i}" for i in range(6)]
    ins = parse_topology("ring", ids)
    x0 = np.array([80.0, 40.0, 100.0, 65.0, 90.0, 71.0])
    h = _run_network(ins, x0, 200)
    assert np.ptp(h[-1]) < 1e-6
    # Directed ring with unit weights (1/2 self, 1/2 neighbour) is doubly stochastic: the average stays.
    assert h[-1].mean() == pytest.approx(x0.mean(), abs=1e-6)
    assert np.ptp(h[0]) > 1.0  # it did have to converge


@pytest.mark.parametrize("delay_steps", [1, 3, 7])
def test_consensus_converges_under_delays(delay_steps):
    ids = [f"v{i}" for i in range(5)]
    ins = parse_topology("ring", ids)
    x0 = np.array([80.0, 40.0, 100.0, 65.0, 90.0])
    # Under long delays a smaller gain converges faster (gain 1 with 7 steps of delay rings slowly).
    h = _run_network(ins, x0, 1000, delay_steps=delay_steps, gain=0.5)
    assert np.ptp(h[-1]) < 1e-2 < np.ptp(x0)
    assert np.ptp(h[-1]) <= np.ptp(h[300]) <= np.ptp(h[30])  # shrinking: convergence, not a stall
    assert x0.min() <= h[-1][0] <= x0.max()


def test_uncompensated_delay_biases_the_team_late():
    """Without the time stamp (the delay compensation) each hop adds its delay: the value drifts."""
    ids = ["a", "b", "c"]
    ins = parse_topology("complete", ids)
    final = {}
    for comp in (True, False):
        agents = {v: ConsensusAgent(v, 100.0, compensate=comp) for v in ids}
        ch = DelayChannel({}, 2.0, 0.0, 0.0, np.random.default_rng(0))
        for k in range(50):
            t = float(k)
            for m in ch.deliver(t):
                agents[m.receiver].receive(m, t)
            for v in ids:
                agents[v].update(agents[v].neighbour_values(t, ins[v], 1e9), {}, 1.0, -math.inf, math.inf)
            for r in ids:
                for s in ins[r]:
                    ch.send(Message(t, s, r, agents[s].xi_s - t))
        final[comp] = agents["a"].xi_s
    assert final[True] == pytest.approx(100.0)
    assert final[False] > 120.0


def test_projection_reaches_a_point_every_vehicle_can_meet():
    ids = ["a", "b", "c", "d"]
    ins = parse_topology("line", ids)
    lo = {"a": 0.0, "b": 0.0, "c": 95.0, "d": 0.0}  # c cannot arrive before 95 s
    h = _run_network(ins, np.array([50.0, 60.0, 70.0, 80.0]), 300, lo=lo)
    # 'line' has a as root: the root never hears c, so the constraint cannot travel up to it. The
    # team splits: a keeps its own value, b follows a, c is held at its bound and d follows c.
    assert h[-1] == pytest.approx([50.0, 50.0, 95.0, 95.0], abs=1e-6)
    # On the ring every vehicle hears c through the others: the team agrees on a time c can meet.
    ins = parse_topology("ring", ids)
    h = _run_network(ins, np.array([50.0, 60.0, 70.0, 80.0]), 300, lo=lo)
    assert np.ptp(h[-1]) < 1e-3 and h[-1][2] >= 95.0 - 1e-9


def test_time_varying_graph_jointly_connected_converges():
    ids = ["a", "b", "c", "d"]
    g1 = parse_topology([["a", "b"], ["c", "d"]], ids)  # neither graph alone is connected
    g2 = parse_topology([["b", "c"], ["d", "a"]], ids)
    topo = TimedTopology(tuple((float(k), g1 if k % 2 == 0 else g2) for k in range(300)))
    agents = {v: ConsensusAgent(v, x) for v, x in zip(ids, [10.0, 50.0, 30.0, 90.0])}
    for k in range(300):
        t = float(k)
        ins = topo.in_neighbours(t, ids)
        vals = {v: {s: agents[s].xi_s for s in ins[v]} for v in ids}
        for v in ids:
            agents[v].update(vals[v], {}, 1.0, -math.inf, math.inf)
    xs = [a.xi_s for a in agents.values()]
    assert max(xs) - min(xs) < 1e-6


def test_repair_bypasses_inactive_vehicles():
    ins = parse_topology("ring", ["a", "b", "c", "d"])  # b <- a, c <- b, d <- c, a <- d
    r = repair(ins, {"a", "c", "d"})
    assert r == {"a": ("d",), "c": ("a",), "d": ("c",)}


# ---------------------------------------------------------------------------------------------
# Closed loop (point-mass driver)
# ---------------------------------------------------------------------------------------------


def test_arrival4_coordinated_spread_far_below_baseline():
    scn = _scn()
    coord = arrival_metrics(fly(scn))
    base = arrival_metrics(fly(scn, {"coordination": False}))
    assert set(coord["arrived"]) == {"uav1", "uav2", "uav3", "uav4"}
    assert coord["spread_s"] < 0.5
    assert base["spread_s"] > 30.0
    assert coord["convergence"]["converged_at_s"] is not None and coord["convergence"]["converged_at_s"] < 30.0
    assert coord["convergence"]["initial_consensus_spread_s"] > 30.0
    table = side_by_side(coord, base)
    assert "spread" in table and "uav4" in table


def test_nearest_vehicle_lengthens_its_path_and_stays_in_band():
    # A fighter's nominal +-8 m/s^2: uav2 slows within a few seconds, so an S-turn sized for the preferred speed
    # fits before its goal. With the f16's own -2 (the scenario's value) it needs 30 s to slow and only
    # v_min's tighter turns fit: it then flies at v_min, without the margin checked here.
    w = fly(_scn(), {"accel_min_mps2": -8.0, "accel_max_mps2": 8.0})
    kinds = {s.info["path_kind"]["uav2"] for s in w.steps}
    assert kinds & {"sturn", "loiter"}
    last = [s for s in w.steps if "uav2" in s.info["speed_cmd_mps"]][-1]
    lo, hi = last.info["speed_limits_mps"]["uav2"]
    # Lengthened so that it is back off the lower limit with margin: room to slow for the next change.
    assert last.info["speed_cmd_mps"]["uav2"] > lo + 0.1 * (hi - lo)


def test_consensus_under_larger_delays_and_jitter_still_arrives_together():
    # 1-2 s delays, 20 % loss, directed ring: gain 0.5 (a full gain rings for long under delays).
    # A fighter's nominal +-8 m/s^2: with the f16's -2 the team agrees only after 9 s, when uav2 (still
    # slowing from 212 m/s) no longer finds a lengthened path that fits before its goal.
    w = fly(_scn(), {"delay_s": 1.0, "delay_jitter_s": 1.0, "message_loss": 0.2, "gain": 0.5,
                     "accel_min_mps2": -8.0, "accel_max_mps2": 8.0})
    m = arrival_metrics(w)
    assert set(m["arrived"]) == {"uav1", "uav2", "uav3", "uav4"}
    assert m["spread_s"] < 1.0
    assert m["convergence"]["consensus_spread_s"][-5] < 2.0


def test_dropout_leaves_the_rest_agreed():
    w = fly(_scn("scenarios/arrival_dropout.yaml"))
    m = arrival_metrics(w)
    assert m["not_arrived"] == ["uav1"]
    assert m["spread_s"] < 0.5
    after = [s for s in w.steps if s.t_s > 30.0]
    assert after and all("uav1" not in s.info["consensus_s"] for s in after)
    assert all(np.ptp(list(s.info["consensus_s"].values())) < 0.1 for s in after)


def test_late_joiner_is_absorbed():
    scn = _scn(overrides=["aircraft.3.join_s=8.0"])
    w = fly(scn)
    m = arrival_metrics(w)
    assert set(m["arrived"]) == {"uav1", "uav2", "uav3", "uav4"}
    assert m["spread_s"] < 0.5


def test_threat_detour_keeps_out_and_arrives_together():
    scn = _scn("scenarios/arrival_threat.yaml")
    w = fly(scn)
    m = arrival_metrics(w)
    assert m["spread_s"] < 0.5
    (th,) = scn.planner.options["threats"]
    c = np.array([th["x_m"], th["y_m"]])
    for v, tr in w.tracks.items():
        d = np.linalg.norm(tr.pos_m[tr.active, :2] - c, axis=1)
        assert d.min() > th["radius_m"] * 0.98, v
    # uav4's path is longer than the straight line (the threat sits on it).
    first = w.steps[0].info["path_length_m"]["uav4"]
    assert first > np.hypot(12000.0, 7000.0) + 200.0


def _world_record(w: WorldResult) -> list:
    """Everything a run produced, as plain values: tracks, arrivals, and per step the states, the plans
    (every sample), the solve statistics (except their wall time) and the info."""
    rec: list = [w.arrivals_s]
    for v, tr in sorted(w.tracks.items()):
        rec.append((v, tr.t_s.tolist(), tr.pos_m.tolist(), tr.vel_mps.tolist(), tr.active.tolist()))
    for s in w.steps:
        plans = {v: (p.t0_s, p.dt_s, p.positions_m.tolist(), p.velocities_mps.tolist(), p.accels_mps2.tolist(),
                     p.arrival_step) for v, p in s.plans.items()}
        stats = [(st.vehicle, st.step, st.status, st.fallback, st.infeasible, st.extra) for st in s.stats]
        rec.append((s.k, s.t_s, {v: x.tolist() for v, x in s.states.items()}, plans, stats, repr(s.info)))
    return rec


@pytest.mark.slow  # ~8-10 s: in the full suite, not the fast tier
def test_same_seed_same_run():
    # Every random part at once: noisy reports (the information filter), jittered delays, lost messages.
    opts = {"report_noise_m": 30.0, "delay_jitter_s": 0.5, "message_loss": 0.1}
    a = _world_record(fly(_scn(), opts, duration_s=40.0))
    b = _world_record(fly(_scn(), opts, duration_s=40.0))
    assert len(a) > 40  # 4 tracks and about 40 planner steps
    assert a == b
    # And the record does tell runs apart: another planner seed draws other noise, other plans.
    other = _world_record(fly(_scn(overrides=["seed=8"]), opts, duration_s=40.0))
    assert other != a


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    n=st.integers(2, 4),
    data=st.data(),
)
def test_speed_commands_never_leave_their_limits(n, data):
    ids = [f"v{i}" for i in range(n)]
    vmin, vmax = 150.0, 250.0
    a_dn = data.draw(st.floats(1.5, 8.0))  # an f16 at idle (1.9) up to a fighter's nominal 8
    a_up = data.draw(st.floats(2.0, 8.0))
    setup = PlannerSetup(
        vehicles=tuple(ids),
        limits={v: VehicleLimits(v_max_mps=vmax, f_max_mps2=8.0, f_w_mps2=0.0, v_min_mps=vmin) for v in ids},
        T_s=1.0,
        horizon=20,
        separation_L_m=500.0,
        goal_tolerance_m=100.0,
        seed=data.draw(st.integers(0, 1000)),
        options={
            "topology": data.draw(st.sampled_from(["complete", "ring", "line", "bidirectional_ring"])),
            "delay_s": data.draw(st.floats(0.0, 3.0)),
            "accel_min_mps2": -a_dn,
            "accel_max_mps2": a_up,
            "lateral_accel_mps2": 20.0,
            "gain": data.draw(st.floats(0.2, 1.0)),
        },
    )
    pl = ArrivalPlanner(setup)
    coord = st.floats(-20000.0, 20000.0)
    states, goals = {}, {}
    for v in ids:
        p = np.array([data.draw(coord), data.draw(coord)])
        h = data.draw(st.floats(0.0, 2 * math.pi))
        sp = data.draw(st.floats(vmin, vmax))
        states[v] = np.concatenate([p, sp * np.array([math.cos(h), math.sin(h)])])
        goals[v] = np.array([data.draw(coord), data.draw(coord)])
    # Close the loop by flying each plan exactly for one step (perfect tracking), 12 steps.
    for k in range(12):
        inp = PlannerInput(float(k), k, {v: VehicleState(x[:2], x[2:], float(k)) for v, x in states.items()}, goals, {}, tuple(states))
        out = pl.step(inp)
        for _v, vc in out.info["speed_cmd_mps"].items():
            assert vmin - 1e-9 <= vc <= vmax + 1e-9
        for _v, plan in out.plans.items():
            sp = np.linalg.norm(plan.velocities_mps, axis=1)
            assert sp.min() >= vmin - 2.0 and sp.max() <= vmax + 2.0
            # Along-track input (the part that changes speed) inside the acceleration limits.
            e = plan.velocities_mps[:-1] / np.linalg.norm(plan.velocities_mps[:-1], axis=1)[:, None]
            a_al = np.einsum("ij,ij->i", plan.accels_mps2, e)
            assert a_al.min() >= -a_dn - 1e-6 and a_al.max() <= a_up + 1e-6
        for v in list(states):
            if v in out.arrived:
                del states[v]
                continue
            p, vel, _ = out.plans[v].reference(k + 1.0)
            states[v] = np.concatenate([p, vel])
        if not states:
            break


def _slowing_pair(**options):
    """An arrival planner for 'near' (200 m/s, 20 km from its goal) and 'far' (250 m/s, 40 km): far
    cannot arrive before ~160 s, near not after ~135 s even at v_min and may not lengthen, so near
    slows at its along-track limit (2 m/s^2) for the first 25 s. Returns (planner, states, goals)."""
    ids = ("near", "far")
    setup = PlannerSetup(
        vehicles=ids,
        limits={v: VehicleLimits(v_max_mps=250.0, f_max_mps2=8.0, f_w_mps2=0.0, v_min_mps=150.0) for v in ids},
        T_s=1.0, horizon=20, separation_L_m=500.0, goal_tolerance_m=100.0, seed=0,
        options={"topology": "complete", "lengthening": "none", "accel_min_mps2": -2.0, "accel_max_mps2": 5.0,
                 "lateral_accel_mps2": 9.0, **options},
    )
    states = {"near": (np.array([0.0, 0.0]), np.array([0.0, 200.0])),
              "far": (np.array([5000.0, 0.0]), np.array([0.0, 250.0]))}
    goals = {"near": np.array([0.0, 20000.0]), "far": np.array([5000.0, 40000.0])}
    return ArrivalPlanner(setup), states, goals


def test_a_delayed_speed_report_does_not_eat_the_deceleration():
    # Known answer: the aircraft flies each plan exactly, but the planner hears its state from a fix
    # 0.3 s old, dead-reckoned at the fix's velocity (what a link with 0.2 s each way and 5 Hz telemetry
    # gives). Planned from that speed, every step restarts the 2 m/s^2 ramp 0.6 m/s high and near slows
    # at 1.4 m/s^2 (14 m/s in the 10 s from t = 1, once it has heard far); planned from the speed its
    # plan gives for now, at 2 (20 m/s).
    pl, states, goals = _slowing_pair()
    age = 0.3
    flown: dict[str, Plan] = {}
    truth_speed = {}
    for k in range(11):
        t = float(k)
        meas = {}
        for v, (p, vel) in states.items():
            if v in flown:  # the fix: where the plan put it age ago, then straight on at that velocity
                p, vel, _ = flown[v].reference(t - age)
                p = p + vel * age
            meas[v] = VehicleState(p, vel, t)
        out = pl.step(PlannerInput(t, k, meas, goals, dict(flown), tuple(states)))
        flown = dict(out.plans)
        truth_speed[t + 1.0] = float(np.linalg.norm(flown["near"].reference(t + 1.0)[1]))
    assert truth_speed[1.0] - truth_speed[11.0] == pytest.approx(20.0, abs=0.5)


def test_an_aircraft_off_its_plan_speed_is_planned_from_its_measured_speed():
    # Known answer: 20 m/s below the speed its plan gives for now (beyond plan_speed_tol_mps = 5), the
    # aircraft is not following that plan, so the new plan starts from the measured 180 m/s; 3 m/s below
    # it (inside the tolerance), from the plan's speed; with the option off, from the measured speed.
    for tol, v_meas, v_first in ((5.0, 180.0, 180.0), (5.0, 197.0, 200.0), (None, 197.0, 197.0)):
        pl, states, goals = _slowing_pair(plan_speed_tol_mps=tol)
        st0 = {v: VehicleState(p, vel, 0.0) for v, (p, vel) in states.items()}
        first = pl.step(PlannerInput(0.0, 0, st0, goals, {}, tuple(states)))
        # The plan near flies, shifted so that it gives 200 m/s north at t = 1.
        ref = replace(first.plans["near"], t0_s=1.0,
                      velocities_mps=np.tile([0.0, 200.0], (len(first.plans["near"].velocities_mps), 1)),
                      accels_mps2=np.zeros_like(first.plans["near"].accels_mps2))
        st1 = {"near": VehicleState(np.array([0.0, 200.0]), np.array([0.0, v_meas]), 1.0),
               "far": VehicleState(np.array([5000.0, 250.0]), np.array([0.0, 250.0]), 1.0)}
        out = pl.step(PlannerInput(1.0, 1, st1, goals, {"near": ref}, tuple(states)))
        assert float(np.linalg.norm(out.plans["near"].velocities_mps[0])) == pytest.approx(v_first)


# ---------------------------------------------------------------------------------------------
# Information filter
# ---------------------------------------------------------------------------------------------


def test_information_filter_fused_beats_own_estimate():
    rng = np.random.default_rng(7)
    sig_p, sig_v = 40.0, 4.0
    R = report_covariance(sig_p, sig_v)
    own = InformationFilter.empty(1.0)
    fused = InformationFilter.empty(1.0)
    x = np.array([0.0, 0.0, 200.0, 50.0])
    e_own, e_fused = [], []
    for k in range(200):
        t = float(k)
        x = x + np.array([x[2], x[3], 0, 0]) * (1.0 if k else 0.0)
        own.predict(t)
        fused.predict(t)
        z = [x + np.array([sig_p, sig_p, sig_v, sig_v]) * rng.standard_normal(4) for _ in range(4)]
        own.fuse([contribution(z[0], R)])
        fused.fuse([contribution(zi, R) for zi in z])  # own report + three neighbours' reports
        if k > 10:
            e_own.append(np.linalg.norm(own.x[:2] - x[:2]))
            e_fused.append(np.linalg.norm(fused.x[:2] - x[:2]))
    rms_own = math.sqrt(np.mean(np.square(e_own)))
    rms_fused = math.sqrt(np.mean(np.square(e_fused)))
    assert rms_fused < 0.7 * rms_own  # four equal sources: about 1/2 in theory
    # And the information adds up: Y of the fused filter is larger in every direction.
    assert np.all(np.linalg.eigvalsh(fused.Y - own.Y) > 0)


def test_information_filter_in_the_loop_improves_on_own():
    w = fly(_scn(), {"report_noise_m": 60.0, "topology": "complete", "observers": "in_neighbours"}, duration_s=50.0)
    own = [f["own_err_m"] for s in w.steps[5:] for f in s.info["filter"].values()]
    fused = [f["fused_err_m"] for s in w.steps[5:] for f in s.info["filter"].values()]
    raw = [f["report_err_m"] for s in w.steps[5:] for f in s.info["filter"].values()]
    assert np.mean(fused) < 0.8 * np.mean(own) < np.mean(raw)


# ---------------------------------------------------------------------------------------------
# Geometry and plans
# ---------------------------------------------------------------------------------------------


def _max_curvature(path: Path) -> float:
    d = np.diff(path.pts, axis=0)
    h = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
    ds = np.linalg.norm(d, axis=1)
    return float(np.max(np.abs(np.diff(h)) / (0.5 * (ds[1:] + ds[:-1]))))


def test_paths_respect_the_turn_radius_and_lengthening_adds_what_was_asked():
    p = np.array([0.0, 0.0])
    u = np.array([math.cos(math.pi / 4), math.sin(math.pi / 4)])
    g = np.array([15000.0, 5000.0])
    base = build_path(p, u, g, 3125.0, [])
    assert 1.0 / _max_curvature(base) > 3125.0 * 0.97
    for extra, kind in ((3000.0, "sturn"), (30000.0, "loiter")):
        lp = lengthen(base, p, u, g, extra, 2000.0)
        assert lp is not None and lp.kind == kind
        assert lp.length_m - base.length_m == pytest.approx(extra, rel=0.01)
        assert 1.0 / _max_curvature(lp) > 2000.0 * 0.97
        assert np.allclose(lp.pts[-1], g)


def test_plan_is_an_exact_zoh_double_integrator_and_starts_on_the_state():
    scn = _scn()
    setup = setup_from_scenario(scn)
    pl = ArrivalPlanner(setup)
    states = {a.id: VehicleState(np.array([a.start.x_m, a.start.y_m]), 180.0 * np.array([math.sin(math.radians(a.heading_deg)), math.cos(math.radians(a.heading_deg))])) for a in scn.aircraft}
    goals = {a.id: np.array([a.goal.x_m, a.goal.y_m]) for a in scn.aircraft}
    out = pl.step(PlannerInput(0.0, 0, states, goals, {}, tuple(states)))
    for v, plan in out.plans.items():
        P, V, A, dt = plan.positions_m, plan.velocities_mps, plan.accels_mps2, plan.dt_s
        assert np.allclose(P[1:], P[:-1] + V[:-1] * dt + 0.5 * A * dt * dt)
        assert np.allclose(V[1:], V[:-1] + A * dt)
        # The plan starts on the state (no jump for the autopilot).
        assert np.allclose(P[0], states[v].position_m) and np.allclose(V[0], states[v].velocity_mps)
    assert {m[1] for m in out.info["messages"]} == set(states)  # everyone sent its ETA on the ring


def test_zoh_track_follows_a_straight_reference_exactly():
    t = np.arange(11.0)
    pr = np.column_stack([200.0 * t, np.zeros_like(t)])
    vr = np.tile([200.0, 0.0], (11, 1))
    P, V, A = zoh_track(pr[0], vr[0], pr, vr, 1.0)
    assert np.allclose(P, pr) and np.allclose(A, 0.0)


# ---------------------------------------------------------------------------------------------
# Metrics (known answers)
# ---------------------------------------------------------------------------------------------


def test_arrival_metrics_known_answer():
    t = np.arange(0.0, 20.01, 0.5)
    tracks = {}
    # a: 0 -> 1000 m east at 100 m/s; goal 1000 with G = 100 -> arrives at 9.0 s.
    # b: starts 1500 m away at 100 m/s -> arrives at 14.0 s.
    for v, x0 in (("a", 0.0), ("b", -500.0)):
        x = x0 + 100.0 * t
        tracks[v] = Track(t, np.column_stack([x, 0 * t, 0 * t + 1000]), np.column_stack([0 * t + 100, 0 * t, 0 * t]), np.ones_like(t, bool))
    steps = [
        PlannerStep(k, float(k), {}, {}, [], {
            "goals": {"a": [1000.0, 0.0], "b": [1000.0, 0.0]},
            "goal_tolerance_m": 100.0,
            "consensus_s": {"a": 10.0 + 8.0 / (k + 1), "b": 10.0},
            "predicted_arrival_s": {"a": 9.0, "b": 14.0},
            "at_speed_limit": {"a": k < 3, "b": False},
            "speed_limits_mps": {"a": [100.0, 200.0], "b": [50.0, 150.0]},
            "coordination": True,
        })
        for k in range(20)
    ]
    m = arrival_metrics(WorldResult("linear", tracks, steps), tol_s=0.5)
    assert m["arrival_s"]["a"] == pytest.approx(9.0)
    assert m["arrival_s"]["b"] == pytest.approx(14.0)
    assert m["spread_s"] == pytest.approx(5.0)
    # 8/(k+1) <= 0.5 from k = 15 on.
    assert m["convergence"]["converged_at_s"] == pytest.approx(15.0)
    assert m["time_at_speed_limit_cmd_s"]["a"] == pytest.approx(3.0)
    assert m["time_at_speed_limit_track_s"]["a"] > 0 and m["time_at_speed_limit_track_s"]["b"] == 0.0


def test_turns_long_way_only_when_the_goal_is_inside_the_turn_circle():
    p, u = np.zeros(2), np.array([0.0, 1.0])  # heading north
    goal = np.array([4500.0, 2000.0])  # ahead right, 4.9 km away
    # Right-turn circle of radius R centred at (R, 0): goal inside for R = 5 km, outside for R = 2.5 km.
    assert turns_long_way(p, u, 5000.0, goal)
    assert not turns_long_way(p, u, 2500.0, goal)
    assert not turns_long_way(p, u, 5000.0, np.array([0.0, 9000.0]))  # straight ahead
    tight, wide = build_path(p, u, goal, 2500.0, []), build_path(p, u, goal, 5000.0, [])
    assert tight.length_m < 7000.0 < 20000.0 < wide.length_m  # the long way round is a loop


def test_lengthening_waits_for_the_slow_down_and_never_turns_tighter_than_now():
    p, u, g = np.zeros(2), np.array([1.0, 0.0]), np.array([30000.0, 0.0])
    base = build_path(p, u, g, 3000.0, [])
    out = lengthen(base, p, u, g, 2000.0, 3000.0, "sturn", s_free_m=12000.0)
    assert out is not None and out.kind == "sturn"
    # The weave (points off the straight line) begins only after 12 km.
    off_line = out.pts[np.abs(out.pts[:, 1]) > 1.0]
    assert off_line[:, 0].min() >= 12000.0 - 1.0
    # Orbits begin at once, so they are never tighter than the current speed's radius R_start:
    # 31.4 km of extra length is two orbits of 2.5 km at R = 2 km, but one of 5 km at R_start = 4 km.
    extra = 2 * math.pi * 5000.0
    two = lengthen(base, p, u, g, extra, 2000.0, "loiter")
    one = lengthen(base, p, u, g, extra, 2000.0, "loiter", R_start=4000.0)
    assert two is not None and one is not None and two.kind == one.kind == "loiter"
    r_two = np.max(np.linalg.norm(two.pts[:200] - [0.0, 2500.0], axis=1))
    r_one = np.max(np.linalg.norm(one.pts[:200] - [0.0, 5000.0], axis=1))
    assert r_two == pytest.approx(2500.0, rel=1e-2) and r_one == pytest.approx(5000.0, rel=1e-2)


# ---------------------------------------------------------------------------------------------
# Speed along the path (the time model the consensus is told and the plan flies)
# ---------------------------------------------------------------------------------------------


def test_along_profile_on_a_straight_is_the_ramp_then_cruise():
    path = Path.from_points(np.array([[0.0, 0.0], [20000.0, 0.0]]))
    for v0, vc, a_up, a_dn in [(212.0, 150.0, 5.0, 2.0), (150.0, 250.0, 5.0, 2.0), (200.0, 200.0, 8.0, 8.0)]:
        prof = AlongProfile.build(path, 0.0, 10000.0, 3000.0, v0, a_up, a_dn, 7.5, 150.0)
        # 100-m grid: the ramp's end falls inside a cell, where the speed is interpolated (< 1 ms here)
        assert prof.time_to_goal(vc) == pytest.approx(travel_time(10000.0, v0, vc, a_up, a_dn), abs=1e-3)
        v, s = prof.sample(vc, np.array([0.0, 1.0, 100.0]))
        assert v[0] == pytest.approx(v0) and s[0] == 0.0
        assert v[2] == pytest.approx(vc)


def test_along_profile_slows_before_a_turn_and_speeds_up_after_it():
    # A straight of `lead` m, a 90 deg turn of radius 3125 m (150 m/s at 7.2 m/s^2), 6 km straight.
    R = 3125.0
    for lead in (6000.0, 4000.0):
        arc = np.column_stack([lead + R * np.sin(np.linspace(0, np.pi / 2, 91)), R - R * np.cos(np.linspace(0, np.pi / 2, 91))])
        path = Path.from_points(np.vstack([[0.0, 0.0], arc, [lead + R, R + 6000.0]]))
        D = path.length_m
        prof = AlongProfile.build(path, 0.0, D, 0.0, 200.0, 5.0, 2.0, 7.2, 100.0)
        v = prof.speeds(250.0)
        on_arc = (prof.s > lead + 5.0) & (prof.s < lead + R * np.pi / 2 - 5.0)
        # Slowing from 200 to 150 at 2 m/s^2 takes (200^2 - 150^2) / 4 = 4375 m.
        if lead > 4375.0:
            assert v[on_arc].max() <= 150.0 * 1.001  # slowed in time: the turn at its limit
            assert v[1] == pytest.approx(min(250.0, math.sqrt(200.0**2 + 2 * 5.0 * prof.s[1])))  # first speeds up
        else:
            # Too short to slow: it brakes at once and enters the turn as slow as it can.
            assert v[1] < 200.0
            k = int(np.argmax(on_arc))
            assert v[k] == pytest.approx(math.sqrt(200.0**2 - 2 * 2.0 * prof.s[k]), rel=1e-6)
        assert v[-1] == pytest.approx(min(250.0, math.sqrt(150.0**2 + 2 * 5.0 * 6000.0)), rel=1e-3)
        assert D / 250.0 < prof.time_to_goal(250.0) < D / 150.0


@settings(max_examples=40, deadline=None)
@given(
    gx=st.floats(-15000.0, 15000.0), gy=st.floats(-15000.0, 15000.0), heading=st.floats(0.0, 2 * math.pi),
    v0=st.floats(150.0, 250.0), vc=st.floats(150.0, 250.0), a_up=st.floats(1.0, 8.0), a_dn=st.floats(1.0, 8.0),
)
def test_along_profile_is_flyable_and_monotone(gx, gy, heading, v0, vc, a_up, a_dn):
    goal = np.array([gx, gy])
    if np.linalg.norm(goal) < 3000.0:
        return
    u = np.array([math.cos(heading), math.sin(heading)])
    path = build_path(np.zeros(2), u, goal, 4000.0, [])
    D = path.length_m
    prof = AlongProfile.build(path, 0.0, D, 2000.0, v0, a_up, a_dn, 7.2, 150.0)
    v = prof.speeds(vc)
    floor = np.sqrt(np.maximum(v0**2 - 2 * a_dn * prof.s, 0.0))
    # Never above the cruise speed or a turn's limit, unless the vehicle cannot have slowed yet.
    assert np.all(v <= max(vc, v0) + 1e-6)
    assert np.all((v <= prof.envelope + 1e-6) | (v <= floor + 1e-6))
    # Between grid points the speed changes no faster than the along-track limits allow.
    dv2 = np.diff(v**2)
    ds = np.diff(prof.s)
    assert np.all(dv2 <= 2 * a_up * ds * (1 + 1e-9) + 1e-6)
    assert np.all(dv2 >= -2 * a_dn * ds * (1 + 1e-9) - 1e-6)
    # A faster cruise never takes longer.
    assert prof.time_to_goal(min(vc + 10.0, 250.0)) <= prof.time_to_goal(vc) + 1e-9
