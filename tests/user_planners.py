"""A user-supplied planner, as a harness user would bring one: flies straight at the goal, no avoidance.

Used by the tests to show that a planner outside planners/ plugs in by import path
(``planner: {name: "tests.user_planners:GoStraight"}``) and that the harness reports what it does.
"""
from __future__ import annotations

import numpy as np

from planners.contract import Plan, PlannerInput, PlannerOutput, PlannerSetup, SolveStats


class GoStraight:
    """Constant speed towards the goal, turning with a first-order heading change (no avoidance)."""

    def __init__(self, setup: PlannerSetup) -> None:
        unknown = set(setup.options) - {"init"}
        if unknown:
            raise ValueError(f"GoStraight: unknown options {sorted(unknown)}; allowed: none")
        self.setup = setup

    def step(self, inp: PlannerInput) -> PlannerOutput:
        s = self.setup
        plans, stats, arrived = {}, [], []
        for vid in inp.active:
            st = inp.states[vid]
            to_goal = inp.goals[vid] - st.position_m
            if np.max(np.abs(to_goal)) <= s.goal_tolerance_m:
                arrived.append(vid)
            speed = max(float(np.hypot(*st.velocity_mps)), s.limits[vid].v_min_mps, 1.0)
            v_goal = speed * to_goal / max(np.linalg.norm(to_goal), 1e-9)
            # one step to turn onto the goal line, with |u| limited by F per axis
            u0 = np.clip((v_goal - st.velocity_mps) / s.T_s, -s.limits[vid].f_max_mps2, s.limits[vid].f_max_mps2)
            acc = np.zeros((s.horizon, 2))
            acc[0] = u0
            pos = [st.position_m.copy()]
            vel = [st.velocity_mps.copy()]
            for j in range(s.horizon):
                pos.append(pos[-1] + vel[-1] * s.T_s + 0.5 * acc[j] * s.T_s**2)
                vel.append(vel[-1] + acc[j] * s.T_s)
            plans[vid] = Plan(vid, inp.t_s, s.T_s, np.array(pos), np.array(vel), acc)
            stats.append(SolveStats(vid, inp.step, 0.0, "closed form"))
        return PlannerOutput(plans, stats, tuple(arrived))
