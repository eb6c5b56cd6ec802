"""DMPC / centralized behaviour: minimum speed, the paper's goal change (IV-C), options and errors,
and the purity of planners/ (importable with jsbsim, pymavlink, rerun and harness blocked)."""
from __future__ import annotations

import dataclasses
import subprocess
import sys

import numpy as np
import pytest

from harness.sim.linear_twin import exact_min_separation, run_linear_world
from planners.contract import PlannerInput, PlannerSetup, VehicleLimits, VehicleState
from planners.dmpc.centralized import CentralizedPlanner
from planners.dmpc.decentralized import DMPCPlanner
from planners.dmpc.subproblem import SOLVED_STATUSES


def run(setup, planner, x0, goals, disturbance="random", seed=0, goal_changes=None, duration_s=40.0):
    return run_linear_world(setup, planner, x0, goals, altitudes_m={v: 50.0 for v in setup.vehicles},
                            goal_changes=goal_changes or {}, disturbance=disturbance, fraction=1.0,
                            rng=np.random.default_rng(seed), duration_s=duration_s, truth_hz=2.0)


def test_minimum_speed_respected_in_every_plan_and_at_every_step():
    names = ("a", "b")
    lim = VehicleLimits(v_max_mps=1.0, f_max_mps2=0.25, f_w_mps2=0.01, v_min_mps=0.6)
    setup = PlannerSetup(vehicles=names, limits={v: lim for v in names}, T_s=1.0, horizon=16,
                         separation_L_m=0.8, goal_tolerance_m=0.3)
    # two vehicles crossing at right angles near the same point
    x0 = {"a": np.array([-4.0, 0.0, 0.8, 0.0]), "b": np.array([0.0, -4.0, 0.0, 0.8])}
    goals = {"a": np.array([4.0, 0.5]), "b": np.array([0.5, 4.0])}
    res = run(setup, DMPCPlanner(setup), x0, goals, "worst_case", 1)
    assert all(t is not None for t in res.arrivals_s.values())
    for step in res.steps:
        for v, plan in step.plans.items():
            speeds = np.linalg.norm(plan.velocities_mps[1:], axis=1)
            assert np.all(speeds >= 0.6 - 1e-9), f"plan of {v} at step {step.k} below V_min: {speeds.min()}"
        for _v, x in step.states.items():
            assert np.linalg.norm(x[2:]) >= 0.6 - 1e-9
    assert min(m for m, _ in exact_min_separation(res, setup).values()) >= 0.8 - 1e-9
    stats = [s for step in res.steps[1:] for s in step.stats]
    assert all(s.candidate_feasible for s in stats) and not any(s.infeasible for s in stats)
    assert not any(s.fallback for s in stats) and all(s.status in SOLVED_STATUSES for s in stats)


def test_minimum_speed_is_active_on_a_turn_back():
    """A goal behind the vehicle: without V_min the quickest plan brakes through a near-stop and reverses;
    with it every plan keeps |v| >= V_min + c(j) (outside the inner polygon) and turns instead."""
    from planners.model.margins import robust_margins

    out = {}
    for vmin in (0.6, 0.0):
        lim = VehicleLimits(v_max_mps=1.0, f_max_mps2=0.25, f_w_mps2=0.01, v_min_mps=vmin)
        setup = PlannerSetup(vehicles=("a",), limits={"a": lim}, T_s=1.0, horizon=24, separation_L_m=0.8,
                             goal_tolerance_m=0.3)
        res = run(setup, DMPCPlanner(setup), {"a": np.array([0.0, 0.0, 0.8, 0.0])}, {"a": np.array([-4.0, 0.0])},
                  "worst_case", 1)
        assert res.arrivals_s["a"] is not None
        stats = [s for step in res.steps for s in step.stats]
        assert all(s.status in SOLVED_STATUSES and not s.fallback and not s.infeasible for s in stats)
        c = robust_margins(1.0, 0.01, 24).c
        for step in res.steps:
            for plan in step.plans.values():
                speeds = np.linalg.norm(plan.velocities_mps[1:], axis=1)
                need = vmin + np.array([c[min(j, len(c) - 1)] for j in range(1, len(speeds) + 1)])
                if vmin > 0:
                    assert np.all(speeds >= need - 1e-6)
        out[vmin] = min(np.linalg.norm(x[2:]) for step in res.steps for x in step.states.values())
    assert out[0.6] >= 0.6 - 1e-9
    assert out[0.0] < 0.3  # the unconstrained plan does slow right down: the constraint is what held


