"""Closed-form bounds on what one vehicle's own envelope allows: no LP, no model.

Every plan obeys the ZOH chord r_j - r_0 = T (v_0/2 + v_1 + .. + v_{j-1} + v_j/2) (m), its speed polygon
(less the margin c(j), about the wind) and its force polygon (less d(j)). Projected on a direction, each
v_j is at most the speed polygon's support there and at most v_0's projection plus what the force
polygon's vertex radius adds up to by step j, so the projected position at step j has a bound in closed
form. These bounds are relaxations (the minimum speed and every other vehicle ignored): an arrival step
they exclude is excluded for every plan, and the LPs of planners/dmpc/anchored.py start where they end.
"""
from __future__ import annotations

import numpy as np

from planners.dmpc.problem import VehicleModel, reach_boxes
from planners.dmpc.routes.lanes import Lane


def unit_vertices(n: int) -> np.ndarray:
    """Vertices (n, 2) of {G v <= 1} for G = planners.model.linear_model.polygon(n): between consecutive
    normals, at radius 1 / cos(pi / n) (closed form of planners/model/linear_model.py:polygon_vertices)."""
    ang = (2.0 * np.arange(n) + 1.0) * np.pi / n
    return np.column_stack([np.cos(ang), np.sin(ang)]) / np.cos(np.pi / n)


def speed_sums(vm: VehicleModel, x0: np.ndarray, lane: Lane, H: int):
    """For the lambdas of :func:`progress_bound`: w (k, 2), and per step j = 1..H the bound m_j(w) on
    w . v_j (k, H) from the speed polygon (less c(j), about the wind) and the force polygon's reach."""
    T, mg, lim = vm.T_s, vm.margins, vm.limits
    d, n = lane.d, lane.n
    steps = np.arange(H + 1)
    # the least bound has w along a face normal g of the speed polygon: lambda = -(d x g) / (n x g)
    G = vm.G
    front = G[G @ d > 1e-9]
    lam_f = -(d[0] * front[:, 1] - d[1] * front[:, 0]) / (n[0] * front[:, 1] - n[1] * front[:, 0])
    lam = np.concatenate([np.linspace(-1.0, 1.0, 21), lam_f[np.abs(lam_f) <= 3.0]])
    w = d[None, :] + lam[:, None] * n[None, :]  # (k, 2)
    sup1 = np.max(w @ unit_vertices(G.shape[0]).T, axis=1)  # the speed polygon scales with its bound
    v0 = np.asarray(x0[2:], float)
    f_rad = (lim.f_max_mps2 - mg.d[np.minimum(steps[:H], len(mg.d) - 1)]) / np.cos(np.pi / G.shape[0])
    reach = T * np.cumsum(f_rad)  # |v_j - v_0| <= reach[j - 1]
    vb = lim.v_max_mps - mg.c[np.minimum(steps[1:], len(mg.c) - 1)]
    m = np.minimum(sup1[:, None] * vb[None, :] + (w @ vm.wind)[:, None],
                   (w @ v0)[:, None] + np.linalg.norm(w, axis=1)[:, None] * reach[None, :])
    return lam, w, m


def progress_bound(vm: VehicleModel, x0: np.ndarray, lane: Lane, H: int) -> float:
    """Largest along-track position (m) on ``lane`` any plan ending on it can have at step H.

    Positions follow the ZOH chord, r_H - r_0 = T (v_0/2 + v_1 + .. + v_{H-1} + v_H/2), and the plan must
    end on the lane: n . (r_H - r_0) = -cross(r_0), v_H = s d. For any lambda, with w = d + lambda n,
    d . (r_H - r_0) = w . (r_H - r_0) + lambda cross(r_0), and w . v_j is at most the speed polygon's
    support in w (less c(j), about the wind) and at most w . v_0 + |w| T sum_{i<j} F_rad(i) (the force
    polygon's vertex radius less d(i)); w . v_H = s <= the largest speed along d. Every lambda gives an
    upper bound (a Lagrangian one); the least over the lambdas that put w along a face normal (where the
    least one lies when the force bound does not bind) and a grid is taken. (Without the lambda term the
    bound would allow flying along a polygon vertex that is faster than the lane's direction.)"""
    return progress_bounds(vm, x0, (lane,), H)[0]


