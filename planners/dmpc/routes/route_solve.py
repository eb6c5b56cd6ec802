"""A route sub-problem solved (planners/dmpc/routes/route_subproblem.py): the candidate checked, proven good enough by a
progress bound or improved in its own combinatorial class by one LP, the MILP only when the bounds
leave room for at least ``mip_min_gain`` steps (a neighbourhood search of the best plan so far with
``options.local_radius``), the candidate as anytime fallback. Every plan flown passes the checks of
planners/dmpc/routes/route_subproblem.py:check first.

The progress bound (:func:`progress_bound`): with the arrival options out of reach, no plan of any
terminal lane can end further along it than its own speed and force polygons allow, step by step from
the measured velocity. A candidate that ends there (cruise: on its lane at the top speed, nothing in the
way) is optimal without building a model; that is most steps of a long route.
"""
from __future__ import annotations

import time
from typing import Any

import numpy as np

from planners.contract import PlannerSetup, SolveStats
from planners.dmpc.anchored import own_arrival_bound, relaxed_arrival_bound
from planners.dmpc.milp_options import MilpOptions
from planners.dmpc.plumbing import coast
from planners.dmpc.problem import Traj, VehicleModel, reach_boxes
from planners.dmpc.reach_bounds import arrival_bound, earliest_arrival, progress_bound, progress_bounds
from planners.dmpc.routes.lanes import Lane
from planners.dmpc.routes.route_avoidance import localize8
from planners.dmpc.routes.route_subproblem import (
    LATERAL_WEIGHT,
    Choice,
    RouteOther,
    Schedule,
    build,
    check,
    cost_scale,
    extract,
    lane_of,
    objective,
    offset_cost,
    orderings,
    start,
)
from planners.dmpc.subproblem import NEIGHBOURHOOD, OPTIMAL, RESTING, SMALL_GAIN
from planners.dmpc.terminal_sets import forward_speed, snap_to_lane
from planners.milp.backoff import MilpBackoff
from planners.milp.container import Budget, LpSession

# Cost (steps) within which a candidate at the progress bound is kept without a model: what one step of
# the disturbance moves the measured state (and with it the bound) ahead of the candidate, which the
# deadbeat correction brings back onto the old plan (~13 m of progress for a light aircraft), and the
# progress an LP optimum gives up at the horizon's end for the input it saves (sum |u| is charged).
_BOUND_TOL = 0.1


def lane_cost(vm: VehicleModel, tr: Traj, lane: Lane, H: int, input_weight: float, ref: Lane) -> float:
    """The route sub-problem's objective (steps) of a plan ending on ``lane`` (lateral travel across
    ``ref``)."""
    k = cost_scale(vm)
    c = H + 1 + k * lane.rest_m + offset_cost(lane) + k * abs(lane.length_m - lane.along(tr.xs[H, :2]))
    c += LATERAL_WEIGHT * k * vm.T_s * float(np.sum(np.abs(tr.xs[1:, 2:] @ ref.n)))
    if input_weight > 0:
        c += input_weight / (2.0 * H * max(vm.limits.f_max_mps2, 1e-9)) * float(np.sum(np.abs(tr.us)))
    return c


def lower_bound(vm: VehicleModel, x0: np.ndarray, lanes: tuple[Lane, ...], H: int,
                caps: list[float] | None = None, progress: list[float] | None = None) -> float:
    """No plan ending on any of ``lanes`` costs less (steps). caps: per lane, an along-track position (m)
    no plan ending on it can pass (:func:`ordering_caps`), or none. progress: the lanes' progress bounds
    (:func:`progress_bound`, m) when the caller has them already."""
    k = cost_scale(vm)
    out = []
    for i, l in enumerate(lanes):
        ub = progress_bound(vm, x0, l, H) if progress is None else progress[i]
        if caps is not None:
            ub = min(ub, caps[i])
        out.append(H + 1 + k * l.rest_m + offset_cost(l) + k * max(0.0, l.length_m - ub))
    return min(out)


