"""Solve less, keep the theorem: the candidate-anchored path of a DMPC sub-problem.

The robustness theorem needs only a feasible plan each step, and the candidate (the previous plan shifted,
plus the deadbeat correction) is one whenever the disturbance stayed in its bound. The MILP is there to
arrive earlier than the candidate. Most steps it cannot, and proving that is what the MILP spends its time
on. This module settles most sub-problems with LPs, cheapest first, each step a proof or an improvement:

1. Own-dynamics bound (:func:`own_arrival_bound`): the earliest arrival step the vehicle's own envelope
   allows, ignoring the other vehicles (minimum speed relaxed: a relaxation, so a valid lower bound).
   The closed-form bound of planners/dmpc/reach_bounds.py excludes the first steps without a model; one
   small LP per step it leaves open settles the rest. Equal to the candidate's arrival: the candidate
   is optimal.
2. Candidate-anchored LPs (:func:`anchored_improvement`): the candidate's avoidance faces and
   minimum-speed sectors kept, the arrival step fixed, earliest first: the best plan of the candidate's
   combinatorial class (its "homotopy class" around the others). Reaching the bound: proven optimal.
3. Relaxation bound (:func:`relaxed_arrival_bound`): the sub-problem's LP relaxation with the arrival
   step fixed; infeasible for every step before the incumbent's: the incumbent is optimal.
4. Only then the MILP, with the arrival steps the bounds exclude removed and the best plan so far as its
   incumbent (planners/dmpc/subproblem.py).

Every LP solution is re-simulated and checked by the same numeric checks as a MILP solution before it is
used, so nothing here can make a plan infeasible; at worst the candidate is flown, as before.
"""
from __future__ import annotations

import numpy as np

from planners.dmpc.problem import FACES, Build, Traj, VehicleModel, VehVars, add_vehicle
from planners.dmpc.reach_bounds import goal_arrival_bound
from planners.milp.container import Budget, LpSession
from planners.milp.mip_start import extract


def own_arrival_bound(vm: VehicleModel, x0: np.ndarray, goal: np.ndarray, G_tol: float, H: int, tol: float,
                      budget: Budget, seed: int = 0, j_from: int | None = None) -> tuple[int, int, bool]:
    """(j, work, stopped): the smallest arrival step j < H that the vehicle's own constraints (dynamics,
    speed and force polygons, tightened terminal box; minimum speed relaxed) allow, or H when none does;
    work: the simplex iterations spent; stopped: an LP hit its budget (j is then no proven bound beyond
    that LP's step). j_from: no step below it is possible (the caller's proof); by default the closed-form
    bound of planners/dmpc/reach_bounds.py gives it, so the LPs solved are only those it leaves open."""
    if H <= 1:
        return H, 0, False
    if j_from is None:
        j_from = goal_arrival_bound(vm, x0, goal, G_tol, H - 1, tol)
        if j_from is None:
            return H, 0, False  # no step before H within the envelope: proven without a model
    bd = Build(tol=tol)
    vv = add_vehicle(bd, vm, x0, goal, G_tol, H - 1, input_weight=0.0, jmin=j_from)
    if vv is None:
        return H, 0, False  # the reach boxes already exclude every earlier step
    lp = LpSession(bd.milp, budget, seed, zero_cost=True)
    for j in sorted(vv.bcols):
        _, infeasible = lp.solve(*_arrival_bounds(vv, j))
        if not infeasible:  # feasible, or not proven infeasible within the budget: no bound beyond j
            return j, lp.work, lp.stopped > 0
    return H, lp.work, False


def _arrival_bounds(vv: VehVars, j: int) -> tuple[dict[int, float], dict[int, float]]:
    """Column bounds that fix the arrival step at j."""
    return ({c: float(i == j) for i, c in vv.bcols.items()}, {c: float(i == j) for i, c in vv.bcols.items()})


def anchored_improvement(bd: Build, vv: VehVars, start: np.ndarray, j_lo: int, j_hi: int,
                         lp: LpSession) -> Traj | None:
    """The earliest-arriving plan in [j_lo, j_hi) that keeps the candidate's avoidance faces and
    minimum-speed sectors (``start``, the candidate's MIP start, says which) on every interval still
    flown; None when there is none. Binaries of intervals after the new arrival are relaxed: those
    intervals are not flown, their rows are inactive. ``lp``: a session of bd's model."""
    fixed = {c: float(round(start[c])) for c in bd.fixed_bins}
    for j in range(j_lo, j_hi):
        if j not in vv.bcols:
            continue
        lb, ub = _arrival_bounds(vv, j)
        for c, val in fixed.items():
            # avoidance interval i is flown when i < j; a minimum-speed sector at step i holds for i <= j
            flown = bd.avoid_interval[c] < j if c in bd.avoid_interval else bd.speed_step[c] <= j
            if flown:
                lb[c] = ub[c] = val
        x, _ = lp.solve(lb, ub)
        if x is not None:
            return extract(bd, x)[0]
    return None


def relaxed_arrival_bound(vv: VehVars, j_lo: int, j_hi: int, lp: LpSession) -> int:
    """The smallest arrival step in [j_lo, j_hi) at which the sub-problem's LP relaxation (every binary
    continuous) is feasible, or j_hi when none is: then no plan arrives before j_hi."""
    for j in range(j_lo, j_hi):
        if j not in vv.bcols:
            continue
        _, infeasible = lp.solve(*_arrival_bounds(vv, j))
        if not infeasible:
            return j
    return j_hi


def localize(bd: Build, inc: Traj, radius: float, tol: float) -> int:
    """Restrict the MILP to a neighbourhood of the incumbent ``inc``: on every interval where inc keeps
    farther than ``radius`` x (L' + b) from another vehicle's exclusion box, only the faces inc satisfies
    stay allowed (the others' binaries fixed at 0). The binaries of intervals near a conflict stay free.
    Returns the number of binaries fixed. (A restriction: what it gives up is measured against full
    solves by tools/reproduce_paper.py --compare-to.)"""
    n = 0
    xs = inc.xs
    for rq, Lb, j, cols, faces in bd.avoid_groups:
        if j + 1 > inc.arrival:
            continue  # not flown by the incumbent: leave it to the MILP
        margins = []
        for f in faces:
            ax, sg = FACES[f]
            margins.append(min(sg * (xs[t, ax] - rq[t, ax]) - Lb[t] for t in (j, j + 1)))
        if max(margins) <= radius * Lb[j]:
            continue
        for c, mg in zip(cols, margins):
            if mg < -tol:
                bd.milp.ub[c] = 0.0
                n += 1
    return n
