"""One vehicle's DMPC sub-problem when its goal is beyond the horizon's reach: the trajectory MILP of
planners/dmpc/problem.py with an open terminal (planners/dmpc/terminal_sets.py): the plan ends on a lane of its route
(the current leg or the next), or arrives at the goal box when that is reachable. Also the MIP start and
the extraction for it, and the numeric checks every such plan passes.

Cost, in planner steps: arriving at step j costs j (as today); ending on lane o costs
H + 1 + (route left from the lane's along-track position a_H) / (V T) (planners/dmpc/routes/lanes.py), so a plan
that arrives within the horizon is always preferred, and along the route the plan makes as much
progress as it can: a detour costs the progress it loses. Secondary: lateral travel across the route's
leg, T sum_j |n . v_j|, at LATERAL_WEIGHT of a metre of progress (the speed polygon lets a plan fly
sideways along one of its faces at no loss of progress, and an arrival step is the same for many paths:
without it those detours are free), and sum |u| (input_weight) against speed oscillations.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from planners.dmpc.candidate import check_vehicle
from planners.dmpc.plumbing import Other, pair_separation
from planners.dmpc.problem import Build, Traj, VehicleModel, VehVars, add_vehicle
from planners.dmpc.routes.lanes import Lane, on_lane
from planners.dmpc.routes.route_avoidance import FACES8, add_avoidance8, check_pair8, pair_ok8
from planners.dmpc.terminal_sets import (
    Conflict,
    Ray,
    conflict_regions,
    exclusion_region,
    forward_speed,
    lane_end,
    snap_to_lane,
    speed_range,
)
from planners.milp.container import INF
from planners.milp.mip_start import start_vector


@dataclass
class RouteOther:
    """Another vehicle as a route sub-problem sees it: the time-indexed view (its plan, and past its end
    its continuation, on the grid; planners/dmpc/plumbing.py:Other), its continuation as a ray (None when its
    plan arrives and it leaves), and its model (the speed range of its continuations)."""

    other: Other
    ray: Ray | None
    vm: VehicleModel


@dataclass
class Schedule:
    """The ordering of lane option ``lane`` against another vehicle: its conflict region and the columns
    that pick 'p first' / 'p second' (None where it is settled or impossible)."""

    lane: int
    name: str
    conflict: Conflict
    cols: tuple[int | None, int | None]


@dataclass
class Terminal:
    """The open terminal of a route sub-problem: the lane options, their columns, the cost-to-go column
    and its scale (steps per m), and the orderings."""

    lanes: tuple[Lane, ...]
    lam: list[int]
    g: int
    kappa: float
    schedules: list[Schedule] = field(default_factory=list)
    avoid_groups: list = field(default_factory=list)  # planners/dmpc/routes/route_avoidance.py:localize8


@dataclass(frozen=True)
class Choice:
    """Which terminal a trajectory takes: a lane (index into the options) or an arrival at its last step."""

    lane: int | None

    @property
    def arrives(self) -> bool:
        return self.lane is None


# Cost of one metre of lateral travel (across the route's leg) relative to one metre of progress along
# it: an avoidance manoeuvre that saves delay is still flown, sideways drift that saves nothing is not.
LATERAL_WEIGHT = 0.2
# Cost (steps) per offset of a lane from its leg, to the right and to the left: a plan leaves its route only
# when that saves more delay than this, keeps right when either side would do, and comes back to the route
# when it no longer saves anything.
OFFSET_COST = 0.5
OFFSET_COST_LEFT = 0.75


def offset_cost(lane: Lane) -> float:
    """The terminal cost (steps) of ending on ``lane`` for its offset from the leg."""
    return (OFFSET_COST if lane.offset > 0 else OFFSET_COST_LEFT) * abs(lane.offset)


def cost_scale(vm: VehicleModel) -> float:
    """kappa (steps per m): one step at the vehicle's speed bound."""
    return 1.0 / (vm.limits.v_max_mps * vm.T_s)


