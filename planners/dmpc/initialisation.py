"""The initial feasible solution DMPC and centralized MPC start from (the recursive-feasibility argument
needs one at the first step).

'centralized': one MILP with a loose gap, the paper's "first feasible solution". 'sequential' (default):
each vehicle in order against the plans of the ones before it, which is feasible for the joint problem
because every pair is constrained in the later vehicle's sub-problem. Greedy, it can leave a later
vehicle no feasible plan although the joint problem has one: then prioritised planning with restarts
(other orders, other HiGHS seeds). A joint solve of the vehicles that get stuck and those blocking them
was tried and rescued none of the cases that the restarts could not (cross5 with F_w 0.09 in its wind,
or 0.11-0.13 in calm air), so it is not here.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from planners.contract import Plan, PlannerInput, PlannerSetup, SolveStats
from planners.dmpc.centralized import _centralized_lb, solve_centralized
from planners.dmpc.plumbing import Other, init_budget, plan_tolerance, traj_to_plan
from planners.dmpc.problem import Traj
from planners.dmpc.subproblem import solve_single


def _pass_seed(seed: int, k: int) -> int:
    """The HiGHS seed of initialisation pass k (k >= 2) of a run seeded ``seed``: fixed per (seed, k)."""
    return int(np.random.SeedSequence([int(seed) % 2**63, k]).generate_state(1)[0])


class _Sequential:
    """The sequential initialisation of one planner step: x, goals by vehicle; tol the check tolerance."""

    def __init__(self, planner, inp: PlannerInput, x: dict, goals: dict) -> None:
        self.setup, self.opts, self.models = planner.setup, planner.opts, planner.models
        self.inp, self.x, self.goals, self.tol = inp, x, goals, planner.tol

    def solve(self, p: str, done: dict[str, Traj], pass_setup: PlannerSetup, soften: bool,
              goal_sectors: bool = False) -> tuple[Traj, SolveStats]:
        """Vehicle p against the plans in ``done`` (age 0: centralized margins); ``goal_sectors``: the
        goal-sector restriction first (planners/dmpc/subproblem.py)."""
        setup, models = self.setup, self.models
        n = models[p].N + 1
        others = [Other(q, done[q].xs[:, :2], done[q].arrival, _centralized_lb(setup, models, p, q, n)) for q in done]
        tr, st = solve_single(models[p], self.x[p], self.goals[p], plan_tolerance(setup, self.opts), others, None,
                              False, pass_setup, self.opts, self.inp.step, self.tol,
                              budget=init_budget(setup, self.opts), mip_rel_gap=self.opts.init_mip_rel_gap,
                              soften=soften, goal_sectors=goal_sectors)
        st.extra["init"] = "sequential"
        return tr, st

    def run(self, order: list[str], pass_setup: PlannerSetup, probe: bool, goal_sectors: bool = False
            ) -> tuple[dict[str, Traj], list[SolveStats], list[str]]:
        """Each vehicle in ``order`` against the earlier ones; the trajectories, the stats and the vehicles
        left with no feasible plan. ``probe``: stop at the first such vehicle, without its
        softened re-solve (proving infeasibility is quick, the softened re-solve is not)."""
        done: dict[str, Traj] = {}
        sts: list[SolveStats] = []
        failed: list[str] = []
        for p in order:
            tr, st = self.solve(p, done, pass_setup, soften=not probe, goal_sectors=goal_sectors)
            sts.append(st)
            if st.infeasible:
                failed.append(p)
                if probe:
                    break
            done[p] = tr
        return done, sts, failed


def _not_used(sts: list[SolveStats], label: str) -> list[SolveStats]:
    """Solves of a pass that was not kept: work, not failures."""
    for st in sts:
        st.infeasible = False
        st.extra["init"] = label
    return sts


def initial_solution(planner, inp: PlannerInput, active: list[str], x: dict, goals: dict, soften: bool = True
                     ) -> tuple[dict[str, Plan] | None, list[SolveStats], str]:
    """The initial feasible solution for ``planner`` (a DMPCPlanner or CentralizedPlanner).

    Returns (plans, stats, method) with method 'given', 'centralized', 'sequential', 'sequential (pass k,
    stuck vehicles first)', or one of them with ' (soft)' (some vehicle
    had no feasible plan: the run goes on, flagged). ``soften`` False: no softened re-solve when every
    pass got stuck; plans is then None (the caller has another start to try)."""
    setup, opts, models = planner.setup, planner.opts, planner.models
    T = setup.T_s
    if opts.initial_plans is not None:
        plans = {}
        for v in active:
            pl = opts.initial_plans.get(v)
            if pl is None:
                raise ValueError(f"option initial_plans has no plan for vehicle {v!r}")
            if abs(pl.t0_s - inp.t_s) > 1e-6 or np.max(np.abs(pl.positions_m[0] - x[v][:2])) > 1e-6:
                raise ValueError(f"option initial_plans: plan of {v!r} does not start at the current time and state")
            plans[v] = pl
        return plans, [], "given"
    stats: list[SolveStats] = []
    if opts.init == "centralized":
        trajs, st = solve_centralized(setup, opts, models, active, x, goals, None, inp.step, planner.tol,
                                      init_budget(setup, opts), opts.init_mip_rel_gap)
        st.extra["init"] = "centralized"
        stats.append(st)
        if trajs is not None:
            return {v: traj_to_plan(v, trajs[v], inp.t_s, T) for v in active}, stats, "centralized"
    seq = _Sequential(planner, inp, x, goals)
    done, method = _goal_sector_pass(seq, active, stats) if opts.init_goal_sectors else (None, "")
    if done is None:
        done, method = _restarts(seq, active, stats)
    failed: list[str] = []
    if done is None and not soften:
        return None, stats, method
    if done is None:
        # every order got stuck: the scenario's order once more, with the softened re-solve
        done, seq_stats, failed = seq.run(list(active), setup, probe=False)
        stats += seq_stats
        method = "sequential (soft)"
    if opts.init == "centralized":
        method = "centralized->" + method
    return {v: traj_to_plan(v, done[v], inp.t_s, T) for v in active}, stats, method


def _goal_sector_pass(seq: _Sequential, active: list[str], stats: list[SolveStats]
                      ) -> tuple[dict[str, Traj] | None, str]:
    """One pass in the scenario's order with every solve trying the goal sectors first. When it leaves a
    vehicle with no plan, the passes and restarts that follow are those without goal sectors, so a start
    they would find is still found."""
    done, sts, failed = seq.run(list(active), seq.setup, probe=True, goal_sectors=True)
    if not failed:
        stats += sts
        return done, "sequential"
    stats += _not_used(sts, "sequential, goal sectors (probe pass not used)")
    return None, ""


def _restarts(seq: _Sequential, active: list[str], stats: list[SolveStats]
              ) -> tuple[dict[str, Traj] | None, str]:
    """Prioritised planning with restarts: each pass after the first puts the vehicles stuck so far first
    (the last pass's first) and, from the third on, solves with a seed of its own so that HiGHS breaks
    the earlier vehicles' ties differently. Returns the first complete pass (or None) and its method."""
    setup, n_pass = seq.setup, seq.opts.init_passes
    order, pass_setup = list(active), setup
    stuck: list[str] = []
    for k in range(n_pass if (len(active) > 1 and n_pass > 1) else 0):
        done, sts, failed = seq.run(order, pass_setup, probe=True)
        if not failed:
            stats += sts
            return done, ("sequential" if k == 0 else f"sequential (pass {k + 1}, stuck vehicles first)")
        stats += _not_used(sts, "sequential (probe pass not used)")
        stuck += [v for v in failed if v not in stuck]
        order = failed + [v for v in stuck if v not in failed] + [v for v in active if v not in stuck]
        pass_setup = replace(setup, seed=_pass_seed(setup.seed, k + 2)) if k >= 1 else setup
    return None, "sequential"