def _three_far_apart():
    names = ("v1", "v2", "v3")
    lim = VehicleLimits(v_max_mps=0.8, f_max_mps2=0.2, f_w_mps2=0.02)
    setup = PlannerSetup(vehicles=names, limits={v: lim for v in names}, T_s=1.0, horizon=20,
                         separation_L_m=0.6, goal_tolerance_m=0.3)
    x0 = {v: np.array([-5.0, y, 0.5, 0.0]) for v, y in zip(names, (6.0, 0.0, -6.0))}
    goals = {v: np.array([5.0, y]) for v, y in zip(names, (6.0, 0.0, -6.0))}
    return setup, x0, goals


def test_goal_change_replans_only_that_vehicle():
    """Paper IV-C: a goal moved at step 3 re-plans only that vehicle; the others keep their paths."""
    setup, x0, goals = _three_far_apart()
    base = run(setup, DMPCPlanner(setup), x0, goals, "none")
    change = {"v2": [(3.0, np.array([4.0, 2.0]))]}
    moved = run(setup, DMPCPlanner(setup), x0, goals, "none", goal_changes=change)
    for v in ("v1", "v3"):
        assert np.array_equal(base.tracks[v].pos_m, moved.tracks[v].pos_m), f"{v} changed its path"
    assert not np.allclose(base.tracks["v2"].pos_m[-1], moved.tracks["v2"].pos_m[-1])
    step3 = next(s for s in moved.steps if s.k == 3)
    assert step3.info.get("goal_changed") == ["v2"]
    st = {s.vehicle: s for s in step3.stats}
    assert st["v2"].extra.get("replan_from_scratch") and not st["v1"].extra.get("replan_from_scratch")
    assert any(e.kind == "goal_change" and e.vehicle == "v2" for e in moved.events)
    # arrival is judged on the measured state against G: at its arrival instant v2 is inside the new
    # goal's box (to the check tolerance), not merely near it
    t_arr = moved.arrivals_s["v2"]
    assert t_arr is not None
    tr = moved.tracks["v2"]
    k = int(np.argmin(np.abs(tr.t_s - t_arr)))
    assert abs(tr.t_s[k] - t_arr) < 1e-9
    assert np.max(np.abs(tr.pos_m[k, :2] - [4.0, 2.0])) <= 0.3 + 1e-6
    assert np.max(np.abs(tr.pos_m[k, :2] - goals["v2"])) > 0.3  # (and not in the old one)
    stats = [s for step in moved.steps[1:] for s in step.stats]
    assert not any(s.fallback or s.infeasible for s in stats)
    assert all(s.status in SOLVED_STATUSES for s in stats)


def test_goal_change_with_interaction_stays_safe():
    setup, x0, goals = _three_far_apart()
    x0 = {v: np.array([-5.0, y, 0.5, 0.0]) for v, y in zip(setup.vehicles, (2.0, 0.0, -2.0))}
    goals = {v: np.array([5.0, y]) for v, y in zip(setup.vehicles, (2.0, 0.0, -2.0))}
    res = run(setup, DMPCPlanner(setup), x0, goals, "random", 4, goal_changes={"v1": [(3.0, np.array([5.0, -2.5]))]})
    assert all(t is not None for t in res.arrivals_s.values())
    assert min(m for m, _ in exact_min_separation(res, setup).values()) >= 0.6 - 1e-9
    stats = [s for step in res.steps for s in step.stats]
    assert not any(s.infeasible or s.fallback for s in stats)
    assert all(s.status in SOLVED_STATUSES for s in stats)
    # the re-planned vehicle got a plan from scratch at the goal change, not its old candidate
    step3 = next(s for s in res.steps if s.k == 3)
    v1 = next(s for s in step3.stats if s.vehicle == "v1")
    assert v1.extra.get("replan_from_scratch") and not v1.fallback