def build(vm: VehicleModel, x0: np.ndarray, goal: np.ndarray, G_plan: float, G_arrive: float, H: int,
          lanes: tuple[Lane, ...], allow_arrival: bool, others: list[RouteOther], setup, input_weight: float,
          tol: float, t_s: float, ref: Lane, scheds: list[Schedule] | None = None, bd: Build | None = None
          ) -> tuple[Build, VehVars, Terminal]:
    """The route sub-problem at time t_s (s) over H steps: lane options ``lanes``, arrival at the goal
    box (G_plan, m) if ``allow_arrival``; orderings against the others' rays (leaving judged on G_arrive;
    ``scheds``: those of :func:`orderings` when already computed); lateral travel charged across the leg
    ``ref``. ``bd``: add the vehicle to this model (a joint problem of several) instead of a new one."""
    bd = Build(tol=tol) if bd is None else bd
    vv = add_vehicle(bd, vm, x0, goal, G_plan, H, jmax=H if allow_arrival else 0, input_weight=input_weight,
                     open_terminal=True)
    m = bd.milp
    kappa = cost_scale(vm)
    # lateral travel T sum_j |n . v_j| (m), at LATERAL_WEIGHT steps per m of progress: the polygon speed
    # bound lets a plan fly sideways at no cost in progress (along a face), this makes it pay
    tl = m.add_vars(H, 0.0, INF, cost=LATERAL_WEIGHT * kappa * vm.T_s)
    for sg in (1.0, -1.0):
        rows = np.repeat(np.arange(H), 3)
        cols = np.column_stack([tl, vv.xcols[1:, 2], vv.xcols[1:, 3]]).ravel()
        vals = np.tile([1.0, -sg * ref.n[0], -sg * ref.n[1]], H)
        m.add_rows(rows, cols, vals, 0.0, INF)
    lam = [int(c) for c in m.add_binaries(len(lanes))]
    for lane, c in zip(lanes, lam):
        m.cost[c] = H + 1 + kappa * lane.rest_m + offset_cost(lane)
    vv.open_cols = list(lam)
    cols = list(vv.bcols.values()) + lam
    m.add_row(cols, np.ones(len(cols)), lo=1.0, hi=1.0)
    g = int(m.add_vars(1, 0.0, INF, cost=1.0)[0])
    term = Terminal(lanes=lanes, lam=lam, g=g, kappa=kappa)
    rx, rv = vv.xcols[H, :2], vv.xcols[H, 2:]
    lo, hi = vv.lo[H], vv.hi[H]
    v_rad = vm.v_radius_mps
    s_fwd = forward_speed(vm)
    for lane, c in zip(lanes, lam):
        a_lo, a_hi = _range(lane.d, lo, hi) - lane.d @ lane.origin
        n_lo, n_hi = _range(lane.n, lo, hi) - lane.n @ lane.origin
        M1 = max(abs(n_lo), abs(n_hi)) + 1.0
        nO = float(lane.n @ lane.origin)
        m.add_row([rx[0], rx[1], c], [lane.n[0], lane.n[1], M1], hi=nO + M1)
        m.add_row([rx[0], rx[1], c], [lane.n[0], lane.n[1], -M1], lo=nO - M1)
        M2 = v_rad + 1.0
        m.add_row([rv[0], rv[1], c], [lane.n[0], lane.n[1], M2], hi=M2)
        m.add_row([rv[0], rv[1], c], [lane.n[0], lane.n[1], -M2], lo=-M2)
        M3 = s_fwd + v_rad + 1.0
        m.add_row([rv[0], rv[1], c], [lane.d[0], lane.d[1], -M3], lo=s_fwd - M3)
        # cost-to-go g >= kappa |length - a_H| where the lane is chosen
        dO = float(lane.d @ lane.origin)
        Mg = kappa * (max(abs(lane.length_m - a_lo), abs(lane.length_m - a_hi)) + 1.0)
        k = kappa
        m.add_row([g, rx[0], rx[1], c], [1.0, k * lane.d[0], k * lane.d[1], -Mg], lo=k * (lane.length_m + dO) - Mg)
        m.add_row([g, rx[0], rx[1], c], [1.0, -k * lane.d[0], -k * lane.d[1], -Mg], lo=-k * (lane.length_m + dO) - Mg)
    for o in others:
        Lb = o.other.Lb[np.minimum(np.arange(H + 1), len(o.other.Lb) - 1)]
        if o.other.rq.shape[0] >= min(H, o.other.T_q) + 1:
            add_avoidance8(bd, vv, Lb, o.other.rq, o.other.T_q, term.avoid_groups)
    if scheds is None:
        scheds = orderings(vm, lanes, others, setup, G_arrive, t_s + H * vm.T_s)
    a_rng = [tuple(_range(lane.d, lo, hi) - lane.d @ lane.origin) for lane in lanes]  # (a_lo, a_hi) per lane
    for sc0 in scheds:
        sc = Schedule(lane=sc0.lane, name=sc0.name, conflict=sc0.conflict, cols=(None, None))
        lane, c = lanes[sc.lane], lam[sc.lane]
        cols_ = _add_schedule(bd, vv, lane, c, sc.conflict, a_rng[sc.lane], (s_fwd, v_rad), tol)
        if cols_ is None:
            m.ub[c] = 0.0  # neither order is possible on this lane
            continue
        sc.cols = cols_
        term.schedules.append(sc)
    return bd, vv, term