def ordering_caps(lanes: tuple[Lane, ...], scheds, a_hi: list, s_lo: float, s_hi: float, tol: float) -> list[float]:
    """Per lane, how far along it any plan can end (m) given the orderings that leave it only one side:
    where 'p first' is impossible for every reachable terminal state, 'p second' must hold, so
    a* <= a_v - kappa_v s_p <= a_v - kappa_v s_lo at every vertex (kappa_v >= 0). (A vehicle held back
    behind another: its candidate meets this cap once it flies the continuation at s_lo, so the steps
    of a long wait are settled without a model.)"""
    caps = [np.inf] * len(lanes)
    for sc in scheds:
        ca, cs, rhs = sc.conflict.rows()
        if np.all(ca * a_hi[sc.lane] + cs * s_hi - rhs >= -tol):
            continue  # 'first' may be possible (its rows grow with a* and s_p): no cap from this ordering
        vert = ca > 0
        if not vert.any():
            continue
        caps[sc.lane] = min(caps[sc.lane], float(np.min(rhs[vert] - cs[vert] * s_lo)))
    return caps


def _straight_on(vm: VehicleModel, x0: np.ndarray, H: int, lanes: tuple[Lane, ...], tol: float):
    """(trajectory, choice): constant velocity from x0, its terminal state put on the first lane it is
    nearly on (within a degree and 1 % of a step across); None when it is on none."""
    cv = coast(x0, H, vm.T_s)
    v = float(np.linalg.norm(x0[2:]))
    for i, lane in enumerate(lanes):
        if (abs(lane.n @ x0[2:]) <= 0.0175 * v and lane.d @ x0[2:] > 0
                and abs(lane.cross(cv.xs[-1, :2])) <= 0.01 * v * vm.T_s + tol):
            return snap_to_lane(vm, cv, lane), Choice(i)
    return None


def _own_arrival(vm, x0, goal, G, H, lane, tol, lpb, seed, j_hi=None) -> tuple[int | None, int]:
    """(the earliest arrival step <= H that the vehicle's own constraints allow, or None; LP work). The
    closed-form bounds first (reach boxes, :func:`arrival_bound`); LPs (planners/dmpc/anchored.py) only for
    the steps they leave open below j_hi (default H + 1)."""
    j_hi = H + 1 if j_hi is None else j_hi
    j0 = earliest_arrival(vm, x0, goal, G, H)
    if j0 is not None:
        jb = arrival_bound(vm, x0, goal, G, lane, H)
        j0 = None if jb is None else max(j0, jb)
    if j0 is None or j0 >= j_hi:
        return j0, 0
    got = own_arrival_bound(vm, x0, goal, G, j_hi, tol, lpb, seed, j_from=j0)  # (j, work, stopped)
    j, w = int(got[0]), int(got[1])
    return (j if j < j_hi else j_hi), w


