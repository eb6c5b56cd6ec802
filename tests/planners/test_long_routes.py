"""DMPC along routes beyond the horizon's reach (planners/dmpc/routes/route_planner.py) in the linear twin: the theorem's
world. Random crossings with random and worst-case disturbances inside the bound keep separation with
every candidate feasible and no infeasible sub-problem; the plans follow their routes (little extra path);
runs whose goals are all in reach never take the route path; tools/gen_crossings.py is seeded."""
from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from harness.sim.linear_twin import exact_min_separation, run_linear_world
from planners.contract import PlannerInput, PlannerSetup, VehicleLimits, VehicleState
from planners.dmpc.decentralized import DMPCPlanner

ROOT = Path(__file__).resolve().parents[2]
# A small fixed-wing vehicle (the paper's units): the horizon of 12 steps of 1 s reaches ~12 m, the goals
# are 30-45 m away.
LIM = VehicleLimits(v_max_mps=1.0, f_max_mps2=0.25, f_w_mps2=0.01, v_min_mps=0.6)
L, G = 0.8, 0.3


def _setup(names, horizon=12):
    return PlannerSetup(vehicles=tuple(names), limits={v: LIM for v in names}, T_s=1.0, horizon=horizon,
                        separation_L_m=L, goal_tolerance_m=G)


def _fly(setup, x0, goals, disturbance, seed, duration_s=90.0, routes=None):
    planner = DMPCPlanner(setup)
    if routes:
        # (run_linear_world flies direct routes; a route of several legs goes through the loop's Timeline)
        from harness.sim.loop import Timeline, run_world
        from harness.worlds.linear_world import LinearWorld

        world = LinearWorld(x0, {v: 50.0 for v in setup.vehicles}, setup.limits, disturbance, 1.0,
                            np.random.default_rng(seed), 2.0, 1)
        tl = Timeline(ids=tuple(setup.vehicles), plan_ticks=2, end_tick=int(duration_s * 2), goals=goals,
                      routes=routes)
        return run_world(world, planner, tl), planner
    res = run_linear_world(setup, planner, x0, goals, altitudes_m={v: 50.0 for v in setup.vehicles},
                           disturbance=disturbance, fraction=1.0, rng=np.random.default_rng(seed),
                           duration_s=duration_s, truth_hz=2.0)
    return res, planner


def _health(res):
    stats = [s for step in res.steps for s in step.stats]
    return {"infeasible": sum(s.infeasible for s in stats), "fallback": sum(s.fallback for s in stats),
            "candidate_infeasible": sum(s.candidate_feasible is False for s in stats),
            "route": sum("route_lanes" in s.extra for s in stats), "n": len(stats)}


def _extra_path_pct(res, x0):
    out = []
    for _v, tr in res.tracks.items():
        p = tr.pos_m[tr.active, :2]
        flown = float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)))
        route = float(np.linalg.norm(p[-1] - p[0]))
        out.append(100.0 * (flown - route) / route)
    return out


crossing = st.fixed_dictionaries({
    "n": st.integers(2, 3),
    "base": st.floats(0.0, 2 * math.pi),
    "spread": st.floats(0.5, 1.5),
    "lengths": st.lists(st.floats(30.0, 45.0), min_size=3, max_size=3),
    "offsets": st.lists(st.floats(-2.0, 2.0), min_size=3, max_size=3),
    "speed": st.floats(0.65, 0.85),
    "disturbance": st.sampled_from(["random", "worst_case"]),
    "seed": st.integers(0, 2**16),
})


def _instance(c):
    """Routes through a small central area on bearings ``spread`` radians apart, the crossing point half
    way along each (so the aircraft meet there at about the same time)."""
    names = [f"v{i}" for i in range(c["n"])]
    x0, goals = {}, {}
    for i, v in enumerate(names):
        brg = c["base"] + i * c["spread"] * 2 * math.pi / (c["n"] + 1)
        d = np.array([math.sin(brg), math.cos(brg)])
        centre = c["offsets"][i] * np.array([-d[1], d[0]])
        half = c["lengths"][i] / 2
        x0[v] = np.concatenate([centre - half * d, c["speed"] * d])
        goals[v] = centre + half * d
    return names, x0, goals


# Crossings hypothesis found once (each broke an earlier version: an initial solution that let a vehicle
# start on a lane whose ordering was impossible; reciprocal lines a metre apart on the side that keeping
# right does not clear, so neither aircraft could pass alone), kept as explicit examples.
@pytest.mark.slow
@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@example(c={"n": 3, "base": 1.0, "spread": 1.0, "lengths": [30.0, 30.0, 30.0], "offsets": [0.0, 0.0, 0.0],
            "speed": 0.75, "disturbance": "random", "seed": 0})
