"""A route sub-problem solved (planners/route_problem.py): the candidate checked, proven good enough by a
progress bound or improved in its own combinatorial class by one LP, the MILP only when the LP
relaxation leaves room for at least ``mip_min_gain`` steps, the candidate as anytime fallback.

The progress bound (:func:`progress_bound`): with the arrival options out of reach, no plan of any
terminal lane can end further along it than its own speed and force polygons allow, step by step from
the measured velocity. A candidate that ends there (cruise: on its lane at the top speed, nothing in the
way) is optimal without building a model; that is most steps of a long route.
"""
from __future__ import annotations

import time
from typing import Any

import numpy as np

from planners.base import PlannerSetup, SolveStats
from planners.common import coast
from planners.linear_model import polygon_vertices
from planners.milp import Budget, LpSession
from planners.options import MilpOptions
from planners.problem import Traj, VehicleModel, reach_boxes
from planners.route import Lane
from planners.route_problem import (LATERAL_WEIGHT, Choice, RouteOther, build, check, cost_scale, extract,
                                    lane_of, objective, orderings, start)
from planners.solve import OPTIMAL, SMALL_GAIN

# Cost (steps) within which a candidate at the progress bound counts as optimal: what one step of the
# disturbance moves the measured state (and with it the bound) ahead of the candidate, which the
# deadbeat correction brings back onto the old plan: ~13 m of progress for a light aircraft.
_BOUND_TOL = 0.05


def progress_bound(vm: VehicleModel, x0: np.ndarray, lane: Lane, H: int) -> float:
    """Largest along-track position (m) on ``lane`` any plan can have at step H: per step the speed along
    d is at most the speed polygon's extent along d (less c(j)) and grows by at most T times the force
    polygon's extent along d (less d(i)); positions follow the ZOH chord r_{j+1} = r_j + T (v_j+v_{j+1})/2."""
    T, mg, lim = vm.T_s, vm.margins, vm.limits
    d = lane.d
    ext = float(np.max(polygon_vertices(vm.G, 1.0) @ d))  # the polygons scale with their bound
    dw = float(d @ vm.wind)
    a = [float(d @ x0[2:])]
    for j in range(1, H + 1):
        a.append(min((lim.v_max_mps - mg.c_at(j)) * ext + dw, a[-1] + T * (lim.f_max_mps2 - mg.d_at(j - 1)) * ext))
    return lane.along(x0[:2]) + T * float(sum((a[j] + a[j + 1]) / 2.0 for j in range(H)))


def lane_cost(vm: VehicleModel, tr: Traj, lane: Lane, H: int, input_weight: float, ref: Lane) -> float:
    """The route sub-problem's objective (steps) of a plan ending on ``lane`` (lateral travel across
    ``ref``)."""
    k = cost_scale(vm)
    c = H + 1 + k * lane.rest_m + k * abs(lane.length_m - lane.along(tr.xs[H, :2]))
    c += LATERAL_WEIGHT * k * vm.T_s * float(np.sum(np.abs(tr.xs[1:, 2:] @ ref.n)))
    if input_weight > 0:
        c += input_weight / (2.0 * H * max(vm.limits.f_max_mps2, 1e-9)) * float(np.sum(np.abs(tr.us)))
    return c


def lower_bound(vm: VehicleModel, x0: np.ndarray, lanes: tuple[Lane, ...], H: int) -> float:
    """No plan ending on any of ``lanes`` costs less (steps)."""
    k = cost_scale(vm)
    return min(H + 1 + k * l.rest_m + k * max(0.0, l.length_m - progress_bound(vm, x0, l, H)) for l in lanes)


def earliest_arrival(vm: VehicleModel, x0: np.ndarray, goal: np.ndarray, G: float, H: int) -> int | None:
    """The first arrival step <= H the reach boxes allow (a lower bound on any plan's), or None."""
    lo, hi = reach_boxes(vm, x0, H)
    for j in range(1, H + 1):
        gt = G - vm.margins.a_at(j)
        if gt > 0 and np.all(lo[j] <= goal + gt) and np.all(hi[j] >= goal - gt):
            return j
    return None


