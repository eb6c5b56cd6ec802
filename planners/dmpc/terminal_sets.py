"""A safe terminal set for goals beyond the horizon's reach: the plan ends on a lane of its route and
continues on it at constant velocity, ordered against the other vehicles' continuations.

Receding-horizon planning keeps its guarantee when every plan ends in a set from which the vehicle can
go on forever without breaking a constraint (Schouwenaars, How and Feron: plans ending in loiter circles).
A loiter is that set for one aircraft; for several it must also stay clear of the others' loiters for
ever. With this planner's force bound (the along-track authority, isotropic: 0.78 m/s^2 for a C172) a
loiter circle is 7-9 km across, as large as the horizon's reach, and five of them cannot be kept apart
near a crossing. The set used here is the one traffic uses: straight on along the route.

**Terminal set.** A plan of H >= 3 steps ends on lane o (a leg of its route, or a lane parallel to one:
planners/dmpc/routes/lanes.py) flying along it:

    n_o . (r_H - O_o) = 0,    n_o . v_H = 0,    d_o . v_H >= s_fwd > 0

(n_o the lane's normal, d_o its direction, O_o its origin). Its **continuation** is u = 0 from step H on:
r(t) = r_H + v_H (t - t_H), on the lane at the speed s = d_o . v_H for ever (or until the vehicle reaches
its goal box and leaves the problem, below).

**The candidate continues it.** The candidate at the next step is the plan shifted by one step, plus the
deadbeat correction K L_K^j e of the measured error e, plus one step of the continuation. Since L_K^2 = 0
the correction has died out by step 2 (planners/model/margins.py), so for H >= 3 the candidate's states from
step 2 on are the old plan's and its continuation's *exactly*, whatever the disturbance. Hence:

* the lane rows need no tightening (margin 0): the candidate's terminal state is the old continuation's
  state one step on, on the lane with the same velocity;
* speed and minimum speed hold on the appended step with the old v_H, and c(j) is constant for j >= 2;
  the force row holds with u = 0 <= F - d(j);
* the candidate's continuation is the old continuation, so every statement about continuations below
  carries over from one step to the next unchanged.

**Against another vehicle q.** p's sub-problem meets q's plan (made this step, or one step or more old)
in three time ranges. Up to p's horizon end t_H the sampled interval avoidance applies (with the eight
faces of planners/dmpc/routes/route_avoidance.py), against q's plan and past its end against q's continuation
samples, with the usual margins
Lb(j) = L' + a_p(j) + a_q(j + age). After t_H both fly their continuations, straight lines, and the pair
must stay clear *for ever*; that is the ordering condition S:

    S:  for every t >= t_H, Delta(t) = r_p(t) - r_q(t) is outside the open region
        E = { D : n_f . D < theta_f for each face f },   theta_f = beta |n_f|_1 + T max(0, -min n_f . Dv)

over the eight faces n_f of planners/dmpc/routes/route_avoidance.py (the box's four and four diagonals), with
beta = L'_pq + a_p(inf) + a_q(inf) (L' of planners/model/margins.py:sampled_separation, a(inf) the saturated
position margin a(2)) and the minimum over every relative velocity Dv = s_p d_p - s_q d_q the two
continuations can have (speeds in [s_fwd, V_radius] of each vehicle). Why these numbers: the sampled
avoidance that will check every future step of the continuations wants, on each interval
[t_i, t_i + T], one face with n_f . Delta >= (L' + b) |n_f|_1 at BOTH ends. Over one step n_f . Delta
changes by T n_f . Dv, so n_f . Delta(t_i) >= theta_f gives the face at both ends; a point outside E
satisfies one of these, and beta >= L' + a_p(j) + a_q(j + age) for every j because a saturates. So S at
every t >= t_H implies the sampled check of every later step of the continuations, which is what the
candidates of all later steps need; continuous-time separation >= L follows as for any sampled interval.
(With the box's four faces only, a pair closing fast on a diagonal would need the whole step of
relative motion as extra margin on both axes; a diagonal face needs none across it.)

**S as rows.** Write p's continuation by its along-track position a = d_p . (r - O_p) on its lane and
q's by the distance nu >= 0 it has flown along its ray since t_H. Delta is affine in (a, nu) and E is
convex, so the conflict region Q = {(a, nu): Delta in closure(E), nu >= 0} is a convex polygon in the
(a, nu) plane (cut at a >= the least a* p can reach: its continuation never goes back). The pair's
continuations trace the ray (a* + s_p tau, s_q tau), tau >= 0, a* = p's along-track position
at t_H. A line misses a convex polygon iff all its vertices lie on one side (and its recession
directions point to that side), so, with kappa_v = nu_v / s_q (q's speed s_q is known in p's problem):

    p first:   a* + kappa_v s_p >= a_v   for every vertex (a_v, nu_v),   s_p r_nu - s_q r_a >= 0 per ray r
    p second:  a* + kappa_v s_p <= a_v   for every vertex,                s_p r_nu - s_q r_a <= 0 per ray

linear in p's variables (a*, s_p): one binary per pair and lane chooses the order, none where the
reachable (a*, s_p) box settles it (both sides are monotone in a* and s_p, so the box's corners decide).
The characterisation is exact, so q's S (imposed in q's problem against p's continuation, the same region
seen from q: -E) is p's S: the candidate of whichever vehicle solves later meets it.

**Leaving.** A vehicle on its final lane reaches the goal box G: its continuation passes through the goal,
and if its sample spacing V_radius T is at most 2 (G - a(inf)) / max(|d_x|, |d_y|) some sample lies in the
box (to the disturbance margin), so it has left the problem, at the latest, where the continuation
crosses the box's far edge: at along-track distance G / max(|d_x|, |d_y|) past the goal. Q is cut there
(a <= a_end for p, nu <= nu_end for q); a vehicle that leaves is removed from the world, which is why the
ordering need not hold beyond. Both views use the same rule and the same region (E seen from q is -E),
so they agree.

Numbers: a route plan's terminal state is put on its lane exactly (:func:`snap_to_lane`, a deadbeat
correction of the last two inputs across the lane, of the size of the LP tolerance), so continuations
do not drift off their lanes over hundreds of kilometres.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from planners.dmpc.problem import Traj, VehicleModel
from planners.dmpc.routes.lanes import Lane
from planners.model.linear_model import simulate

# Relative tolerance of the 2-D polygon geometry (vertex feasibility, parallel rows).
_GEOM_EPS = 1e-9


def forward_speed(vm: VehicleModel) -> float:
    """s_fwd (m/s): the least speed along the lane a continuation may have: the ground speed a fixed-wing
    vehicle has anyway, V_min - |w| (and 10 % of V in a wind stronger than V_min, so that a continuation
    always moves on and leaves at its goal)."""
    return float(max(vm.limits.v_min_mps - np.linalg.norm(vm.wind), 0.1 * vm.limits.v_max_mps))


def speed_range(vm: VehicleModel) -> tuple[float, float]:
    """[s_fwd, V_radius] (m/s): every speed a continuation of this vehicle can have."""
    return forward_speed(vm), float(vm.v_radius_mps)


@dataclass(frozen=True)
class Ray:
    """A continuation seen from another vehicle's problem: at time t_s (s) at r (2,) m, velocity v (2,)
    m/s; leave_m: distance along v from r (m) beyond which the vehicle has left at its goal (inf: never)."""

    t_s: float
    r: np.ndarray
    v: np.ndarray
    leave_m: float
    speed: float = field(init=False)  # |v| (m/s), read for every lane and other vehicle of a sub-problem

    def __post_init__(self) -> None:
        object.__setattr__(self, "speed", float(np.linalg.norm(self.v)))

    @property
    def d(self) -> np.ndarray:
        return self.v / self.speed

    def moved_to(self, t_s: float) -> Ray:
        """The same continuation at a later time t_s (s)."""
        dt = t_s - self.t_s
        return Ray(t_s, self.r + self.v * dt, self.v, self.leave_m - self.speed * dt)


def leave_distance(vm: VehicleModel, d: np.ndarray, G_tol: float) -> float:
    """Along-track distance (m) past the goal at which a continuation through the goal has surely left
    (inf when the sample spacing could jump over the box); see the module doc."""
    dmax = float(np.max(np.abs(d)))
    if vm.v_radius_mps * vm.T_s > 2.0 * (G_tol - vm.margins.a[-1]) / dmax:
        return math.inf
    return G_tol / dmax


def ray_of(vm: VehicleModel, t_end_s: float, x_end: np.ndarray, goal: np.ndarray, G_tol: float,
           tol: float) -> Ray:
    """The continuation of a plan ending at t_end_s in state x_end (4,): it leaves at its goal when it
    passes through it (to tol, m)."""
    r, v = np.asarray(x_end[:2], float), np.asarray(x_end[2:], float)
    s = float(np.linalg.norm(v))
    leave = math.inf
    if s > 0:
        d = v / s
        g = np.asarray(goal, float) - r
        if abs(d[0] * g[1] - d[1] * g[0]) <= tol and d @ g > -G_tol:
            extra = leave_distance(vm, d, G_tol)
            leave = float(d @ g) + extra if math.isfinite(extra) else math.inf
    return Ray(float(t_end_s), r, v, leave)


def lane_end(vm: VehicleModel, lane: Lane, G_tol: float) -> float:
    """a_end (m): along-track position on the lane beyond which the vehicle has left (inf unless the lane
    runs through the goal: the final leg itself, not a lane offset from it)."""
    if not lane.final or lane.offset:
        return math.inf
    extra = leave_distance(vm, lane.d, G_tol)
    return lane.length_m + extra if math.isfinite(extra) else math.inf


def exclusion_region(beta: float, T_s: float, d_p: np.ndarray, rng_p: tuple[float, float], d_q: np.ndarray,
                     rng_q: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
    """(normals (8, 2), thresholds (8,)) of the region E = {D : n_f . D < theta_f for every face f} around
    D = r_p - r_q that the continuations must keep out of, over the eight faces of
    planners/dmpc/routes/route_avoidance.py: theta_f = beta |n_f|_1 + T max(0, -min n_f . Dv) (m), the minimum over
    the relative velocities Dv = s_p d_p - s_q d_q of speeds in rng_p, rng_q (m/s)."""
    from planners.dmpc.routes.route_avoidance import FACES8, NORM1

    a = FACES8 @ d_p
    b = FACES8 @ d_q
    dv_min = np.minimum(rng_p[0] * a, rng_p[1] * a) - np.maximum(rng_q[0] * b, rng_q[1] * b)
    return FACES8, beta * NORM1 + T_s * np.maximum(0.0, -dv_min)


def region_extent(normals: np.ndarray, thr: np.ndarray, u: np.ndarray) -> float:
    """max of u . D over the region E = {n_f . D <= theta_f} (m): how far across direction u it reaches."""
    i, j = np.triu_indices(len(thr), 1)
    A = normals
    det = A[i, 0] * A[j, 1] - A[i, 1] * A[j, 0]
    ok = np.abs(det) > _GEOM_EPS
    i, j, det = i[ok], j[ok], det[ok]
    z = np.column_stack([(thr[i] * A[j, 1] - thr[j] * A[i, 1]) / det, (A[i, 0] * thr[j] - A[j, 0] * thr[i]) / det])
    z = z[np.all(z @ A.T <= thr + 1e-9 * (1.0 + np.max(np.abs(thr))), axis=1)]
    return float(np.max(z @ u))


def reciprocal_width(vm: VehicleModel, beta: float, n_dir: int = 91) -> float:
    """The widest (over headings) reach of E across the line of two vehicles like ``vm`` on reciprocal
    lanes (m): the lateral distance at which one of them passes the other for ever. The expansions of the
    faces the closing motion runs against make it more than beta |n|_1 / |n|_2."""
    rng = speed_range(vm)
    w = 0.0
    for th in np.linspace(0.0, np.pi / 2, n_dir):
        d = np.array([np.sin(th), np.cos(th)])
        nrm, thr = exclusion_region(beta, vm.T_s, d, rng, -d, rng)
        w = max(w, region_extent(nrm, thr, np.array([d[1], -d[0]])))
    return w


@dataclass(frozen=True)
class Conflict:
    """The conflict region Q of a lane against a ray, in (a, nu): vertices (k, 2) and recession
    directions (m, 2); empty when the continuations can never come within E."""

    vertices: np.ndarray
    rays: np.ndarray
    s_q: float

    @property
    def empty(self) -> bool:
        return self.vertices.shape[0] == 0

    def rows(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Each condition as coef_a * a* + coef_s * s_p - rhs, to be >= 0 for 'p first' and <= 0 for
        'p second': (coef_a, coef_s, rhs) arrays (read-only: the candidate's check, the ordering caps and
        the model all read them, so they are built once)."""
        return self._rows

    @cached_property
    def _rows(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        ca = np.concatenate([np.ones(len(self.vertices)), np.zeros(len(self.rays))])
        cs = np.concatenate([self.vertices[:, 1] / self.s_q, self.rays[:, 1]])
        rhs = np.concatenate([self.vertices[:, 0], self.s_q * self.rays[:, 0]])
        for a in (ca, cs, rhs):
            a.setflags(write=False)
        return ca, cs, rhs

    def margins(self, a_star: float, s_p: float) -> tuple[float, float]:
        """(how far 'p first' holds, how far 'p second' holds) at (a*, s_p): >= 0 holds (vertex rows in
        m, recession rows in m/s)."""
        ca, cs, rhs = self.rows()
        val = ca * a_star + cs * s_p - rhs  # vertex rows in m, recession rows in m/s
        return float(np.min(val, initial=np.inf)), float(np.min(-val, initial=np.inf))


def conflict_region(lane: Lane, ray: Ray, normals: np.ndarray, thr: np.ndarray, a_end: float,
                    a_start: float = -math.inf) -> Conflict:
    """Q for p on ``lane`` (its continuation from the time of ``ray``) against q's ``ray``, region E of
    :func:`exclusion_region` (normals, thresholds), p leaving beyond a_end and q beyond ray.leave_m (m,
    inf: never). a_start: p's continuation starts at a* >= a_start and only moves on, so Q is cut there
    too (the condition is unchanged)."""
    return conflict_regions(lane, [ray], normals, [thr], a_end, a_start)[0]


_NO_RAYS = np.zeros((0, 2))
_NO_RAYS.setflags(write=False)
# The lines of Q besides E's faces, in this order: nu >= 0, nu <= leave, a <= a_end, a >= a_start.
_BOUND_ROWS = np.array([[0.0, -1.0], [0.0, 1.0], [1.0, 0.0], [-1.0, 0.0]])
_BOUND_ROWS.setflags(write=False)


def conflict_regions(lane: Lane, rays, normals: np.ndarray, thrs, a_end: float,
                     a_start: float = -math.inf) -> list[Conflict]:
    """:func:`conflict_region` of ``lane`` against each of ``rays`` (regions E with the same ``normals``,
    E's faces as :func:`exclusion_region` gives them, and thresholds ``thrs``), for all rays at once: one
    orderings call per lane, not per lane and other vehicle. Every product is written out elementwise
    (none goes through a BLAS), so the vertices are the same floats on every machine."""
    K = len(rays)
    if K == 0:
        return []
    n_f = normals.shape[0]
    n = n_f + len(_BOUND_ROWS)
    A = np.zeros((K, n, 2))
    A[:, n_f:] = _BOUND_ROWS
    b = np.zeros((K, n))
    live = np.zeros((K, n), bool)
    live[:, n_f] = True
    if math.isfinite(a_end):
        live[:, n_f + 2] = True
        b[:, n_f + 2] = a_end
    if math.isfinite(a_start):
        live[:, n_f + 3] = True
        b[:, n_f + 3] = -a_start
    # one row per face of E in (a*, s_q): the faces parallel to both motions are constants. Products with
    # E's faces (entries 0 and +-1: exact products, one rounding in the sum) are written out, which gives
    # the floats of a matrix product whatever the BLAS, for every ray at once.
    N0, N1 = normals[:, 0], normals[:, 1]
    d_p = lane.d
    rows_p = N0 * d_p[0] + N1 * d_p[1]
    speed = np.array([ray.speed for ray in rays])
    D = np.array([ray.v for ray in rays]) / speed[:, None]  # (Ray.d, for every ray at once)
    C = lane.origin - np.array([ray.r for ray in rays])
    leave = np.array([ray.leave_m for ray in rays])
    thr = np.asarray(thrs, float)
    rows_q = -(D[:, :1] * N0 + D[:, 1:] * N1)
    n_c = C[:, :1] * N0 + C[:, 1:] * N1
    flat = np.maximum(np.abs(rows_p), np.abs(rows_q)) < _GEOM_EPS
    A[:, :n_f, 0] = rows_p
    A[:, :n_f, 1] = rows_q
    b[:, :n_f] = thr - n_c
    live[:, :n_f] = ~flat
    fin = np.isfinite(leave)
    live[:, n_f + 1] = fin
    b[:, n_f + 1] = np.where(fin, leave, 0.0)
    scale = 1.0 + np.max(np.abs(b), axis=1)  # (the lines left out have b = 0)
    # every pair of boundary lines, intersected in closed form (Cramer's rule); keep the feasible points
    i, j = np.triu_indices(n, 1)  # (once per lane now, not per lane and other vehicle)
    det = A[:, i, 0] * A[:, j, 1] - A[:, i, 1] * A[:, j, 0]
    ok = live[:, i] & live[:, j] & (np.abs(det) >= _GEOM_EPS)
    with np.errstate(divide="ignore", invalid="ignore"):
        z = np.stack([(b[:, i] * A[:, j, 1] - b[:, j] * A[:, i, 1]) / det,
                      (A[:, i, 0] * b[:, j] - A[:, j, 0] * b[:, i]) / det], axis=2)  # (K, pairs, 2)
        za = z[:, :, None, 0] * A[:, None, :, 0] + z[:, :, None, 1] * A[:, None, :, 1]  # each against each line
        keys = np.round(z / (_GEOM_EPS * scale)[:, None, None])
    inside = ok & np.all((za <= b[:, None, :] + (_GEOM_EPS * scale)[:, None, None]) | ~live[:, None, :], axis=2)
    # a flat face that holds for ever, or q gone already: no conflict
    inside &= ~(np.any(flat & (n_c >= thr), axis=1) | (leave < 0))[:, None]
    may_recede = ~live[:, n_f + 1:].all(axis=1) & inside.any(axis=1)  # unbounded, not empty
    if math.isfinite(a_end) and math.isfinite(a_start):
        # a recession direction then has |x| <= _GEOM_EPS (the two bounds on a), so a line with a
        # nu-coefficient above 1e-6 (and an a-coefficient of at most 2) has r . A_l > _GEOM_EPS: there is none
        may_recede &= ~np.any(live[:, :n_f] & (rows_q > 1e-6), axis=1)
    rec_k = np.nonzero(may_recede)[0]
    rec = dict(zip(rec_k.tolist(), _recessions(A[rec_k], live[rec_k]))) if rec_k.size else {}
    out = []
    for k, sel in enumerate(inside):
        if not sel.any():
            out.append(Conflict(np.zeros((0, 2)), np.zeros((0, 2)), float(speed[k])))
            continue
        zk = z[k][sel]
        # (a vertex where more than two lines meet comes more than once: once is enough)
        out.append(Conflict(zk[_first_of_each(keys[k][sel])], rec.get(k, _NO_RAYS), float(speed[k])))
    return out


def _recessions(A: np.ndarray, live: np.ndarray) -> list[np.ndarray]:
    """Per polygon k of {A[k] z <= b[k]} (its lines where ``live``), its recession directions (m, 2),
    unit: the lines' directions, both ways, that no line bounds (A r <= _GEOM_EPS). With both bounds on
    a and nu there are none: no unit (x, y) has -x, x, -y and y all <= _GEOM_EPS."""
    r = np.concatenate([np.stack([-A[:, :, 1], A[:, :, 0]], axis=2), np.stack([A[:, :, 1], -A[:, :, 0]], axis=2)],
                       axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = r / np.linalg.norm(r, axis=2)[:, :, None]
    rA = r[:, :, None, 0] * A[:, None, :, 0] + r[:, :, None, 1] * A[:, None, :, 1]
    ok = np.concatenate([live, live], axis=1) & np.all((rA <= _GEOM_EPS) | ~live[:, None, :], axis=2)
    out = []
    for k in range(A.shape[0]):
        rk = r[k][ok[k]]
        if rk.shape[0] > 1:
            rk = rk[_first_of_each(np.round(rk * 1e9))]
        out.append(rk.reshape(-1, 2))
    return out


def _first_of_each(keys: np.ndarray) -> list[int]:
    """The indices of the rows of ``keys`` (k, 2) that no earlier row equals, in order: what
    np.unique(keys, axis=0, return_index=True) gives once sorted, at a tenth of its cost for a few rows."""
    seen: set[tuple[float, float]] = set()
    out = []
    for k, row in enumerate(map(tuple, keys.tolist())):
        if row not in seen:
            seen.add(row)
            out.append(k)
    return out


def snap_to_lane(vm: VehicleModel, tr: Traj, lane: Lane) -> Traj:
    """tr with its last two inputs corrected across the lane so that the terminal state lies on it
    exactly (position and velocity; a deadbeat step in the lane's normal direction). The correction is of
    the size of the solver's tolerance; the caller checks the result."""
    H = tr.arrival
    T = vm.T_s
    n = lane.n
    xH = tr.xs[H]
    err = np.array([lane.cross(xH[:2]), float(n @ xH[2:])])
    # normal position and velocity at H move by (3T^2/2, T) per unit of u_{H-2}, (T^2/2, T) of u_{H-1}
    M = np.array([[1.5 * T * T, 0.5 * T * T], [T, T]])
    al, be = np.linalg.solve(M, -err)
    us = tr.us.copy()
    us[H - 2] += al * n
    us[H - 1] += be * n
    return Traj(xs=simulate(tr.xs[0], us, T), us=us)