@example(c={"n": 3, "base": 1.0, "spread": 1.0, "lengths": [30.0, 30.0, 30.0], "offsets": [0.0, 0.0, 1.0],
            "speed": 0.75, "disturbance": "random", "seed": 0})
@example(c={"n": 2, "base": 1.0, "spread": 1.5, "lengths": [30.0, 30.0, 30.0], "offsets": [0.0, 0.0, 0.0],
            "speed": 0.75, "disturbance": "worst_case", "seed": 0})
@given(crossing)
def test_random_crossings_beyond_reach_are_held_with_every_candidate_feasible(c):
    names, x0, goals = _instance(c)
    gaps = [np.max(np.abs(x0[a][:2] - x0[b][:2])) for i, a in enumerate(names) for b in names[i + 1:]]
    if min(gaps) < 3 * L:
        return  # (the starts themselves too close: no instance of the protocol)
    setup = _setup(names)
    res, _ = _fly(setup, x0, goals, c["disturbance"], c["seed"])
    h = _health(res)
    assert h["route"] > 0  # the goals were beyond reach: the route formulation flew them
    assert h["infeasible"] == 0 and h["candidate_infeasible"] == 0 and h["fallback"] == 0, h
    assert all(t is not None for t in res.arrivals_s.values()), res.arrivals_s
    sep = exact_min_separation(res, setup)
    assert min(m for m, _ in sep.values()) >= L - 1e-9
    assert max(_extra_path_pct(res, x0)) < 5.0  # crossing at the same time: some detour, never a loop


@pytest.mark.slow
def test_worst_case_reciprocal_routes_keep_right_and_pass():
    """Head-on on one line: no ordering exists (one would pass through the other); the plans take the
    offset lanes to the right and pass, with every candidate feasible under the worst-case disturbance."""
    names = ["a", "b"]
    x0 = {"a": np.array([-20.0, 0.0, 0.8, 0.0]), "b": np.array([20.0, 0.0, -0.8, 0.0])}
    goals = {"a": np.array([20.0, 0.0]), "b": np.array([-20.0, 0.0])}
    setup = _setup(names)
    res, _ = _fly(setup, x0, goals, "worst_case", 1)
    h = _health(res)
    assert h["infeasible"] == h["candidate_infeasible"] == h["fallback"] == 0, h
    assert all(t is not None for t in res.arrivals_s.values())
    assert min(m for m, _ in exact_min_separation(res, setup).values()) >= L - 1e-9
    terminals = {s.extra.get("terminal") for step in res.steps for s in step.stats}
    assert any(t and "+" in t for t in terminals), terminals  # an offset lane was flown


@pytest.mark.slow
def test_long_route_is_flown_straight_and_fast():
    """One aircraft, a goal ten horizons away: the plans end on the lane at the speed bound, so the flight
    is straight (no extra path to speak of) and no slower than the lane's top speed allows."""
    setup = _setup(["a"])
    x0 = {"a": np.array([0.0, 0.0, 0.0, 0.8])}
    goals = {"a": np.array([0.0, 120.0])}
    res, _ = _fly(setup, x0, goals, "random", 2, duration_s=200.0)
    h = _health(res)
    assert h["infeasible"] == h["candidate_infeasible"] == 0
    t_arr = res.arrivals_s["a"]
    assert t_arr is not None
    assert _extra_path_pct(res, x0)[0] < 0.05
    v_lane = 1.0 * math.cos(math.pi / 8) - 2 * math.sqrt(2) * 1.0 * 0.01  # the face of the speed polygon
    assert t_arr <= (120.0 - G) / v_lane + 5.0
    solved = [s.extra.get("solved_by") for step in res.steps[1:] for s in step.stats]
    assert solved.count("progress bound") > len(solved) / 2  # cruise needs no model


@pytest.mark.slow
def test_route_of_several_legs_turns_at_its_waypoints():
    setup = _setup(["a"])
    x0 = {"a": np.array([0.0, 0.0, 0.0, 0.8])}
    wps = np.array([[0.0, 30.0], [30.0, 30.0], [30.0, 60.0]])
    res, _ = _fly(setup, x0, {"a": wps[-1]}, "random", 3, duration_s=200.0, routes={"a": wps})
    assert res.arrivals_s["a"] is not None
    p = res.tracks["a"].pos_m[:, :2]
    radius = 1.0 ** 2 / (LIM.f_max_mps2 - 3 * math.sqrt(2) * LIM.f_w_mps2)  # the tightest turn at the top speed
    for w in wps[:-1]:
        # the corner is cut (a time-optimal plan turns early), never skipped
        assert np.min(np.linalg.norm(p - w, axis=1)) < 2 * radius
    legs = {s.extra.get("terminal") for step in res.steps for s in step.stats}
    assert {"lane 0", "lane 1", "lane 2"} <= legs