@pytest.mark.parametrize("cls", [DMPCPlanner, CentralizedPlanner])
def test_unknown_option_is_a_clear_error(cls):
    setup, _, _ = _three_far_apart()
    with pytest.raises(ValueError, match=r"options\.bogus: unknown option; allowed: "):
        cls(dataclasses.replace(setup, options={"bogus": 1}))


def test_unreachable_goal_names_vehicle_distance_and_reach():
    setup, x0, goals = _three_far_apart()
    setup = dataclasses.replace(setup, horizon=5)
    pl = DMPCPlanner(setup)
    inp = PlannerInput(0.0, 0, {v: VehicleState(x0[v][:2], x0[v][2:]) for v in setup.vehicles}, goals, {},
                       setup.vehicles)
    with pytest.raises(ValueError, match=r"vehicle v1: goal is 10 m away.*reaches.*raise planner.horizon or planner.T_s"):
        pl.step(inp)


def test_sequential_and_centralized_initialisers_recorded():
    setup, x0, goals = _three_far_apart()
    inp = PlannerInput(0.0, 0, {v: VehicleState(x0[v][:2], x0[v][2:]) for v in setup.vehicles}, goals, {},
                       setup.vehicles)
    for init in ("sequential", "centralized"):
        out = DMPCPlanner(dataclasses.replace(setup, options={"init": init})).step(inp)
        assert out.info["init"] == init and set(out.plans) == set(setup.vehicles)
    out = CentralizedPlanner(setup).step(inp)
    assert out.info["init"] == "sequential"


def test_planners_import_without_simulator_link_or_recorder():
    code = (
        "import sys\n"
        "for m in ('jsbsim', 'pymavlink', 'rerun', 'harness'):\n"
        "    sys.modules[m] = None\n"
        "import planners, planners.contract, planners.dmpc.decentralized, planners.dmpc.centralized, planners.dmpc.problem\n"
        "import planners.milp.container, planners.model.margins, planners.model.linear_model, planners.dmpc.plumbing, planners.dmpc.milp_options\n"
        "import planners.dmpc.subproblem, planners.dmpc.anchored, planners.dmpc.avoidance, planners.dmpc.candidate, planners.milp.mip_start\n"
        "print('ok')\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().endswith("ok")


def test_candidate_removes_any_state_error_in_two_steps():
    """On 6-DOF the measured error e is any 4-vector, not only B w: the deadbeat correction absorbs it."""
    from planners.dmpc.candidate import candidate_from
    from planners.dmpc.problem import make_vehicle_model
    from planners.model.linear_model import simulate

    vm = make_vehicle_model("a", VehicleLimits(v_max_mps=60.0, f_max_mps2=2.0, f_w_mps2=0.3), 5.0, 10)
    rng = np.random.default_rng(2)
    us = rng.uniform(-1, 1, (8, 2))
    xs = simulate(np.array([0.0, 0.0, 50.0, 0.0]), us, 5.0)
    for _ in range(20):
        e = rng.normal(size=4) * [30.0, 30.0, 3.0, 3.0]
        c = candidate_from(vm, xs, us, 1, xs[1] + e)
        assert c.arrival == 7
        assert np.allclose(c.xs[2:], xs[3:], atol=1e-9)  # back on the old plan after two steps
        assert np.allclose(c.us[2:], us[3:])