def progress_bounds(vm: VehicleModel, x0: np.ndarray, lanes, H: int) -> list[float]:
    """:func:`progress_bound` of each of ``lanes`` (m). Everything but the lane's along- and cross-track
    coordinates of x0 depends on its direction only, so parallel lanes (a leg and its offsets) share it:
    the same floats as one call per lane, at a third of the cost for a leg with four offsets."""
    v0 = np.asarray(x0[2:], float)
    shared: dict[bytes, tuple] = {}
    out = []
    for lane in lanes:
        d = lane.d
        key = d.tobytes()
        if key not in shared:
            lam, w, m = speed_sums(vm, x0, lane, H)
            gd = vm.G @ d
            ok = gd > 1e-12
            s_max = float(np.min((vm.limits.v_max_mps - vm.margins.c_at(H) + vm.G[ok] @ vm.wind) / gd[ok]))
            s_max = min(s_max, float(np.max(m[:, H - 1])))
            shared[key] = (lam, (w @ v0) / 2.0 + np.sum(m[:, :H - 1], axis=1) + s_max / 2.0)
        lam, tot = shared[key]
        out.append(float(np.min(lane.along(x0[:2]) + vm.T_s * tot + lam * lane.cross(x0[:2]))))
    return out


def arrival_bound(vm: VehicleModel, x0: np.ndarray, goal: np.ndarray, G: float, lane: Lane, H: int,
                  tol: float = 0.0) -> int | None:
    """The earliest step j <= H at which the goal box (G - a(j), m) can be reached (a lower bound on any
    plan's arrival; the goal lies on ``lane``), or None. The bound of :func:`progress_bound` with the
    plan's end anywhere in the box: along-track it must reach the box's near corner d . (g - O) - (G -
    a(j)) |d|_1, across the lane it may end within (G - a(j)) |n|_1 of it, at any velocity. A step is
    excluded only when it misses by more than ``tol`` (m)."""
    lam, w, m = speed_sums(vm, x0, lane, H)
    d, n = lane.d, lane.n
    v0 = np.asarray(x0[2:], float)
    # w . (r_j - r_0) <= T (w . v_0 / 2 + m_1 + .. + m_{j-1} + m_j / 2)
    csum = np.cumsum(m, axis=1)
    tot = (w @ v0)[:, None] / 2.0 + csum - m / 2.0  # (k, H): column j-1 for step j
    cross0 = lane.cross(x0[:2])
    a = np.array([vm.margins.a_at(j) for j in range(1, H + 1)])
    e = np.maximum(G - a, 0.0)
    lat = e[None, :] * float(np.sum(np.abs(n)))
    # d . dr = w . dr - lambda n . dr, n . dr in [-lat - cross0, lat - cross0]
    ub = lane.along(x0[:2]) + vm.T_s * tot + np.abs(lam)[:, None] * lat + lam[:, None] * cross0
    need = lane.along(goal) - e * float(np.sum(np.abs(d)))
    ok = (np.min(ub, axis=0) >= need - tol - 1e-9) & (e > 0)
    idx = np.nonzero(ok)[0]
    return int(idx[0]) + 1 if idx.size else None


def earliest_arrival(vm: VehicleModel, x0: np.ndarray, goal: np.ndarray, G: float, H: int,
                     tol: float = 0.0) -> int | None:
    """The first arrival step <= H the reach boxes allow (a lower bound on any plan's), or None; a step is
    excluded only when it misses by more than ``tol`` (m)."""
    lo, hi = reach_boxes(vm, x0, H)
    a = vm.margins.a
    gt = (G - a[np.minimum(np.arange(1, H + 1), len(a) - 1)])[:, None]  # (H, 1): steps 1..H
    g = np.asarray(goal, float)[None, :]
    # (the comparisons of one step at a time, for every step at once: the same floats)
    ok = (gt[:, 0] > 0) & np.all(lo[1:H + 1] <= g + gt + tol, axis=1) & np.all(hi[1:H + 1] >= g - gt - tol, axis=1)
    idx = np.nonzero(ok)[0]
    return int(idx[0]) + 1 if idx.size else None


def goal_arrival_bound(vm: VehicleModel, x0: np.ndarray, goal: np.ndarray, G: float, H: int,
                       tol: float = 0.0) -> int | None:
    """The first arrival step <= H (at the goal box of half-width G - a(j), m) that neither the reach
    boxes nor :func:`arrival_bound` on the line from the vehicle to its goal exclude, or None when they
    exclude every step up to H. ``tol`` (m): the pruning tolerance of the model the LPs solve
    (planners/dmpc/problem.py:Build.tol). That model widens its reach boxes by tol and compares with tol more,
    so both bounds here allow a miss of 2 tol: a step lost to rounding alone is never excluded."""
    j0 = earliest_arrival(vm, x0, goal, G, H, 2.0 * tol)
    if j0 is None:
        return None
    r0 = np.asarray(x0[:2], float)
    gap = np.asarray(goal, float) - r0
    dist = float(np.hypot(*gap))
    if dist < 1e-9:
        return j0  # at the goal already: no direction to project on
    lane = Lane(index=0, origin=r0, d=gap / dist, length_m=dist, rest_m=0.0, final=True)
    jb = arrival_bound(vm, x0, goal, G, lane, H, 2.0 * tol)
    return None if jb is None else max(j0, jb)
