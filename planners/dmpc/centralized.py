"""Centralized robust MPC: every vehicle in one MILP (the baseline, and the DMPC initialiser).

Same model, envelope, arrival and avoidance constraints as the DMPC sub-problems (planners/dmpc/problem.py),
with the centralized pair margins b_pq(j) = a_p(j) + a_q(j) and cost sum_p T_p. The candidate (every
vehicle's previous plan shifted plus its deadbeat correction) is checked, used as MIP start, bounds each
vehicle's horizon, and is the anytime fallback. Statistics: one SolveStats per step with vehicle '*'
(the problem is one solve, not one per vehicle).

The initial feasible solution both planners start from is in planners/dmpc/initialisation.py.
"""
from __future__ import annotations

import time
from typing import Any

import numpy as np

from planners.contract import Capabilities, PlannerInput, PlannerOutput, PlannerSetup, SolveStats
from planners.dmpc.avoidance import add_avoidance
from planners.dmpc.candidate import candidate_from
from planners.dmpc.plumbing import (
    MilpOptions,
    MilpPlanner,
    Other,
    check_all,
    check_reachable,
    coast,
    intake,
    online_budget,
    pair_bounds,
    plan_age,
    plan_to_traj,
    plan_tolerance,
    traj_to_plan,
)
from planners.dmpc.problem import Build, Traj, add_vehicle
from planners.milp.container import Budget
from planners.milp.mip_start import extract, start_vector


def _centralized_lb(setup: PlannerSetup, models, p: str, q: str, n: int) -> np.ndarray:
    return pair_bounds(setup, models[p], models[q], 0, n)


def check_joint(setup: PlannerSetup, models, names, trajs: dict[str, Traj], goals, tol: float,
                G_tol: float | None = None) -> list[str]:
    """Every constraint of the centralized problem checked numerically on a joint solution."""
    out = []
    G_tol = setup.goal_tolerance_m if G_tol is None else G_tol
    for i, p in enumerate(names):
        others = []
        for q in names[i + 1:]:
            n = max(trajs[p].arrival, trajs[q].arrival)
            others.append(Other(q, trajs[q].xs[:, :2], trajs[q].arrival, _centralized_lb(setup, models, p, q, n + 1)))
        out += [f"{p}: {m}" for m in check_all(models[p], trajs[p], goals[p], G_tol, others, tol)]
    return out


def solve_centralized(setup: PlannerSetup, opts: MilpOptions, models, names: list[str], x: dict, goals: dict,
                      cands: dict[str, Traj] | None, step: int, tol: float, budget: Budget,
                      mip_rel_gap: float) -> tuple[dict[str, Traj] | None, SolveStats]:
    """One MILP over all vehicles in ``names`` within ``budget``; returns (trajectories or None, stats)."""
    t0 = time.perf_counter()
    G_tol = plan_tolerance(setup, opts)
    bd = Build(tol=tol)
    vvs = {}
    for p in names:
        H = cands[p].arrival if cands else models[p].N
        vv = add_vehicle(bd, models[p], x[p], goals[p], G_tol, H, input_weight=opts.input_weight)
        if vv is None:
            st = SolveStats(vehicle="*", step=step, time_s=time.perf_counter() - t0, status="unreachable",
                            extra={"reason": bd.infeasible_reason})
            return None, st
        vvs[p] = vv
    for i, p in enumerate(names):
        for q in names[i + 1:]:
            n = max(vvs[p].H, vvs[q].H)
            add_avoidance(bd, vvs[p], _centralized_lb(setup, models, p, q, n), vq=vvs[q])
    start = start_vector(bd, [cands[p] for p in names]) if (cands and opts.mip_start) else None
    if budget.time_limit_s is not None:
        budget = budget.with_time(max(budget.time_limit_s - (time.perf_counter() - t0), 1e-3))
    res = bd.milp.solve(budget, mip_rel_gap, start=start, seed=setup.seed, mip_abs_gap=opts.mip_abs_gap,
                        highs_options=opts.highs_options)
    extra: dict[str, Any] = dict(n_binaries=int(sum(bd.milp.integer)), n_bin_avoid=bd.n_bin_avoid,
                                 n_rows=bd.milp.n_rows, n_cols=bd.milp.n_cols, start_accepted=res.start_accepted,
                                 objective=res.objective, timed_out=res.timed_out, vehicles=list(names))
    trajs = None
    if res.x is not None:
        trajs = dict(zip(names, extract(bd, res.x)))
        viol = check_joint(setup, models, names, trajs, goals, tol, G_tol)
        if viol:
            extra["solution_violations"] = viol[:3]
            trajs = None
    st = SolveStats(vehicle="*", step=step, time_s=time.perf_counter() - t0, status=res.status,
                    mip_gap=res.mip_gap, timed_out=res.timed_out, work=res.work, extra=extra)
    return trajs, st


