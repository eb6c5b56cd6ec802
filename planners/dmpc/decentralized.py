"""Robust decentralized MPC (Richards & How, Algorithm 1) on the ZOH double integrator.

Each planner step, in the configured order p = 1..P, vehicle p solves its own MILP (planners/dmpc/problem.py)
against the *newest* plans of the vehicles before it (made this step, margin b_pq = a_p + a_q) and the
*previous* plans of those after it (one step old, b_pq(j) = a_p(j) + a_q(j+1)). Before solving, the
candidate solution is built explicitly: p's previous plan shifted one step, plus the deadbeat correction
K L_K^j e of the measured error e = x_meas - x_pred. It is checked against every constraint; when the
disturbance stayed inside its bound it is feasible (that is the theorem), and it is then the MIP start,
the sub-problem's horizon (arrival can only get earlier) and the anytime fallback on a time-out. With a
feasible candidate the sub-problem is settled cheapest first (planners/dmpc/anchored.py): an arrival bound
from the vehicle's own dynamics, LPs that keep the candidate's avoidance faces, the LP relaxation, and a
MILP only when those leave steps to gain (options.strategy 'full': the whole MILP every step).

Step 0 (no plans yet) finds an initial feasible solution: the ``init`` option ('sequential' by default,
or 'centralized'), or plans handed in through ``options['initial_plans']``; PlannerOutput.info['init']
says which was used.

Arrival: a vehicle whose measured position is inside its goal box (||r - g||_inf <= G) leaves the problem;
it is returned in PlannerOutput.arrived and gets no plan from then on. Goal change: a vehicle whose goal in
PlannerInput.goals differs from the one it planned for re-plans from scratch (full horizon, no MIP start);
the others keep their plans and carry on as usual. If its new problem has no solution yet it keeps flying
its old candidate and tries again next step.

Options: planners/dmpc/milp_options.py:MilpOptions (DMPCPlanner.Options; unknown keys raise ValueError).
"""
from __future__ import annotations

import time

import numpy as np

from planners.contract import Capabilities, Plan, PlannerInput, PlannerOutput, PlannerSetup
from planners.dmpc.candidate import candidate_from
from planners.dmpc.plumbing import (
    MilpPlanner,
    Other,
    check_all,
    check_reachable,
    intake,
    pair_bounds,
    plan_age,
    plan_grid,
    plan_remaining,
    plan_to_traj,
    plan_tolerance,
    traj_to_plan,
)
from planners.dmpc.routes.route_planner import flies_routes, route_step, start_on_routes, wants_routes
from planners.dmpc.start_diagnosis import start_info
from planners.dmpc.subproblem import solve_single