def test_goals_in_reach_never_take_the_route_path():
    """Today's behaviour for goals within reach: the DMPC step never enters planners/dmpc/routes/route_planner.py."""
    names = ("v1", "v2")
    setup = _setup(names, horizon=24)
    x0 = {"v1": np.array([-5.0, 1.0, 0.5, 0.0]), "v2": np.array([-5.0, -1.0, 0.5, 0.0])}
    goals = {"v1": np.array([5.0, -1.0]), "v2": np.array([5.0, 1.0])}
    pl = DMPCPlanner(setup)
    inp = PlannerInput(0.0, 0, {v: VehicleState(x0[v][:2], x0[v][2:]) for v in names}, goals, {}, names)
    out = pl.step(inp)
    assert pl._route is None and "init_rounds" not in out.info
    assert not any("route_lanes" in s.extra for s in out.stats)
    far = dict(goals, v1=np.array([60.0, -1.0]))
    pl2 = DMPCPlanner(setup)
    out2 = pl2.step(PlannerInput(0.0, 0, inp.states, far, {}, names))
    assert pl2._route is not None and all("route_lanes" in s.extra for s in out2.stats)
    assert out2.plans["v1"].arrival_step is None and out2.plans["v2"].arrival_step is not None


def test_gen_crossings_is_seeded_and_within_its_ranges(tmp_path):
    def gen(seed, out):
        p = subprocess.run([sys.executable, str(ROOT / "tools" / "gen_crossings.py"), "--aircraft", "5-20",
                            "--seed", str(seed), "--out", str(out)], capture_output=True, text=True, cwd=tmp_path)
        assert p.returncode == 0, p.stderr
        return out.read_text()

    a, b, c = gen(4, tmp_path / "a.yaml"), gen(4, tmp_path / "b.yaml"), gen(5, tmp_path / "c.yaml")
    assert a == b and a != c
    doc = yaml.safe_load(a)
    assert 5 <= len(doc["aircraft"]) <= 20
    starts = np.array([[x["start"]["x_m"], x["start"]["y_m"]] for x in doc["aircraft"]])
    for x, s in zip(doc["aircraft"], starts):
        pts = np.vstack([s, [[w["x_m"], w["y_m"]] for w in x["route"]]])
        length = float(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1)))
        assert 20_000.0 - 1.0 <= length <= 200_000.0 + 1.0
    gaps = [np.max(np.abs(starts[i] - starts[j])) for i in range(len(starts)) for j in range(i + 1, len(starts))]
    assert min(gaps) >= 3 * doc["planner"]["separation_L_m"]
    from harness.scenario.model import load

    scn = load(tmp_path / "a.yaml")
    assert all(len(x.route) == 1 and (x.goal.x_m, x.goal.y_m) == (x.route[-1].x_m, x.route[-1].y_m)
               for x in scn.aircraft)


@pytest.mark.slow
def test_goal_moved_far_in_flight_replans_that_vehicle_along_its_new_route():
    """A goal moved beyond reach mid-flight: the vehicle re-plans from scratch on the direct route to the
    new goal (keeping its old candidate until it has a plan), the other keeps its plans, both arrive."""
    names = ["a", "b"]
    setup = _setup(names)
    x0 = {"a": np.array([0.0, 0.0, 0.0, 0.8]), "b": np.array([10.0, 0.0, 0.0, 0.8])}
    goals = {"a": np.array([0.0, 60.0]), "b": np.array([10.0, 60.0])}
    planner = DMPCPlanner(setup)
    res = run_linear_world(setup, planner, x0, goals, altitudes_m={v: 50.0 for v in names},
                           goal_changes={"a": [(5.0, np.array([-30.0, 60.0]))]}, disturbance="random",
                           rng=np.random.default_rng(5), duration_s=150.0, truth_hz=2.0)
    h = _health(res)
    assert h["infeasible"] == h["candidate_infeasible"] == 0, h
    assert all(t is not None for t in res.arrivals_s.values())
    tr = res.tracks["a"]
    k = int(np.argmin(np.abs(tr.t_s - res.arrivals_s["a"])))
    assert np.max(np.abs(tr.pos_m[k, :2] - [-30.0, 60.0])) <= G + 1e-6
    step5 = next(s for s in res.steps if s.k == 5)
    st = {s.vehicle: s for s in step5.stats}
    assert st["a"].extra.get("replan_from_scratch") and not st["b"].extra.get("replan_from_scratch")
    assert min(m for m, _ in exact_min_separation(res, setup).values()) >= L - 1e-9