def solve_route(vm: VehicleModel, x0: np.ndarray, goal: np.ndarray, G_plan: float, G_arrive: float,
                lanes: tuple[Lane, ...], others: list[RouteOther], cand: Traj | None, cand_choice: Choice | None,
                setup: PlannerSetup, opts: MilpOptions, step: int, tol: float, t_s: float,
                budget: Budget, gap: float, input_weight: float, ref: Lane,
                backoff: MilpBackoff | None = None) -> tuple[Traj, Choice, SolveStats]:
    """One route sub-problem at time t_s (s).

    Its horizon is the full one while the plan ends on a lane (options ``lanes``; arrival too where the
    vehicle's own constraints allow it), the candidate's arrival once the plan arrives (then ``lanes`` is
    empty, as in planners/dmpc/subproblem.py). Lateral travel is charged across the leg ``ref``. The MILP's gap is
    absolute (``gap`` steps): the objective carries the rest of the route. With ``opts.local_radius``
    the MILP is a neighbourhood search around the best plan so far (planners/dmpc/anchored.py:localize, and
    its minimum-speed sectors kept). ``backoff``: the vehicles' MILP waits after MILPs that found nothing
    better (planners/milp/backoff.py); while the MILP waits, the anchored plan is kept (status RESTING).
    Never raises on a bad state: with no plan at all it flies the candidate (or constant velocity) and says
    so (infeasible)."""
    t0 = time.perf_counter()
    arriving = cand is not None and cand_choice is not None and cand_choice.arrives
    if arriving:
        lanes = ()
    H = cand.arrival if arriving else vm.N
    extra: dict[str, Any] = {"route_lanes": [l.index for l in lanes], "horizon": H}
    a_start = []
    if lanes:
        lo, hi = reach_boxes(vm, x0, H)
        a_start = [float(np.sum(np.minimum(l.d * lo[H], l.d * hi[H])) - l.d @ l.origin) - 1.0 for l in lanes]

    # Per lane, computed once: the candidate's check needs its own lane's, the model every lane's.
    lane_scheds: dict[int, list[Schedule]] = {}
    ordering_memo: dict = {}

    def lane_orderings(i: int) -> list[Schedule]:
        if i not in lane_scheds:
            lane_scheds[i] = [Schedule(i, sc.name, sc.conflict, sc.cols) for sc in
                              orderings(vm, lanes[i:i + 1], others, setup, G_arrive, t_s + H * vm.T_s,
                                        a_start[i:i + 1], ordering_memo)]
        return lane_scheds[i]

    def all_orderings():
        return [sc for i in range(len(lanes)) for sc in lane_orderings(i)]

    progress: list[float] = []

    def lanes_bound(caps=None) -> float:
        if not progress:
            progress.extend(progress_bounds(vm, x0, lanes, H))
        return lower_bound(vm, x0, lanes, H, caps, progress)

    cand_ok = False
    scheds = None
    if cand is not None:
        if cand_choice.arrives:
            own = []
        else:
            # the candidate is checked against its own lane's orderings only (the others' are not its)
            own = lane_orderings(cand_choice.lane)
        viol = check(vm, cand, cand_choice, lanes, own, goal, G_plan, others, tol)
        cand_ok = not viol
        if viol:
            extra["candidate_violations"] = viol[:3]
    lpb = Budget(lp_iterations=opts.lp_iteration_limit, time_limit_s=budget.time_limit_s)
    work = 0

    def stats(status, ch, fallback=False, infeasible=False, timed_out=False, gap_=float("nan")):
        lane = None if ch.arrives else lanes[ch.lane]
        extra["terminal"] = "arrival" if lane is None else f"lane {lane.index}" + (f" {lane.offset:+d}" if lane.offset else "")
        return SolveStats(vehicle=vm.name, step=step, time_s=time.perf_counter() - t0, status=status,
                          mip_gap=gap_, fallback=fallback, candidate_feasible=cand_ok if cand is not None else None,
                          infeasible=infeasible, timed_out=timed_out, work=work, extra=extra)

    anchored = opts.strategy == "anchored"
    j_own = None
    if arriving or not lanes or lanes[-1].final:
        # arrival steps: the earliest the vehicle's own constraints allow; for an arriving candidate only
        # the steps before its own arrival are in question
        j_hi = cand.arrival if (arriving and cand_ok) else None
        j_own, w = _own_arrival(vm, x0, goal, G_plan, H, ref, tol, lpb, setup.seed, j_hi)
        work += w
        if j_own is not None and j_own > H:
            j_own = None
        extra["own_bound"] = j_own
    if cand_ok and anchored:
        if arriving and (j_own is None or j_own >= cand.arrival):
            extra["solved_by"] = "own-dynamics bound"  # the path itself was polished when it was made
            return cand, cand_choice, stats(OPTIMAL, cand_choice, gap_=0.0)
        if not arriving and lanes and j_own is None:
            c_cand = lane_cost(vm, cand, lanes[cand_choice.lane], H, input_weight, ref)
            lb = lanes_bound()
            extra["progress_gap"] = c_cand - lb
            if c_cand > lb + _BOUND_TOL:
                # held back by an ordering? the orderings that leave one side only cap the progress
                scheds = all_orderings()
                a_hi = [float(np.sum(np.maximum(l.d * lo[H], l.d * hi[H])) - l.d @ l.origin) + 1.0 for l in lanes]
                caps = ordering_caps(lanes, scheds, a_hi, forward_speed(vm), vm.v_radius_mps, tol)
                lb = lanes_bound(caps)
                extra["progress_gap"] = c_cand - lb
            if c_cand <= lb + _BOUND_TOL:
                extra["solved_by"] = "progress bound"
                return cand, cand_choice, stats(OPTIMAL, cand_choice, gap_=0.0)
    allow_arrival = j_own is not None
    if scheds is None:
        scheds = all_orderings()
    bd, vv, term = build(vm, x0, goal, G_plan, G_arrive, H, lanes, allow_arrival, others, setup, input_weight,
                         tol, t_s, ref, scheds)
    if allow_arrival:
        for j, c in vv.bcols.items():
            if j < j_own:
                bd.milp.ub[c] = 0.0  # proven impossible by the own-dynamics bound
    extra.update(n_rows=bd.milp.n_rows, n_cols=bd.milp.n_cols, n_bin_avoid=bd.n_bin_avoid,
                 n_orderings=len(term.schedules))
    integ = np.nonzero(np.array(bd.milp.integer, bool))[0]
    lp = None
    best = [None, None, np.inf, None]  # trajectory, choice, cost, its column vector

    def offer(tr, ch) -> bool:
        """Keep tr if it passes every check and costs less than the best so far."""
        if check(vm, tr, ch, lanes, scheds, goal, G_plan, others, tol):
            return False
        xs = start(bd, vv, term, tr, ch)
        c = objective(bd, xs) if xs is not None else np.inf
        if best[0] is None or c < best[2] - 1e-9:
            best[:] = [tr, ch, c, xs]
            return True
        return False

    terminal_cols = set(vv.bcols.values()) | set(term.lam) | {c for sc in term.schedules for c in sc.cols if c is not None}

    def session() -> LpSession:
        nonlocal lp
        if lp is None:
            lp = LpSession(bd.milp, lpb, setup.seed)
        return lp

    def polish(x_int, x_term=None) -> None:
        """The best plan with these combinatorial choices (faces, sectors, terminal, orderings): one LP.
        x_term: take the terminal and orderings from this vector instead."""
        fix = {int(c): float(round((x_term if (x_term is not None and c in terminal_cols) else x_int)[c]))
               for c in integ}
        xa, _ = session().solve(fix, fix)
        if xa is not None:
            offer(*extract(bd, vv, term, xa))

    def shape() -> tuple:
        """What makes a MILP that found nothing likely to find nothing again (planners/milp/backoff.py)."""
        return (tuple((l.index, l.offset) for l in lanes), None if best[1] is None else best[1].lane,
                len(term.schedules), bd.n_bin_avoid)

    def may_wait() -> bool:
        """The back-off applies: an anchored sub-problem with a checked candidate and a plan in hand,
        arrival out of reach (the MILP that finds the first arriving plan never waits)."""
        return backoff is not None and cand_ok and anchored and not allow_arrival and best[0] is not None

    def resting() -> bool:
        return may_wait() and backoff.resting(vm.name, step, shape())

    if cand is not None and cand_ok:
        best[:] = [cand, cand_choice, np.inf, start(bd, vv, term, cand, cand_choice)]
        if best[3] is None:
            best[:] = [None, None, np.inf, None]
        else:
            best[2] = objective(bd, best[3])
    elif cand is None and not allow_arrival and lanes:
        # from scratch: flying straight on (put on its lane, which absorbs a heading a hair off the leg) is
        # the natural incumbent when it meets every constraint
        cv = _straight_on(vm, x0, H, lanes, tol)
        if cv is not None:
            offer(*cv)
    x_seed = best[3] if best[3] is not None else (start(bd, vv, term, cand, cand_choice) if cand is not None else None)
    if anchored and x_seed is not None:
        polish(x_seed)  # (also repairs a candidate the disturbance pushed out of its constraints)
        if best[0] is not None:
            if best[1].arrives:
                # no earlier arrival even with every binary relaxed (the arrival step fixed): keep it
                j_rel = relaxed_arrival_bound(vv, j_own, best[0].arrival, session())
                bound = j_rel if j_rel < best[0].arrival else best[2]
            elif allow_arrival:
                bound = -np.inf  # arriving within the horizon may be possible: let the MILP look
            else:
                bound = lanes_bound()  # closed form first; the LP relaxation if it is not enough
                if best[2] - bound >= opts.mip_min_gain and not resting():  # (resting: the plan is kept anyway)
                    xr, infeas = session().solve({}, {})
                    bound = max(bound, objective(bd, xr) if xr is not None else (np.inf if infeas else -np.inf))
            extra["relaxation_bound"] = bound
            if best[2] - bound < opts.mip_min_gain:
                work += lp.work
                extra["solved_by"] = "anchored LP"
                return best[0], best[1], stats(OPTIMAL if best[2] - bound <= 1e-6 else SMALL_GAIN, best[1],
                                               gap_=max(best[2] - bound, 0.0) / max(abs(best[2]), 1e-9))
    may_rest = may_wait()
    if may_rest and resting():
        if lp is not None:
            work += lp.work
        extra["solved_by"] = "anchored LP (MILP resting)"
        rb = extra.get("relaxation_bound", -np.inf)
        return best[0], best[1], stats(RESTING, best[1], gap_=max(best[2] - rb, 0.0) / max(abs(best[2]), 1e-9))
    extra["solved_by"] = "MILP"
    n_fixed = 0
    # the minimum-speed sectors of the incumbent (or, with none, of flying straight on) are kept, except
    # where the MILP may turn onto the next leg or is to find the first arriving plan (those turn and slow
    # more than avoidance does): a neighbourhood search, widened when it finds nothing
    turn = any(l.index != lanes[0].index for l in lanes)
    hint = None
    if opts.local_radius is not None and anchored and not turn and not allow_arrival:
        if best[0] is not None:
            hint = best[3]
        else:
            cv = _straight_on(vm, x0, H, lanes, tol) if lanes else None
            hint = start(bd, vv, term, *cv) if cv is not None else None
    if best[0] is not None and opts.local_radius is not None and anchored:
        n_fixed = localize8(bd, best[0], term.avoid_groups, opts.local_radius, tol)
    if hint is not None:
        for c in bd.speed_step:
            bd.milp.lb[c] = bd.milp.ub[c] = float(round(hint[c]))
        n_fixed += len(bd.speed_step)
    extra["localized"] = n_fixed
    res = bd.milp.solve(budget, 0.0, start=best[3] if (best[3] is not None and opts.mip_start) else None,
                        seed=setup.seed, mip_abs_gap=gap, highs_options=opts.highs_options)
    work += res.work
    if res.x is None and best[0] is None and hint is not None:
        for c in bd.speed_step:
            bd.milp.lb[c], bd.milp.ub[c] = 0.0, 1.0
        n_fixed -= len(bd.speed_step)
        extra["widened"] = True
        res = bd.milp.solve(budget, 0.0, seed=setup.seed, mip_abs_gap=gap, highs_options=opts.highs_options)
        work += res.work
    extra.update(hard_time_s=res.time_s, objective=res.objective, start_accepted=res.start_accepted)
    status = NEIGHBOURHOOD if (n_fixed and res.status == OPTIMAL) else res.status
    if res.x is not None:
        before = best[0]
        offer(*extract(bd, vv, term, res.x))
        polish(res.x)  # a MILP stopped at its gap leaves the continuous part anywhere in its class
        if x_seed is not None:
            polish(x_seed, res.x)  # its terminal with the candidate's faces and sectors: often straighter
        extra["milp_improved"] = best[0] is not before
        if may_rest:
            backoff.ran(vm.name, step, shape(), best[0] is not before)
    if lp is not None:
        work += lp.work
    if best[0] is not None:
        fb = best[0] is cand and res.timed_out
        return best[0], best[1], stats(status, best[1], fallback=fb, timed_out=res.timed_out, gap_=res.mip_gap)
    # nothing feasible: the assumptions broke (or the state is off every lane); fly the candidate
    if cand is not None:
        return cand, cand_choice, stats(res.status, cand_choice, fallback=True, infeasible=True,
                                        timed_out=res.timed_out)
    cv = coast(x0, H, vm.T_s)
    extra["coast"] = True
    i = lane_of(lanes, cv, tol) if lanes else None
    ch = Choice(i if i is not None else (0 if lanes else None))
    return cv, ch, stats(res.status, ch, fallback=True, infeasible=True, timed_out=res.timed_out)