class DMPCPlanner(MilpPlanner):
    """Robust DMPC. ``DMPCPlanner(setup).step(inp) -> PlannerOutput`` every T_s seconds."""

    name = "dmpc"
    # the claim the harness's verdict holds the planner to: ||r_p - r_q||_inf >= L between every pair
    capabilities = Capabilities(claims_separation=True, separation_metric="horizontal_inf")

    def __init__(self, setup: PlannerSetup) -> None:
        super().__init__(setup)
        self._replan: set[str] = set()
        self._plan_goals: dict[str, np.ndarray] = {}  # the goal each stored plan was made for
        self._route = None  # routes and legs, once some goal is beyond the horizon's reach (planners/dmpc/routes/route_planner.py)

    # ------------------------------------------------------------------ helpers
    def _others(self, p: str, t: float, new: dict[str, Plan], heard: dict[str, Plan], active: list[str]) -> list[Other]:
        T = self.setup.T_s
        vp = self.models[p]
        out = []
        for q in active:
            if q == p:
                continue
            plan = new.get(q) or heard.get(q)
            if plan is None:
                continue
            age = max(plan_age(plan, t, T), 0)
            T_q = max(plan_remaining(plan, t, T), 1)
            rq = plan_grid(plan, t, T, T_q)
            vq = self.models[q]
            Lb = pair_bounds(self.setup, vp, vq, age, self.setup.horizon + 1)
            out.append(Other(name=q, rq=rq, T_q=T_q, Lb=Lb))
        return out

    def _heard(self, inp: PlannerInput) -> dict[str, Plan]:
        """Other vehicles' latest plans: what the link delivered, else what this planner made."""
        heard = dict(self._plans)
        for q, pl in (inp.plans or {}).items():
            if q in heard and pl.t0_s < heard[q].t0_s - 1e-9:
                continue  # the planner's own copy is newer
            if pl.t0_s <= inp.t_s + 1e-9:
                heard[q] = pl
        return heard

    # ------------------------------------------------------------------ step
    def step(self, inp: PlannerInput) -> PlannerOutput:
        if wants_routes(self, inp):
            return route_step(self, inp)  # goals beyond the horizon's reach, or routes of several legs
        t0 = time.perf_counter()
        setup = self.setup
        T = setup.T_s
        G_tol = setup.goal_tolerance_m  # arrival is judged against G
        G_plan = plan_tolerance(setup, self.opts)  # plans aim for the (possibly smaller) box
        got = intake("dmpc", inp, self.order, self._arrived, self._goals, self.models, G_tol, self.tol)
        active, x, goals, arrived, changed, info = got.active, got.x, got.goals, got.arrived, got.changed, got.info
        self._replan.update(changed)
        for v in active:
            self._goals[v] = goals[v].copy()

        if not self._plans:
            for v in active:
                check_reachable(self.models[v], x[v], goals[v], G_tol)
            from planners.dmpc.initialisation import initial_solution

            # a fixed-wing vehicle that finds no plan arriving inside the horizon may instead end on its
            # final leg (the route formulation's safe terminal set): tried before any softened plan
            can_hold = any(flies_routes(self.models[v]) for v in active)
            plans, stats, method = initial_solution(self, inp, active, x, goals, soften=not can_hold)
            if plans is None:
                out = start_on_routes(self, inp)
                out.stats[:0] = stats
                out.arrived = tuple(arrived) + tuple(v for v in out.arrived if v not in arrived)
                return out
            self.init_method = method
            self._plans = dict(plans)
            self._plan_goals = {v: goals[v].copy() for v in plans}
            diag = start_info(self, stats, active, x, goals)
            if diag is not None:
                info["start"] = diag
            info.update(init=method, step_time_s=time.perf_counter() - t0)
            return PlannerOutput(plans=dict(plans), stats=stats, arrived=arrived, info=info)

        heard = self._heard(inp)
        new: dict[str, Plan] = {}
        stats = []
        for p in active:
            vm = self.models[p]
            others = self._others(p, inp.t_s, new, heard, active)
            prev = self._plans.get(p)
            cand = None
            if prev is not None:
                shift = plan_age(prev, inp.t_s, T)
                pt = plan_to_traj(prev)
                if 0 <= shift <= pt.arrival:
                    cand = candidate_from(vm, pt.xs, pt.us, shift, x[p])
            scratch = p in self._replan
            cand_viol = check_all(vm, cand, goals[p] if not scratch else self._plan_goal(p), G_plan, others,
                                  self.tol) if cand is not None else None
            cand_ok = cand is not None and not cand_viol
            if scratch:
                tr, st = solve_single(vm, x[p], goals[p], G_plan, others, None, False, setup, self.opts,
                                      inp.step, self.tol, fallback=cand, fallback_ok=cand_ok)
                st.candidate_feasible = cand_ok if cand is not None else None
                st.extra["replan_from_scratch"] = True
                if not st.fallback and not st.infeasible:
                    self._replan.discard(p)
                    self._plan_goals[p] = goals[p].copy()
                else:
                    # kept flying towards the old goal: that is not an infeasibility of the theorem
                    st.infeasible = not cand_ok
            else:
                tr, st = solve_single(vm, x[p], goals[p], G_plan, others, cand, cand_ok, setup, self.opts,
                                      inp.step, self.tol)
                self._plan_goals[p] = goals[p].copy()
            if cand_viol:
                st.extra["candidate_violations"] = cand_viol[:3]
            new[p] = traj_to_plan(p, tr, inp.t_s, T)
            stats.append(st)
        self._plans = dict(new)
        info["step_time_s"] = time.perf_counter() - t0
        info["solve_time_s"] = float(sum(s.time_s for s in stats))
        return PlannerOutput(plans=new, stats=stats, arrived=arrived, info=info)

    def _plan_goal(self, p: str) -> np.ndarray:
        return self._plan_goals.get(p, self._goals[p])
