"""One vehicle's sub-problem, solved: the candidate-anchored path (planners/dmpc/anchored.py) or the full MILP,
the candidate as MIP start and anytime fallback, the LP repair of a broken candidate, and the softened
re-solve when nothing feasible exists. Used by DMPC every step and by the sequential initialisation.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from planners.contract import PlannerSetup, SolveStats
from planners.dmpc.anchored import anchored_improvement, localize, own_arrival_bound, relaxed_arrival_bound
from planners.dmpc.avoidance import add_avoidance
from planners.dmpc.milp_options import MilpOptions
from planners.dmpc.plumbing import Other, check_all, coast, online_budget
from planners.dmpc.problem import Build, Traj, VehicleModel, add_vehicle
from planners.milp.container import Budget, LpSession
from planners.milp.mip_start import extract, start_vector

# Statuses of a sub-problem solved without fallback: proven optimal ("Optimal"), optimal within the
# neighbourhood the MILP was restricted to (options.local_radius), the best plan so far kept because
# the bounds leave less than options.mip_min_gain steps to gain, or kept while a route sub-problem's MILP
# waits after finding nothing better (options.milp_backoff).
OPTIMAL, NEIGHBOURHOOD, SMALL_GAIN = "Optimal", "Optimal (neighbourhood)", "Kept: gain below mip_min_gain"
RESTING = "Kept: MILP resting"
SOLVED_STATUSES = (OPTIMAL, NEIGHBOURHOOD, SMALL_GAIN, RESTING)


@dataclass
class _Hard:
    """What the hard (unsoftened) solve gave: a checked plan or None, and its bookkeeping."""

    tr: Traj | None = None
    status: str = "not built"
    mip_gap: float = float("nan")
    timed_out: bool = False
    milp_timed_out: bool = False  # the MILP itself stopped on its budget
    work: int = 0
    extra: dict = field(default_factory=dict)


def _avoid_all(bd: Build, vv, others: list[Other], H: int, prune: bool) -> None:
    for o in others:
        Lb = np.array([o.Lb[min(j, len(o.Lb) - 1)] for j in range(H + 1)])
        if o.rq.shape[0] < min(H, o.T_q) + 1:
            continue
        if prune:
            add_avoidance(bd, vv, Lb, rq=o.rq, T_q=o.T_q)
        else:
            _add_unpruned(bd, vv, Lb, o.rq, o.T_q)


def _milp(bd: Build, vv, vm, goal, G_tol, others, start, budget: Budget, gap, setup, opts, tol, out: _Hard):
    res = bd.milp.solve(budget, gap, start=start, seed=setup.seed, mip_abs_gap=opts.mip_abs_gap,
                        highs_options=opts.highs_options)
    out.work += res.work
    out.status, out.mip_gap = res.status, res.mip_gap
    out.milp_timed_out = res.timed_out
    out.timed_out = out.timed_out or res.timed_out  # (an LP of the anchored path may have stopped too)
    out.extra.update(hard_time_s=res.time_s, n_binaries=bd.n_bin_avoid + bd.n_bin_speed + len(vv.bcols),
                     n_bin_avoid=bd.n_bin_avoid, n_rows=bd.milp.n_rows, n_cols=bd.milp.n_cols,
                     start_accepted=res.start_accepted, objective=res.objective)
    if res.x is None:
        return None
    tr = extract(bd, res.x)[0]
    viol = check_all(vm, tr, goal, G_tol, others, tol)
    if viol:
        out.extra["solution_violations"] = viol[:3]
        return None
    return tr


def _same(a: Traj, b: Traj) -> bool:
    return a.arrival == b.arrival and np.allclose(a.us, b.us, atol=1e-7)


def _full(vm, x0, goal, G_tol, others, cand, cand_ok, setup, opts, tol, budget, gap, t0,
          goal_sectors: bool = False) -> _Hard:
    """The whole sub-problem as one MILP (horizon: the candidate's arrival when it is feasible); with
    ``goal_sectors`` its restriction to the minimum-speed sectors facing the goal (planners/dmpc/problem.py)."""
    out = _Hard()
    H = cand.arrival if (cand is not None and cand_ok) else vm.N
    out.extra["horizon"] = H
    bd = Build(tol=tol)
    vv = add_vehicle(bd, vm, x0, goal, G_tol, H, input_weight=opts.input_weight, goal_sectors=goal_sectors)
    if vv is None:
        out.status = "unreachable"
        out.extra["reason"] = bd.infeasible_reason
        return out
    _avoid_all(bd, vv, others, H, opts.prune)
    start = start_vector(bd, [cand]) if (cand is not None and cand_ok and opts.mip_start) else None
    if budget.time_limit_s is not None:
        remaining = max(budget.time_limit_s - (time.perf_counter() - t0), 1e-3)
        if start is None:
            remaining *= 0.5  # keep half of the time for the softened re-solve
        budget = budget.with_time(remaining)
    out.tr = _milp(bd, vv, vm, goal, G_tol, others, start, budget, gap, setup, opts, tol, out)
    if out.tr is not None and out.milp_timed_out and cand is not None and cand_ok and _same(out.tr, cand):
        out.tr = None  # the budget left only the MIP start: that is the candidate (flown as the fallback)
    return out


def _anchored(vm, x0, goal, G_tol, others, cand: Traj, setup, opts, tol, budget, gap, t0) -> _Hard:
    """Feasible candidate: bounds and candidate-anchored LPs first, the MILP only when they leave a gap."""
    out = _Hard(status=OPTIMAL, mip_gap=0.0)
    H = cand.arrival
    out.extra["horizon"] = H
    lpb = Budget(lp_iterations=opts.lp_iteration_limit, time_limit_s=budget.time_limit_s)
    j_own, w, stopped = own_arrival_bound(vm, x0, goal, G_tol, H, tol, lpb, setup.seed)
    out.work += w
    out.timed_out = stopped
    out.extra["own_bound"] = j_own
    if j_own >= H:
        out.tr = cand
        out.extra["solved_by"] = "own-dynamics bound"
        return out
    bd = Build(tol=tol)
    vv = add_vehicle(bd, vm, x0, goal, G_tol, H, input_weight=opts.input_weight, jmin=j_own)
    if vv is None or H not in vv.bcols:  # (the reach boxes disagree with the candidate's arrival)
        return _full(vm, x0, goal, G_tol, others, cand, True, setup, opts, tol, budget, gap, t0)
    _avoid_all(bd, vv, others, H, opts.prune)
    start = start_vector(bd, [cand])
    inc = cand
    lp = LpSession(bd.milp, lpb, setup.seed, zero_cost=True)  # (any feasible plan will do: arrival is fixed)
    tr_a = anchored_improvement(bd, vv, start, j_own, H, lp)
    if tr_a is not None and not check_all(vm, tr_a, goal, G_tol, others, tol):
        inc = tr_a
    out.extra["anchored_arrival"] = inc.arrival if inc is not cand else None
    if inc.arrival <= j_own:
        out.work += lp.work
        out.timed_out = out.timed_out or lp.stopped > 0
        out.tr = inc
        out.extra["solved_by"] = "anchored LP"
        return out
    j_rel = relaxed_arrival_bound(vv, j_own, inc.arrival, lp)
    out.work += lp.work
    out.timed_out = out.timed_out or lp.stopped > 0
    out.extra["relaxation_bound"] = j_rel
    if j_rel >= inc.arrival:
        out.tr = inc
        out.extra["solved_by"] = "relaxation bound"
        return out
    if inc.arrival - j_rel < opts.mip_min_gain:
        out.tr = inc
        out.status = SMALL_GAIN
        out.extra["solved_by"] = "bounds"
        return out
    out.extra["solved_by"] = "MILP"
    for j, c in vv.bcols.items():
        if j < j_rel:
            bd.milp.ub[c] = 0.0  # proven impossible by the relaxation
    n_fixed = localize(bd, inc, opts.local_radius, tol) if opts.local_radius is not None else 0
    out.extra["localized"] = n_fixed
    start = start_vector(bd, [inc]) if opts.mip_start else None
    if budget.time_limit_s is not None:
        budget = budget.with_time(max(budget.time_limit_s - (time.perf_counter() - t0), 1e-3))
    tr = _milp(bd, vv, vm, goal, G_tol, others, start, budget, gap, setup, opts, tol, out)
    if tr is None or (out.milp_timed_out and _same(tr, inc)):
        # nothing better than the incumbent given: an anchored plan is feasible and checked; the
        # candidate itself is flown as the fallback it then is
        tr = None if inc is cand else inc
    if n_fixed and out.status == OPTIMAL:
        out.status = NEIGHBOURHOOD
    out.tr = tr
    return out


def solve_single(vm: VehicleModel, x0: np.ndarray, goal: np.ndarray, G_tol: float, others: list[Other],
                 cand: Traj | None, cand_ok: bool, setup: PlannerSetup, opts: MilpOptions, step: int,
                 tol: float, budget: Budget | None = None, mip_rel_gap: float | None = None,
                 fallback: Traj | None = None, fallback_ok: bool = False, soften: bool = True,
                 goal_sectors: bool = False) -> tuple[Traj, SolveStats]:
    """One vehicle's sub-problem: with a feasible candidate the anchored path (``opts.strategy``
    'anchored') or the full MILP with the candidate as MIP start; the candidate as anytime fallback; a
    softened re-solve when neither exists. Never raises on a bad state or disturbance.

    ``budget``: limits of the solves (default :func:`planners.dmpc.plumbing.online_budget`); with a wall-clock
    limit the hard solve gets what is left of it (half when there is no candidate, keeping the rest for
    the softened re-solve). ``fallback`` (e.g. the old-goal candidate after a goal change) is flown when
    the solve fails and ``fallback_ok`` says it is feasible, and is the last resort otherwise.
    ``soften`` False: no softened re-solve; with no plan the result is a constant-velocity coast flagged
    infeasible (a probe that only needs to know whether a feasible plan exists). ``goal_sectors``: with
    no feasible candidate, solve the restriction to the minimum-speed sectors facing the goal first and
    the whole sub-problem only when the restriction gives no plan (the work of both counted).
    """
    t0 = time.perf_counter()
    budget = online_budget(setup, opts) if budget is None else budget
    tl = budget.time_limit_s
    gap = setup.mip_rel_gap if mip_rel_gap is None else mip_rel_gap
    extra: dict[str, Any] = {}
    work = 0
    repaired = None
    cand_given, cand_ok_given = cand is not None, cand_ok
    if cand is not None and not cand_ok:
        repaired = _lp_repair(vm, x0, goal, G_tol, others, cand, setup, opts, tol, extra)
        work += int(extra.pop("repair_work", 0))
        if repaired is not None and repaired[1]:
            # the candidate's combinatorial choices still work once the continuous part is re-optimised
            cand, cand_ok = repaired[0], True
            extra["repaired"] = True
    if cand is not None and cand_ok and opts.strategy == "anchored":
        hard = _anchored(vm, x0, goal, G_tol, others, cand, setup, opts, tol, budget, gap, t0)
    else:
        hard = None
        if goal_sectors and vm.G_in is not None and not (cand is not None and cand_ok):
            hard = _full(vm, x0, goal, G_tol, others, cand, cand_ok, setup, opts, tol, budget, gap, t0, True)
            extra["goal_sectors"] = hard.tr is not None
            if hard.tr is None:
                work += hard.work
                hard = None
        if hard is None:
            hard = _full(vm, x0, goal, G_tol, others, cand, cand_ok, setup, opts, tol, budget, gap, t0)
    extra.update(hard.extra)
    work += hard.work
    tr, status = hard.tr, hard.status
    fb = False
    infeasible = False
    soft_timed_out = False
    if tr is None and cand is not None and cand_ok:
        tr, fb = cand, True
    if tr is None and fallback is not None and fallback_ok:
        tr, fb = fallback, True  # e.g. the old-goal candidate while a goal change waits for a plan
    if tr is None and not soften:
        infeasible = True
        tr = coast(x0, vm.N, vm.T_s)
        extra["coast"] = True
    elif tr is None:
        # neither a solution nor a feasible candidate: the assumptions broke. Softened re-solve (slack on
        # every tightened constraint, priced so physics is given up last), started from the candidate (or
        # a constant-velocity plan) with just enough slack to be feasible, so it always has an incumbent.
        infeasible = True
        bd2 = Build(tol=tol)
        vv2 = add_vehicle(bd2, vm, x0, goal, G_tol, vm.N, input_weight=opts.input_weight, soft=True)
        if vv2 is not None:
            for o in others:
                Lb = np.array([o.Lb[min(j, len(o.Lb) - 1)] for j in range(vm.N + 1)])
                if o.rq.shape[0] >= min(vm.N, o.T_q) + 1:
                    add_avoidance(bd2, vv2, Lb, rq=o.rq, T_q=o.T_q)
            seed_tr = (repaired[0] if repaired is not None else cand) if cand is not None else (
                fallback if fallback is not None else coast(x0, vm.N, vm.T_s))
            start2 = start_vector(bd2, [seed_tr]) if seed_tr.arrival <= vm.N else None
            soft = budget
            if tl is not None:
                soft = budget.with_time(max(tl - (time.perf_counter() - t0), 0.5 * tl, 0.05))
            res2 = bd2.milp.solve(soft, max(gap, 0.05), start=start2, seed=setup.seed,
                                  highs_options=opts.highs_options)
            work += res2.work
            soft_timed_out = res2.timed_out
            extra["soft_status"] = res2.status
            extra["soft_time_s"] = res2.time_s
            extra["soft_start_accepted"] = res2.start_accepted
            if res2.x is not None:
                tr = extract(bd2, res2.x)[0]
                slack = {k: float(res2.x[c]) for k, c in bd2.slacks.items() if res2.x[c] > 1e-9}
                extra["soft_slack"] = slack
                if not slack and not check_all(vm, tr, goal, G_tol, others, tol):
                    infeasible = False  # the softened problem found a plan that meets every constraint
        if tr is None:
            if cand is not None:
                tr, fb = cand, True
            elif fallback is not None:
                tr, fb = fallback, True
            else:
                tr = coast(x0, vm.N, vm.T_s)
                extra["coast"] = True
    stats = SolveStats(vehicle=vm.name, step=step, time_s=time.perf_counter() - t0, status=status,
                       mip_gap=hard.mip_gap if not fb else float("nan"),
                       fallback=fb, candidate_feasible=(cand_ok_given if cand_given else None),
                       infeasible=infeasible, timed_out=hard.timed_out or soft_timed_out, work=work, extra=extra)
    stats.extra["timed_out"] = stats.timed_out  # report.json's per-solve extras carry it too
    return tr, stats


def _lp_repair(vm: VehicleModel, x0, goal, G_tol, others: list[Other], cand: Traj, setup: PlannerSetup,
               opts: MilpOptions, tol: float, extra: dict) -> tuple[Traj, bool] | None:
    """Keep the infeasible candidate's binaries (arrival step, faces, speed sectors), re-optimise the
    continuous part with slack (an LP): (trajectory, meets every constraint) or None.

    Cheap (one LP); when the state error is beyond the disturbance bound (6-DOF) it usually finds a plan
    close to the old one that satisfies every constraint again, so DMPC stays on its guarantee path."""
    H = cand.arrival
    bd = Build(tol=tol)
    vv = add_vehicle(bd, vm, x0, goal, G_tol, H, input_weight=opts.input_weight, soft=True)
    if vv is None:
        return None
    for o in others:
        Lb = np.array([o.Lb[min(j, len(o.Lb) - 1)] for j in range(H + 1)])
        if o.rq.shape[0] >= min(H, o.T_q) + 1:
            add_avoidance(bd, vv, Lb, rq=o.rq, T_q=o.T_q)
    start = start_vector(bd, [cand])
    if start is None:
        return None
    m = bd.milp
    for c in np.nonzero(np.array(m.integer, bool))[0]:
        m.lb[c] = m.ub[c] = float(round(start[c]))
        m.integer[c] = False
    lp = Budget(lp_iterations=opts.lp_iteration_limit,
                time_limit_s=None if setup.time_limit_s is None else max(setup.time_limit_s, 0.05))
    res = m.solve(lp, 0.0, seed=setup.seed)
    extra["repair_status"] = res.status
    extra["repair_work"] = res.work
    if res.x is None:
        return None
    tr = extract(bd, res.x)[0]
    slack = {k: float(res.x[c]) for k, c in bd.slacks.items() if res.x[c] > 1e-9}
    ok = not slack and not check_all(vm, tr, goal, G_tol, others, tol)
    extra["repair_ok"] = ok
    if slack:
        extra["repair_slack"] = slack
    return tr, ok


def _add_unpruned(bd: Build, vv, Lb: np.ndarray, rq: np.ndarray, T_q: int) -> None:
    """Avoidance without reachability pruning (benchmark baseline): every face of every interval gets a
    binary; big-M values stay the tight ones from the reach boxes."""
    plo, phi = vv.plo, vv.phi
    big = 1e3 * max(1.0, float(np.max(Lb)))
    vv.plo, vv.phi = vv.lo - big, vv.hi + big
    vv.plo[0], vv.phi[0] = vv.lo[0], vv.hi[0]
    add_avoidance(bd, vv, Lb, rq=rq, T_q=T_q)
    vv.plo, vv.phi = plo, phi