def orderings(vm: VehicleModel, lanes: tuple[Lane, ...], others: list[RouteOther], setup, G_arrive: float,
              t_H: float, a_start: list[float] | None = None, memo: dict | None = None) -> list[Schedule]:
    """The conflict region of every lane option against every other vehicle's continuation that can come
    within its box E after the horizon's end t_H (s); see planners/dmpc/terminal_sets.py. a_start: per lane, the
    least along-track position the plan can end at (m; default none). memo: a dict the calls of one
    sub-problem share (the same ``others``): each other's continuation at t_H and its region E depend on
    the lane's direction only, the same for a leg and its offset lanes."""
    memo = {} if memo is None else memo
    out = []
    for i, lane in enumerate(lanes):
        a_end = lane_end(vm, lane, G_arrive)
        a0 = a_start[i] if a_start is not None else -np.inf
        d_key = lane.d.tobytes()
        seen, rays, thrs = [], [], []
        for o in others:
            if o.ray is None:
                continue
            key = (d_key, id(o), t_H)
            got = memo.get(key)
            if got is None:
                ray = o.ray.moved_to(t_H)
                beta = pair_separation(setup, vm, o.vm) + vm.margins.a[-1] + o.vm.margins.a[-1]
                got = memo[key] = (ray, *exclusion_region(beta, vm.T_s, lane.d, speed_range(vm), ray.d,
                                                          speed_range(o.vm)))
            seen.append(o)
            rays.append(got[0])
            thrs.append(got[2])
        if not seen:
            continue
        # (every region E has the eight faces of planners/dmpc/routes/route_avoidance.py: one call for all others)
        for o, q in zip(seen, conflict_regions(lane, rays, FACES8, thrs, a_end, a0)):
            if not q.empty:
                out.append(Schedule(lane=i, name=o.other.name, conflict=q, cols=(None, None)))
    return out


