"""The joint start: every vehicle of a route run in one MILP, when the sequential initial solution (rounds in
order, planners/dmpc/routes/route_planner.py) leaves some vehicle without a plan.

Sequential planning is greedy: the vehicles solved first take the plans that cost them least, and a later
one, boxed in by them, may have none although the team has one. Here each vehicle is its own route
sub-problem (planners/dmpc/routes/route_subproblem.py:build: lane terminal sets, arrival, cost-to-go) in
one model, with the eight-face sampled avoidance between every pair's variables at the centralized margins
L' + a_p(j) + a_q(j) (all plans are made now). The orderings of the continuations after the horizon
(planners/dmpc/terminal_sets.py) are not in the joint model: each vehicle's joint plan is then checked
against every constraint of its own route sub-problem, orderings included, against the others' joint
plans (:func:`route_subproblem.check`): the start is taken only when every vehicle passes, so it is the
same robustly feasible first plan the sequential rounds would have given, and the candidate carries it
forward as always. When some vehicle fails the check, its joint plans seed the rounds instead.
"""
from __future__ import annotations

import time

from planners.contract import Plan, SolveStats
from planners.dmpc.plumbing import pair_bounds, plan_tolerance, traj_to_plan
from planners.dmpc.problem import Build
from planners.dmpc.routes.route_subproblem import build, check, extract, orderings
from planners.dmpc.start_diagnosis import pair_rows8

# Vehicles up to which the joint MILP is tried (its avoidance grows with the pairs).
JOINT_MAX = 8


def joint_start(planner, rs, inp, active: list, cluster: list, fixed: dict[str, Plan], x: dict, goals: dict,
                lanes_of, others_of, budget, w_in: float) -> tuple[dict[str, Plan], list[SolveStats], bool] | None:
    """(plans of ``cluster``, their stats, valid) of the joint MILP of the vehicles ``cluster``, each also
    against the ``fixed`` plans of the other active vehicles (avoidance and orderings, as in its own
    sub-problem), or None when it found no solution. ``valid``: every active vehicle's plan passes its own
    route sub-problem's checks against all the others' (then they are the start).
    lanes_of(p) -> (lane options, reference lane, on_route); others_of(p, plans) -> route others of p."""
    setup, opts = planner.setup, planner.opts
    T, H, G_tol = setup.T_s, setup.horizon, setup.goal_tolerance_m
    G_plan = plan_tolerance(setup, opts)
    t0 = time.perf_counter()
    bd = Build(tol=planner.tol)
    parts = {}
    for p in cluster:
        lanes, ref, on_route = lanes_of(p)
        lanes = lanes if on_route else ()
        bd, vv, term = build(planner.models[p], x[p], goals[p], G_plan, G_tol, H, lanes, True, others_of(p, fixed),
                             setup, w_in, planner.tol, inp.t_s, ref, bd=bd)
        parts[p] = (vv, term, lanes)
    for i, p in enumerate(cluster):
        for q in cluster[i + 1:]:
            Lb = pair_bounds(setup, planner.models[p], planner.models[q], 0, H + 1)
            pair_rows8(bd, parts[p][0], parts[q][0], Lb)
    # A feasible start is all that is wanted (every later step re-optimises it), and proving a good one
    # costs most of the search: the MILP stops at its first incumbent.
    bd.milp.cost = [0.0] * len(bd.milp.cost)
    res = bd.milp.solve(budget, 1.0, seed=setup.seed, highs_options=opts.highs_options)
    extra = {"init": "joint", "vehicles": list(cluster), "n_binaries": int(sum(bd.milp.integer))}
    if res.x is None:
        return None
    trajs = {}
    new = dict(fixed)
    for p in cluster:
        vv, term, lanes = parts[p]
        tr, ch = extract(bd, vv, term, res.x)
        plan = traj_to_plan(p, tr, inp.t_s, T)
        if not ch.arrives:
            plan.arrival_step = None
            rs.leg[p] = lanes[ch.lane].index
        new[p], trajs[p] = plan, (tr, ch, lanes)
    bad = [p for p in active if _violations(planner, p, trajs.get(p), new, lanes_of, others_of, goals, inp.t_s)]
    dt = time.perf_counter() - t0
    stats = [SolveStats(vehicle=p, step=inp.step, time_s=dt / len(cluster), status=res.status, mip_gap=res.mip_gap,
                        timed_out=res.timed_out, work=res.work // len(cluster),
                        extra={**extra, "joint_check_failed": p in bad}) for p in cluster]
    return {p: new[p] for p in cluster}, stats, not bad


def _violations(planner, p: str, got, plans: dict[str, Plan], lanes_of, others_of, goals: dict, t_s: float) -> list:
    """Violations of p's own route sub-problem by its plan in ``plans`` against the others' there; ``got``:
    (trajectory, choice, lanes) of a joint plan, None for a fixed plan (rebuilt from it)."""
    from planners.dmpc.plumbing import plan_to_traj
    from planners.dmpc.routes.route_subproblem import Choice, lane_of

    setup = planner.setup
    vm = planner.models[p]
    if got is None:
        lanes, _, on_route = lanes_of(p)
        lanes = lanes if on_route else ()
        tr = plan_to_traj(plans[p])
        i = None if plans[p].arrival_step is not None else lane_of(lanes, tr, planner.tol)
        if plans[p].arrival_step is None and i is None:
            return ["ends on no lane"]
        ch = Choice(i)
    else:
        tr, ch, lanes = got
    ro = others_of(p, {q: pl for q, pl in plans.items() if q != p})
    scheds = orderings(vm, lanes, ro, setup, setup.goal_tolerance_m, t_s + setup.horizon * setup.T_s) if lanes else []
    return check(vm, tr, ch, lanes, scheds, goals[p], plan_tolerance(setup, planner.opts), ro, planner.tol)

