"""A user's own planner, brought in by import path and flown through the linear world."""
from __future__ import annotations

import numpy as np

from harness.sim.linear_twin import run_linear_world
from planners.contract import (
    Plan,
    PlannerInput,
    PlannerOutput,
    PlannerSetup,
    SolveStats,
    VehicleLimits,
    resolve_planner,
)


class StraightAtGoal:
    """Constant velocity straight at the goal (no avoidance): a minimal planner a user might write."""

    def __init__(self, setup: PlannerSetup) -> None:
        if setup.options:
            raise ValueError(f"StraightAtGoal: unknown options {sorted(setup.options)}; allowed: none")
        self.setup = setup

    def step(self, inp: PlannerInput) -> PlannerOutput:
        s = self.setup
        plans, arrived = {}, []
        for v in inp.active:
            st = inp.states[v]
            d = np.asarray(inp.goals[v]) - st.position_m
            if np.max(np.abs(d)) <= s.goal_tolerance_m:
                arrived.append(v)
                continue
            vel = s.limits[v].v_max_mps * 0.5 * d / np.linalg.norm(d)
            acc = np.clip((vel - st.velocity_mps) / s.T_s, -s.limits[v].f_max_mps2, s.limits[v].f_max_mps2)
            n = s.horizon
            accs = np.zeros((n, 2))
            accs[0] = acc
            pos, vels = [st.position_m.copy()], [st.velocity_mps.copy()]
            for j in range(n):
                pos.append(pos[-1] + vels[-1] * s.T_s + 0.5 * accs[j] * s.T_s**2)
                vels.append(vels[-1] + accs[j] * s.T_s)
            plans[v] = Plan(v, inp.t_s, s.T_s, np.array(pos), np.array(vels), accs)
        return PlannerOutput(plans, [SolveStats(v, inp.step, 0.0, "closed form") for v in plans], tuple(arrived))


def test_user_planner_by_import_path_runs_in_the_linear_world():
    cls = resolve_planner("tests.planners.test_planner_user:StraightAtGoal")
    assert cls.__name__ == "StraightAtGoal"
    names = ("u1", "u2")
    lim = VehicleLimits(v_max_mps=2.0, f_max_mps2=1.0, f_w_mps2=0.05)
    setup = PlannerSetup(vehicles=names, limits={v: lim for v in names}, T_s=1.0, horizon=5,
                         separation_L_m=1.0, goal_tolerance_m=0.5)
    x0 = {"u1": np.array([0.0, 0.0, 0.0, 0.0]), "u2": np.array([0.0, 10.0, 0.0, 0.0])}
    goals = {"u1": np.array([8.0, 0.0]), "u2": np.array([8.0, 10.0])}
    res = run_linear_world(setup, cls(setup), x0, goals, altitudes_m={"u1": 10.0, "u2": 20.0}, goal_changes={},
                           disturbance="random", fraction=1.0, rng=np.random.default_rng(0), duration_s=30.0,
                           truth_hz=5.0)
    assert res.world == "linear"
    assert all(t is not None for t in res.arrivals_s.values())
    assert np.all(res.tracks["u2"].pos_m[:, 2] == 20.0)
    # the track ends at the arrival instant: the aircraft leaves the sector
    assert res.tracks["u1"].t_s[-1] == res.arrivals_s["u1"] and res.tracks["u1"].active.all()