def _range(w: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """[min, max] of w . r over the box lo <= r <= hi."""
    return np.array([float(np.sum(np.minimum(w * lo, w * hi))), float(np.sum(np.maximum(w * lo, w * hi)))])


def _add_schedule(bd: Build, vv: VehVars, lane: Lane, lam: int, q: Conflict, a_rng, s_rng, tol: float):
    """Rows of 'p first' / 'p second' on this lane; returns their columns (None for a settled side), or
    None when neither order can hold. Both sides are monotone in (a*, s_p): the box corners decide."""
    m = bd.milp
    ca, cs, rhs = q.rows()
    (a_lo, a_hi), (s_lo, s_hi) = a_rng, s_rng
    at_hi = ca * a_hi + cs * s_hi - rhs
    at_lo = ca * a_lo + cs * s_lo - rhs
    if bool(np.all(at_lo >= 0.0)) or bool(np.all(at_hi <= 0.0)):
        return (None, None)  # settled for every reachable terminal state on this lane
    first_possible = bool(np.all(at_hi >= -tol))
    second_possible = bool(np.all(at_lo <= tol))
    if not (first_possible or second_possible):
        return None
    H = vv.H
    rx, rv = vv.xcols[H, :2], vv.xcols[H, 2:]
    dO = float(lane.d @ lane.origin)
    # big-M over every value the columns can take, on the lane or not (speed along d in +-V_radius)
    v_rad = vv.vm.v_radius_mps
    val_lo = ca * a_lo + np.minimum(cs * -v_rad, cs * v_rad) - rhs
    val_hi = ca * a_hi + np.maximum(cs * -v_rad, cs * v_rad) - rhs
    out = []
    both = first_possible and second_possible
    zs = [int(z) for z in m.add_binaries(2)] if both else [lam, lam]
    for side, z, ok in ((1.0, zs[0], first_possible), (-1.0, zs[1], second_possible)):
        if not ok:
            out.append(None)
            continue
        for k in range(len(rhs)):
            # side * (ca a* + cs s_p - rhs) >= -M (1 - z), a* = d . r_H - d . O, s_p = d . v_H
            M = max(0.0, -(side * val_lo[k] if side > 0 else side * val_hi[k])) + 1.0
            cols = [rx[0], rx[1], rv[0], rv[1], z]
            vals = [side * ca[k] * lane.d[0], side * ca[k] * lane.d[1], side * cs[k] * lane.d[0],
                    side * cs[k] * lane.d[1], -M]
            row = m.n_rows
            m.add_row(cols, vals, lo=side * (rhs[k] + ca[k] * dO) - M)
            if both:
                bd.row_bin[row] = z
        out.append(z if both else None)
    if both:
        m.add_row([zs[0], zs[1], lam], [1.0, 1.0, -1.0], lo=0.0)
        bd.groups.append(list(zs))
        bd.fixed_bins.extend(zs)
    return tuple(out)


def lane_of(lanes: tuple[Lane, ...], tr: Traj, tol: float) -> int | None:
    """The lane option whose terminal set tr's last state is in (None: none)."""
    x = tr.xs[tr.arrival]
    for i, lane in enumerate(lanes):
        if on_lane(lane, x[:2], x[2:], tol):
            return i
    return None


def start(bd: Build, vv: VehVars, term: Terminal, tr: Traj, choice: Choice) -> np.ndarray | None:
    """A full MIP start from trajectory tr taking terminal ``choice`` (None if it does not fit)."""
    saved = vv.bcols
    if not choice.arrives:
        if tr.arrival != vv.H:
            return None
        vv.bcols = {vv.H: term.lam[choice.lane]}  # (start_vector sets the chosen terminal column)
    try:
        x = start_vector(bd, [tr])
    finally:
        vv.bcols = saved
    if x is None:
        return None
    if not choice.arrives:
        lane = term.lanes[choice.lane]
        x[term.g] = term.kappa * abs(lane.length_m - lane.along(tr.xs[vv.H, :2]))
    return x


def extract(bd: Build, vv: VehVars, term: Terminal, x: np.ndarray) -> tuple[Traj, Choice]:
    """The trajectory of a solution and its terminal; a lane plan is put on its lane exactly."""
    from planners.model.linear_model import simulate

    best = max(((x[c], j) for j, c in vv.bcols.items()), default=(-1.0, None))
    best_lane = max(((x[c], i) for i, c in enumerate(term.lam)), default=(-1.0, None))
    if best[0] > 0.5 and best[0] >= best_lane[0]:
        n = int(best[1])
        us = x[vv.ucols[:n].ravel()].reshape(n, 2)
        return Traj(xs=simulate(vv.x0, us, vv.vm.T_s), us=us), Choice(None)
    i = int(best_lane[1])
    us = x[vv.ucols.ravel()].reshape(vv.H, 2)
    tr = Traj(xs=simulate(vv.x0, us, vv.vm.T_s), us=us)
    return snap_to_lane(vv.vm, tr, term.lanes[i]), Choice(i)


def _at(arr: np.ndarray, idx: np.ndarray) -> np.ndarray:
    """Margins at steps idx (saturating, as planners/model/margins.py:Margins.a_at)."""
    return arr[np.minimum(idx, len(arr) - 1)]


def _own_ok(vm: VehicleModel, tr: Traj, goal: np.ndarray, G_tol: float, tol: float) -> bool:
    """planners/dmpc/candidate.py:check_vehicle finds nothing (the same comparisons, vectorised: it runs on every
    candidate of every step)."""
    lim, mg = vm.limits, vm.margins
    n = tr.arrival
    j = np.arange(1, n + 1)
    air = tr.xs[1:, 2:] - vm.wind
    if np.any(np.max(air @ vm.G.T, axis=1) > lim.v_max_mps - _at(mg.c, j) + tol):
        return False
    if vm.G_in is not None and np.any(np.max(air @ vm.G_in.T, axis=1) < lim.v_min_mps + _at(mg.c, j) - tol):
        return False
    if np.any(np.max(tr.us @ vm.G.T, axis=1) > lim.f_max_mps2 - _at(mg.d, j - 1) + tol):
        return False
    return float(np.max(np.abs(tr.xs[n, :2] - goal))) <= G_tol - mg.a_at(n) + tol


def check(vm: VehicleModel, tr: Traj, choice: Choice, lanes: tuple[Lane, ...], schedules: list[Schedule],
          goal: np.ndarray, G_plan: float, others: list[RouteOther], tol: float) -> list[str]:
    """Violations (text) of every constraint of the route sub-problem by tr with terminal ``choice``
    (lane options ``lanes``, orderings ``schedules`` from :func:`orderings`)."""
    n = tr.arrival
    xN = tr.xs[n]
    g = goal if choice.arrives else xN[:2]
    out = [] if _own_ok(vm, tr, g, G_plan, tol) else check_vehicle(vm, tr, g, G_plan, tol)
    if not choice.arrives:
        lane = lanes[choice.lane]
        if not on_lane(lane, xN[:2], xN[2:], tol):
            out.append(f"terminal lane {lane.index}: cross-track {lane.cross(xN[:2]):.4g} m, "
                       f"cross speed {float(lane.n @ xN[2:]):.4g} m/s")
        if float(lane.d @ xN[2:]) < forward_speed(vm) - tol:
            out.append(f"terminal speed along lane {lane.index}: {float(lane.d @ xN[2:]):.4g} m/s")
        a_star, s_p = lane.along(xN[:2]), float(lane.d @ xN[2:])
        for sc in schedules:
            if sc.lane != choice.lane:
                continue
            first, second = sc.conflict.margins(a_star, s_p)
            if max(first, second) < -tol:
                out.append(f"vs {sc.name}: continuations cross (first {first:.4g}, second {second:.4g})")
    for o in others:
        if not pair_ok8(tr, o.other.rq, o.other.T_q, o.other.Lb, tol):
            out += [f"vs {o.other.name}: {msg}" for msg in check_pair8(tr, o.other.rq, o.other.T_q, o.other.Lb, tol)]
    return out


def objective(bd: Build, x: np.ndarray) -> float:
    """The MILP objective (steps) at column vector x."""
    return float(np.dot(np.asarray(bd.milp.cost, float), x))