class CentralizedPlanner(MilpPlanner):
    """All vehicles in one MILP per step. ``CentralizedPlanner(setup).step(inp) -> PlannerOutput``."""

    name = "centralized"
    # the claim the harness's verdict holds the planner to: ||r_p - r_q||_inf >= L between every pair
    capabilities = Capabilities(claims_separation=True, separation_metric="horizontal_inf")

    def step(self, inp: PlannerInput) -> PlannerOutput:
        t0 = time.perf_counter()
        setup = self.setup
        T = setup.T_s
        G_tol = setup.goal_tolerance_m
        got = intake("centralized", inp, self.order, self._arrived, self._goals, self.models, G_tol, self.tol)
        active, x, goals, arrived, changed, info = got.active, got.x, got.goals, got.arrived, got.changed, got.info
        old_goals = dict(self._goals)
        for v in active:
            self._goals[v] = goals[v].copy()
        if not self._plans:
            for v in active:
                check_reachable(self.models[v], x[v], goals[v], G_tol)
            from planners.dmpc.initialisation import initial_solution

            plans, stats, method = initial_solution(self, inp, active, x, goals)
            self.init_method = method
            self._plans = dict(plans)
            info.update(init=method, step_time_s=time.perf_counter() - t0)
            return PlannerOutput(plans=dict(plans), stats=stats, arrived=arrived, info=info)
        if not active:
            self._plans = {}
            return PlannerOutput(plans={}, stats=[], arrived=arrived, info=info)
        # candidates of everyone (old goal for a vehicle whose goal changed: only as the fallback)
        cands: dict[str, Traj] = {}
        for v in active:
            prev = self._plans.get(v)
            c = None
            if prev is not None:
                shift = plan_age(prev, inp.t_s, T)
                pt = plan_to_traj(prev)
                if 0 <= shift <= pt.arrival:
                    c = candidate_from(self.models[v], pt.xs, pt.us, shift, x[v])
            cands[v] = c if c is not None else coast(x[v], self.models[v].N, T)
        cand_goals = {v: old_goals.get(v, goals[v]) for v in active}
        viol = check_joint(setup, self.models, active, cands, cand_goals, self.tol, plan_tolerance(setup, self.opts))
        cand_ok = not viol and not changed and all(self._plans.get(v) is not None for v in active)
        trajs, st = solve_centralized(setup, self.opts, self.models, active, x, goals,
                                      cands if cand_ok else None, inp.step, self.tol,
                                      online_budget(setup, self.opts), setup.mip_rel_gap)
        st.candidate_feasible = not viol
        if viol:
            st.extra["candidate_violations"] = viol[:3]
        if trajs is None:
            trajs = cands
            st.fallback = True
            st.mip_gap = float("nan")
            st.infeasible = bool(viol)
        plans = {v: traj_to_plan(v, trajs[v], inp.t_s, T) for v in active}
        self._plans = dict(plans)
        info["step_time_s"] = time.perf_counter() - t0
        info["solve_time_s"] = st.time_s
        return PlannerOutput(plans=plans, stats=[st], arrived=arrived, info=info)