def solve_route(vm: VehicleModel, x0: np.ndarray, goal: np.ndarray, G_plan: float, G_arrive: float,
                lanes: tuple[Lane, ...], others: list[RouteOther], cand: Traj | None, cand_choice: Choice | None,
                setup: PlannerSetup, opts: MilpOptions, step: int, tol: float, t_s: float,
                budget: Budget, gap: float, input_weight: float, ref: Lane) -> tuple[Traj, Choice, SolveStats]:
    """One route sub-problem at time t_s (s). Its horizon is the full one while the plan ends on a lane
    (options ``lanes``, and arrival where the reach boxes allow it), the candidate's arrival once the plan
    arrives (then ``lanes`` is empty, as in planners/solve.py); lateral travel is charged across the leg
``ref``. The MILP's gap is absolute (``gap`` steps): its objective carries the route's length. Never raises on a bad state: with no plan
    at all it flies the candidate (or constant velocity) and says so (infeasible)."""
    t0 = time.perf_counter()
    arriving = cand is not None and cand_choice is not None and cand_choice.arrives
    if arriving:
        lanes = ()
    H = cand.arrival if arriving else vm.N
    extra: dict[str, Any] = {"route_lanes": [l.index for l in lanes], "horizon": H}
    j_min = earliest_arrival(vm, x0, goal, G_plan, H) if (arriving or (lanes and lanes[-1].final)) else None
    allow_arrival = j_min is not None
    scheds = orderings(vm, lanes, others, setup, G_arrive, t_s + H * vm.T_s) if lanes else []
    cand_ok = False
    if cand is not None:
        viol = check(vm, cand, cand_choice, lanes, scheds, goal, G_plan, others, tol)
        cand_ok = not viol
        if viol:
            extra["candidate_violations"] = viol[:3]
    work = 0

    def stats(status, ch, fallback=False, infeasible=False, timed_out=False, gap_=float("nan")):
        extra["terminal"] = "arrival" if ch.arrives else f"lane {lanes[ch.lane].index}"
        return SolveStats(vehicle=vm.name, step=step, time_s=time.perf_counter() - t0, status=status,
                          mip_gap=gap_, fallback=fallback, candidate_feasible=cand_ok if cand is not None else None,
                          infeasible=infeasible, timed_out=timed_out, work=work, extra=extra)

    anchored = opts.strategy == "anchored"
    if cand_ok and anchored:
        if arriving and cand.arrival <= j_min:
            extra["solved_by"] = "reach bound"  # no plan arrives earlier; the path was polished when made
            return cand, cand_choice, stats(OPTIMAL, cand_choice, gap_=0.0)
        if not arriving and not allow_arrival:
            c_cand = lane_cost(vm, cand, lanes[cand_choice.lane], H, input_weight, ref)
            lb = lower_bound(vm, x0, lanes, H)
            extra["progress_gap"] = c_cand - lb
            if c_cand <= lb + _BOUND_TOL:
                extra["solved_by"] = "progress bound"
                return cand, cand_choice, stats(OPTIMAL, cand_choice, gap_=0.0)
    bd, vv, term = build(vm, x0, goal, G_plan, G_arrive, H, lanes, allow_arrival, others, setup, input_weight,
                         tol, t_s, ref)
    extra.update(n_rows=bd.milp.n_rows, n_cols=bd.milp.n_cols, n_bin_avoid=bd.n_bin_avoid,
                 n_orderings=len(term.schedules))
    integ = np.nonzero(np.array(bd.milp.integer, bool))[0]
    lpb = Budget(lp_iterations=opts.lp_iteration_limit, time_limit_s=budget.time_limit_s)
    lp = None
    best = [None, None, np.inf, None]  # trajectory, choice, cost, its column vector

    def offer(tr, ch) -> bool:
        """Keep tr if it passes every check and costs less than the best so far."""
        if check(vm, tr, ch, lanes, term.schedules, goal, G_plan, others, tol):
            return False
        xs = start(bd, vv, term, tr, ch)
        c = objective(bd, xs) if xs is not None else np.inf
        if best[0] is None or c < best[2] - 1e-9:
            best[:] = [tr, ch, c, xs]
            return True
        return False

    terminal_cols = set(vv.bcols.values()) | set(term.lam) | {c for sc in term.schedules for c in sc.cols if c is not None}

    def polish(x_int, x_term=None) -> None:
        """The best plan with these combinatorial choices (faces, sectors, terminal, orderings): one LP.
        x_term: take the terminal and orderings from this vector instead."""
        nonlocal lp
        if lp is None:
            lp = LpSession(bd.milp, lpb, setup.seed)
        fix = {int(c): float(round((x_term if (x_term is not None and c in terminal_cols) else x_int)[c]))
               for c in integ}
        xa, _ = lp.solve(fix, fix)
        if xa is not None:
            offer(*extract(bd, vv, term, xa))

    if cand is not None and cand_ok:
        offer(cand, cand_choice)
    elif cand is None and not allow_arrival:
        # from scratch: flying straight on is the natural incumbent when it meets every constraint
        cv = coast(x0, H, vm.T_s)
        i = lane_of(lanes, cv, tol)
        if i is not None:
            offer(cv, Choice(i))
    x_seed = best[3] if best[3] is not None else (start(bd, vv, term, cand, cand_choice) if cand is not None else None)
    if anchored and x_seed is not None:
        polish(x_seed)  # (also repairs a candidate the disturbance pushed out of its constraints)
        if best[0] is not None:
            xr, infeas = lp.solve({}, {})
            bound = objective(bd, xr) if xr is not None else (np.inf if infeas else -np.inf)
            extra["relaxation_bound"] = bound
            if best[2] - bound < opts.mip_min_gain:
                work += lp.work
                extra["solved_by"] = "anchored LP"
                return best[0], best[1], stats(OPTIMAL if best[2] - bound <= 1e-6 else SMALL_GAIN, best[1],
                                               gap_=max(best[2] - bound, 0.0) / max(abs(best[2]), 1e-9))
    extra["solved_by"] = "MILP"
    res = bd.milp.solve(budget, 0.0, start=best[3] if (best[3] is not None and opts.mip_start) else None,
                        seed=setup.seed, mip_abs_gap=gap, highs_options=opts.highs_options)
    work += res.work
    extra.update(hard_time_s=res.time_s, objective=res.objective, start_accepted=res.start_accepted)
    if res.x is not None:
        before = best[0]
        offer(*extract(bd, vv, term, res.x))
        polish(res.x)  # a MILP stopped at its gap leaves the continuous part anywhere in its class
        if x_seed is not None:
            polish(x_seed, res.x)  # its terminal with the candidate's faces and sectors: often straighter
        extra["milp_improved"] = best[0] is not before
    if lp is not None:
        work += lp.work
    if best[0] is not None:
        fb = best[0] is cand and res.timed_out
        return best[0], best[1], stats(res.status, best[1], fallback=fb, timed_out=res.timed_out, gap_=res.mip_gap)
    # nothing feasible: the assumptions broke (or the state is off every lane); fly the candidate
    if cand is not None:
        return cand, cand_choice, stats(res.status, cand_choice, fallback=True, infeasible=True,
                                        timed_out=res.timed_out)
    cv = coast(x0, H, vm.T_s)
    extra["coast"] = True
    i = lane_of(lanes, cv, tol) if lanes else None
    ch = Choice(i if i is not None else (0 if lanes else None))
    return cv, ch, stats(res.status, ch, fallback=True, infeasible=True, timed_out=res.timed_out)
