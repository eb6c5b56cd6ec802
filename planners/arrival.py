"""Simultaneous arrival by consensus (seed 001; DESIGN.md section 5): the 'arrival' planner.

Each vehicle i flies a planned path to its goal. Its coordination variable is its arrival time: the
vehicle's own ETA (remaining path length / speed) seeds it, and the vehicles agree on it by projected
consensus over a directed, possibly time-varying graph with delays (planners/consensus.py, seed eq. 12,
15, 16). Each vehicle then commands the cruise speed that makes its remaining path take the agreed time,
inside [v_min, v_max] and reached through the along-track acceleration limits; when even v_min would be
early it lengthens its path (a loiter orbit when the extra length is at least one orbit, an S-turn
dogleg otherwise) so that it flies at a preferred speed with margin both ways (seed 2.3: "retain a large
margin of speed adjustment"). Vehicles join and drop out as ``PlannerInput.active`` changes; the rest keep
their values and re-agree through the repaired graph; there is no central node. With report noise set,
each vehicle's state comes from a decentralized information filter (planners/info_filter.py) fusing its
own noisy report with its in-neighbours' reports of it. Threat circles force a detour (visibility graph
around circumscribed polygons, corners filleted to the turn radius).

The planner object runs every vehicle's agent, but agents share nothing except messages: through the
planner's own delay channel (``exchange: internal``, content in ``info['messages']``), or over the
harness's MAVLink link (``exchange: link``: each agent's value leaves in ``info['broadcast']`` and the
link's deliveries come back in ``PlannerInput.messages``).

Arrival is reaching the goal's tolerance circle (``goal_tolerance_m``): the ETA is to that circle, so
the agreed time is the time the harness sees the vehicle arrive.

Units: m, s, m/s, m/s^2; frame ENU (x east, y north). Pure: numpy only.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any, Mapping, Sequence

import numpy as np

from planners.base import Plan, PlannerInput, PlannerOutput, PlannerSetup, SolveStats
from planners.consensus import (
    ConsensusAgent,
    DelayChannel,
    Message,
    TimedTopology,
    parse_topology,
)
from planners.info_filter import InformationFilter, contribution, report_covariance

# Option keys with their defaults (None = derived from the limits/setup, documented in _Options).
DEFAULT_OPTIONS: Mapping[str, Any] = {
    "coordination": True,  # False = baseline: own path, own initial speed, no messages
    "topology": "complete",  # name or list of [from, to] edges
    "topology_schedule": [],  # [{t_s, topology}, ...]: the graph from t_s on (time-varying graph)
    "exchange": "internal",  # internal: the planner's delay channel | link: the harness carries the messages
    "delay_s": 0.0,  # number, or {"from->to": s}; over the link the message's total delay is at least this
    "delay_jitter_s": 0.0,  # extra uniform [0, jitter] per message (seeded)
    "message_loss": 0.0,  # probability a message is lost (seeded)
    "gain": 1.0,  # consensus gain in (0, 1]
    "weights": {},  # {"from->to": alpha_ij > 0}, default 1 (seed eq. 12's reliability weights)
    "delay_compensation": True,  # use the message's time stamp (eq. 12's compensation term)
    "neighbour_timeout_s": None,  # ignore values older than this; default 5 T_s + largest delay
    "speed_min_mps": None,  # narrows the band below VehicleLimits.v_min_mps/v_max_mps (not wider)
    "speed_max_mps": None,
    "accel_min_mps2": None,  # along-track acceleration limits; default -/+ VehicleLimits.f_max_mps2
    "accel_max_mps2": None,
    "lateral_accel_mps2": None,  # turn radius R = v_max^2 / this; default VehicleLimits.f_max_mps2
    "lengthening": "auto",  # auto (loiter if extra >= one orbit else S-turn) | loiter | sturn | none
    "preferred_speed_mps": None,  # speed a lengthened path is sized for; default mid-band
    "lengthen_margin_mps": None,  # lengthen when the needed speed is below v_min + this; default 10 % band
    "settle_tol_s": 2.0,
    "lengthen_min_early_s": 2.0,  # ... and when even v_min would arrive more than this early (s)  # lengthen only once the local disagreement is below this (s)
    "replan_deviation_m": None,  # re-plan the path when off it by more; default 2 R
    "threats": [],  # [{x_m, y_m, radius_m}, ...] circles the paths must avoid
    "threat_margin_m": 0.0,  # extra clearance around every threat
    "report_noise_m": 0.0,  # std of each position report per axis; > 0 turns the information filter on
    "report_noise_mps": None,  # std of each velocity report per axis; default report_noise_m / (10 s)
    "process_noise_mps2": 2.0,  # filter's white-acceleration model
    "observers": "in_neighbours",  # who reports on a vehicle: in_neighbours | none | all
    "plan_dt_s": None,  # sample spacing of the plans; default T_s
}

_EPS = 1e-9


def _check_options(options: Mapping[str, Any]) -> dict[str, Any]:
    unknown = sorted(set(options) - set(DEFAULT_OPTIONS))
    if unknown:
        raise ValueError(
            f"arrival planner: unknown option(s) {', '.join(unknown)}; allowed: {', '.join(DEFAULT_OPTIONS)}"
        )
    out = dict(DEFAULT_OPTIONS)
    out.update(options)
    return out


# --------------------------------------------------------------------------------------------------
# Geometry
# --------------------------------------------------------------------------------------------------


@dataclass
class Path:
    """A dense polyline pts (M, 2) with cumulative arc length cum (M,) (m). extra_m: length added on
    purpose (loiter/S-turn) over the shortest route; kind: 'route' | 'loiter' | 'sturn'."""

    pts: np.ndarray
    cum: np.ndarray
    extra_m: float = 0.0
    kind: str = "route"

    @classmethod
    def from_points(cls, pts: np.ndarray, extra_m: float = 0.0, kind: str = "route") -> "Path":
        pts = np.asarray(pts, float)
        keep = np.concatenate([[True], np.linalg.norm(np.diff(pts, axis=0), axis=1) > 1e-6])
        pts = pts[keep]
        if len(pts) == 1:
            pts = np.vstack([pts, pts + [1e-3, 0.0]])
        cum = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
        return cls(pts, cum, extra_m, kind)

    @property
    def length_m(self) -> float:
        return float(self.cum[-1])

    def curvature(self) -> tuple[np.ndarray, np.ndarray]:
        """(arc length, curvature 1/m) at the interior vertices of the polyline."""
        if len(self.pts) < 3:
            return np.zeros(0), np.zeros(0)
        d = np.diff(self.pts, axis=0)
        h = np.arctan2(d[:, 1], d[:, 0])
        dh = np.abs((np.diff(h) + np.pi) % (2 * np.pi) - np.pi)
        ds = np.diff(self.cum)
        return self.cum[1:-1], dh / np.maximum(0.5 * (ds[1:] + ds[:-1]), _EPS)

    def point(self, s: np.ndarray | float) -> np.ndarray:
        """Point(s) at arc length s; past the end the last segment continues straight."""
        s = np.atleast_1d(np.asarray(s, float))
        idx = np.clip(np.searchsorted(self.cum, s, side="right") - 1, 0, len(self.cum) - 2)
        seg = self.pts[idx + 1] - self.pts[idx]
        seg_len = self.cum[idx + 1] - self.cum[idx]
        u = seg / np.maximum(seg_len, _EPS)[:, None]
        return self.pts[idx] + u * (s - self.cum[idx])[:, None]

    def tangent(self, s: np.ndarray | float) -> np.ndarray:
        """Unit tangent(s): the segment directions, interpolated linearly in s between segment
        midpoints, so the dense polyline reads as a smooth curve."""
        s = np.atleast_1d(np.asarray(s, float))
        seg = np.diff(self.pts, axis=0)
        seg_len = np.diff(self.cum)
        dirs = seg / np.maximum(seg_len, _EPS)[:, None]
        mids = 0.5 * (self.cum[:-1] + self.cum[1:])
        tx = np.interp(s, mids, dirs[:, 0])
        ty = np.interp(s, mids, dirs[:, 1])
        d = np.column_stack([tx, ty])
        n = np.linalg.norm(d, axis=1)
        return d / np.maximum(n, _EPS)[:, None]

    def project(self, p: np.ndarray, s_hint: float, back_m: float, ahead_m: float) -> tuple[float, float]:
        """Arc length of the nearest point to p within [s_hint - back_m, s_hint + ahead_m]; and the
        distance to it (m). The window keeps a loiter orbit from short-cutting to its crossing point."""
        lo = np.searchsorted(self.cum, s_hint - back_m, side="right") - 1
        hi = np.searchsorted(self.cum, s_hint + ahead_m, side="left")
        lo = int(max(lo, 0))
        hi = int(min(max(hi, lo + 1), len(self.cum) - 1))
        a = self.pts[lo:hi]
        b = self.pts[lo + 1 : hi + 1]
        ab = b - a
        L2 = np.maximum(np.einsum("ij,ij->i", ab, ab), _EPS)
        tt = np.clip(np.einsum("ij,ij->i", p - a, ab) / L2, 0.0, 1.0)
        q = a + ab * tt[:, None]
        d = np.linalg.norm(q - p, axis=1)
        k = int(np.argmin(d))
        return float(self.cum[lo + k] + tt[k] * math.sqrt(L2[k])), float(d[k])


def _arc_points(c: np.ndarray, R: float, a0: float, sweep: float, step_rad: float = math.radians(1.0)) -> np.ndarray:
    """Points on a circle (centre c, radius R) from angle a0 through signed sweep (rad), a0 excluded."""
    n = max(int(math.ceil(abs(sweep) / step_rad)), 1)
    ang = a0 + sweep * np.arange(1, n + 1) / n
    return c + R * np.column_stack([np.cos(ang), np.sin(ang)])


def turn_to(p: np.ndarray, u: np.ndarray, R: float, w: np.ndarray) -> np.ndarray | None:
    """Arc of radius R from p (unit heading u) turning until the heading points at w; returns the arc's
    points (the last is the tangent point), or None when no turn is needed. Turns towards w's side, or
    the other way round when w lies inside that turn circle (the long way, as a fixed-wing must)."""
    pref = _turn_side_towards(p, u, w)
    if pref is None:
        return None
    for side in (pref, -pref):
        arc = _turn_side(p, u, R, w, side)
        if arc is not None:
            return arc
    return None


def turns_long_way(p: np.ndarray, u: np.ndarray, R: float, w: np.ndarray) -> bool:
    """True when reaching w from (p, heading u) with turns of radius R means turning away from it
    (w lies inside the turn circle on its own side)."""
    pref = _turn_side_towards(p, u, w)
    return pref is not None and _turn_side(p, u, R, w, pref) is None


def _turn_side_towards(p: np.ndarray, u: np.ndarray, w: np.ndarray) -> float | None:
    """+1 (left) or -1 (right): the side of (p, heading u) that w lies on; None when no turn is
    needed (w is at p, or dead ahead)."""
    d = w - p
    cross = u[0] * d[1] - u[1] * d[0]
    dist = float(np.linalg.norm(d))
    if dist < _EPS or (abs(cross) / dist < 1e-4 and float(u @ d) > 0):
        return None
    return 1.0 if cross >= 0 else -1.0


def _turn_side(p: np.ndarray, u: np.ndarray, R: float, w: np.ndarray, side: float) -> np.ndarray | None:
    n_left = np.array([-u[1], u[0]])
    c = p + side * R * n_left
    cw = w - c
    dcw = float(np.linalg.norm(cw))
    if dcw <= R * (1 + 1e-6):
        return None
    beta = math.acos(R / dcw)
    phi = math.atan2(cw[1], cw[0])
    best = None
    for cand in (phi + beta, phi - beta):
        q = c + R * np.array([math.cos(cand), math.sin(cand)])
        r = q - c
        t = side * np.array([-r[1], r[0]]) / R
        if float(t @ (w - q)) > 0:
            best = cand
    if best is None:
        return None
    a0 = math.atan2(p[1] - c[1], p[0] - c[0])
    sweep = (best - a0) % (2 * math.pi) if side > 0 else -((a0 - best) % (2 * math.pi))
    if abs(sweep) < 1e-6:
        return None
    return _arc_points(c, R, a0, sweep)


def _segment_point_dist(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> float:
    """Distance (m) from point c to the segment a-b."""
    ab = b - a
    L2 = float(ab @ ab)
    t = 0.0 if L2 < _EPS else float(np.clip((c - a) @ ab / L2, 0.0, 1.0))
    return float(np.linalg.norm(a + t * ab - c))


def _segment_hits_circle(a: np.ndarray, b: np.ndarray, c: np.ndarray, r: float) -> bool:
    ab = b - a
    L2 = float(ab @ ab)
    t = 0.0 if L2 < _EPS else float(np.clip((c - a) @ ab / L2, 0.0, 1.0))
    return float(np.linalg.norm(a + t * ab - c)) < r


def route_around(
    start: np.ndarray, goal: np.ndarray, circles: Sequence[tuple[np.ndarray, float]], n_sides: int = 24
) -> list[np.ndarray]:
    """Shortest polyline start -> goal outside every circle (c, r): visibility graph over polygons
    circumscribing each circle, Dijkstra. Circles containing the start or the goal are ignored (there
    is no way around them)."""
    circles = [
        (np.asarray(c, float), float(r))
        for c, r in circles
        if np.linalg.norm(start - c) > r and np.linalg.norm(goal - c) > r
    ]
    if not circles or not any(_segment_hits_circle(start, goal, c, r * (1 - 1e-6)) for c, r in circles):
        return [start, goal]
    nodes = [start, goal]
    for c, r in circles:
        rv = r / math.cos(math.pi / n_sides) * (1 + 1e-6)
        for k in range(n_sides):
            a = 2 * math.pi * k / n_sides
            v = c + rv * np.array([math.cos(a), math.sin(a)])
            if all(np.linalg.norm(v - c2) >= r2 for c2, r2 in circles):
                nodes.append(v)
    P = np.array(nodes)
    n = len(P)
    dist = np.full(n, np.inf)
    prev = np.full(n, -1)
    dist[0] = 0.0
    done = np.zeros(n, bool)
    for _ in range(n):
        i = int(np.argmin(np.where(done, np.inf, dist)))
        if not np.isfinite(dist[i]) or i == 1:
            break
        done[i] = True
        for j in range(n):
            if done[j]:
                continue
            if any(_segment_hits_circle(P[i], P[j], c, r * (1 - 1e-6)) for c, r in circles):
                continue
            dij = dist[i] + float(np.linalg.norm(P[j] - P[i]))
            if dij < dist[j]:
                dist[j] = dij
                prev[j] = i
    if not np.isfinite(dist[1]):
        return [start, goal]
    out = [1]
    while out[-1] != 0:
        out.append(int(prev[out[-1]]))
    return [P[k] for k in reversed(out)]


def fillet(poly: Sequence[np.ndarray], R: float) -> np.ndarray:
    """Round every interior corner of a polyline with an arc of radius R (smaller where the legs are
    too short for R: the tangent length is at most half of each adjacent leg). Returns dense points."""
    poly = [np.asarray(p, float) for p in poly]
    if len(poly) < 3:
        return np.array(poly)
    out = [poly[0]]
    for i in range(1, len(poly) - 1):
        a, b, c = poly[i - 1], poly[i], poly[i + 1]
        u1 = b - a
        u2 = c - b
        l1, l2 = float(np.linalg.norm(u1)), float(np.linalg.norm(u2))
        if l1 < _EPS or l2 < _EPS:
            continue
        u1, u2 = u1 / l1, u2 / l2
        cosang = float(np.clip(u1 @ u2, -1.0, 1.0))
        theta = math.acos(cosang)  # turn angle
        if theta < 1e-4:
            out.append(b)
            continue
        lim1 = l1 if i == 1 else 0.5 * l1
        lim2 = l2 if i == len(poly) - 2 else 0.5 * l2
        t = min(R * math.tan(theta / 2), lim1, lim2)
        r = t / math.tan(theta / 2)
        side = 1.0 if (u1[0] * u2[1] - u1[1] * u2[0]) > 0 else -1.0
        q1 = b - u1 * t
        centre = q1 + side * r * np.array([-u1[1], u1[0]])
        a0 = math.atan2(q1[1] - centre[1], q1[0] - centre[0])
        out.append(q1)
        out.extend(_arc_points(centre, r, a0, side * theta))
    out.append(poly[-1])
    return np.array(out)


def base_route(p: np.ndarray, u: np.ndarray, goal: np.ndarray, R: float, circles) -> list[np.ndarray]:
    """Corner points of the shortest route from (p, heading u) to goal: an initial turn arc (kept as
    its points) and the threat detour; corners after the arc get filleted later."""
    waypoints = route_around(p, goal, circles)
    arc = turn_to(p, u, R, waypoints[1])
    if arc is None:
        return waypoints
    q = arc[-1]
    rest = route_around(q, goal, circles)
    return [p, *arc[:-1], *rest]


def _poly_with_fillets(pts: list[np.ndarray], n_fixed: int, R: float) -> np.ndarray:
    """Keep the first n_fixed points (the start and the initial arc, already smooth), fillet the rest
    (from the arc's tangent point on)."""
    if n_fixed <= 0:
        return fillet(pts, R)
    head = np.array(pts[:n_fixed])
    return np.vstack([head, fillet(pts[n_fixed:], R)])


def _arc_from_pose(p: np.ndarray, psi: float, side: float, R: float, sweep: float) -> tuple[np.ndarray, np.ndarray, float]:
    """Arc of radius R from position p with heading angle psi (rad from +x), turning left (side=+1)
    or right (-1) through sweep > 0 (rad). Returns (points without p, end point, end heading)."""
    c = p + side * R * np.array([-math.sin(psi), math.cos(psi)])
    a0 = math.atan2(p[1] - c[1], p[0] - c[0])
    pts = _arc_points(c, R, a0, side * sweep)
    return pts, pts[-1], psi + side * sweep


def weave(a: np.ndarray, e: np.ndarray, R: float, phi: float, n_cells: int) -> np.ndarray:
    """S-turns from a along unit direction e: n_cells cells of arcs (left phi, right 2 phi, left phi),
    radius R. Each cell ends on the line with the original heading, 4 R sin(phi) further on, having flown
    4 R phi (m): the stretch phi / sin(phi) is continuous in phi and the curvature is 1/R throughout."""
    psi = math.atan2(e[1], e[0])
    out = []
    p = np.asarray(a, float)
    for _ in range(n_cells):
        for side, sw in ((1.0, phi), (-1.0, 2 * phi), (1.0, phi)):
            pts, p, psi = _arc_from_pose(p, psi, side, R, sw)
            out.append(pts)
    return np.vstack(out)


def _solve_phi(x: float) -> float | None:
    """phi in (0, pi) with phi - sin(phi) = x (0 < x < pi), by bisection."""
    if x <= 0 or x >= math.pi:
        return None
    lo, hi = 0.0, math.pi
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if mid - math.sin(mid) < x:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def build_path(p: np.ndarray, u: np.ndarray, goal: np.ndarray, R: float, circles) -> Path:
    """Shortest flyable route from (p, heading u) to goal: initial turn of radius R, threat detour,
    corners filleted to R."""
    pts = base_route(p, u, goal, R, circles)
    arc = turn_to(p, u, R, route_around(p, goal, circles)[1])
    n_fixed = 0 if arc is None else len(arc)
    return Path.from_points(_poly_with_fillets(pts, n_fixed, R))


def lengthen(
    base: Path, p: np.ndarray, u: np.ndarray, goal: np.ndarray, extra_m: float, R: float, mode: str = "auto",
    phi_max: float = 2.0, circles=(), R_start: float = 0.0, s_free_m: float = 0.0,
) -> Path | None:
    """``base`` made longer by extra_m (m) with turns of radius R (m), or None when it cannot be done:
    a loiter of k whole orbits of radius >= R at the start (back at p, heading u) when extra_m is at
    least one orbit (mode auto/loiter), else S-turns on the longest straight piece of the path
    (mode auto/sturn; cells with phi <= phi_max rad, so the weave does not loop back on itself), else a
    dogleg from p (:func:`dogleg`). Candidates crossing a threat circle are refused.

    R is the radius for the speed the lengthened path is flown at; the vehicle may still be faster. So
    turns that begin at p (orbit, dogleg) are at least R_start (m, the radius flyable at the current
    speed), and S-turns begin no earlier than s_free_m (m along base: where the vehicle has slowed)."""
    if extra_m <= 1.0:
        return base
    orbit = 2 * math.pi * max(R, R_start)
    if mode in ("auto", "loiter") and extra_m >= orbit:
        k = max(int(extra_m // orbit), 1)
        R_l = max(extra_m / (2 * math.pi * k), R, R_start)  # k = 1 forced: never tighter than flyable
        d = goal - p
        side = 1.0 if (u[0] * d[1] - u[1] * d[0]) >= 0 else -1.0  # orbit on the goal's side
        c = p + side * R_l * np.array([-u[1], u[0]])
        a0 = math.atan2(p[1] - c[1], p[0] - c[0])
        loop = _arc_points(c, R_l, a0, side * 2 * math.pi * k)
        out = Path.from_points(np.vstack([p[None, :], loop, base.pts[1:]]), extra_m=2 * math.pi * k * R_l, kind="loiter")
        if _clear_of(out, circles):
            return out
        if mode == "loiter":
            return None
    if mode not in ("auto", "sturn"):
        return None
    seg = np.diff(base.pts, axis=0)
    seg_len = np.linalg.norm(seg, axis=1)
    k = int(np.argmax(seg_len))
    d_avail = float(seg_len[k])
    for n in range(1, 200):
        phi = _solve_phi(extra_m / (4 * R * n))
        if phi is None:
            continue
        if phi > phi_max:
            continue
        d_w = 4 * R * n * math.sin(phi)
        if d_w > d_avail:
            break  # more cells only need more room
        off = max(0.5 * (d_avail - d_w), s_free_m - float(base.cum[k]))
        if off + d_w > d_avail:
            break  # no room for the weave after the slow-down
        e = seg[k] / d_avail
        a = base.pts[k] + e * off
        w = weave(a, e, R, phi, n)
        pts = np.vstack([base.pts[: k + 1], a[None, :], w, base.pts[k + 1 :]])
        out = Path.from_points(pts, kind="sturn")
        out.extra_m = out.length_m - base.length_m
        if _clear_of(out, circles):
            return out
        break
    if len(base.pts) and not circles_on_route(base, circles):
        out = dogleg(p, u, goal, base.length_m + extra_m, R, circles, R_first=R_start)
        if out is not None:
            out.extra_m = out.length_m - base.length_m
            return out
    return None


def circles_on_route(base: Path, circles) -> bool:
    """True when the route had to go round a threat (the dogleg from the start would ignore that
    detour's shape, so it is only used on threat-free routes)."""
    for c, r in circles:
        if np.min(np.linalg.norm(base.pts - c, axis=1)) < 1.5 * r:
            return True
    return False


def _clear_of(path: Path, circles) -> bool:
    """True when no path point lies inside any circle (c, r)."""
    for c, r in circles:
        if np.min(np.linalg.norm(path.pts - c, axis=1)) < r * 0.999:
            return False
    return True


def dogleg(
    p: np.ndarray, u: np.ndarray, goal: np.ndarray, target_m: float, R: float, circles=(), min_final_m: float = 1500.0,
    R_first: float | None = None,
) -> Path | None:
    """A path of length target_m (m) from (p, heading u) to goal: turn by psi (radius R), fly a
    straight of length l, turn the short way towards the goal (radius R) and fly to it. For a fixed
    psi the length grows continuously with l, so a grid over (side, psi, l) and bisection on l hit the
    target where S-turns do not fit (short legs, large turn radius). Paths through a threat circle, or
    whose final straight is shorter than min_final_m (m), are refused. None if nothing in the family is within 1 % (or 30 m) of the target.
    R_first (m, default R): radius of the first turn, flown before the vehicle has slowed to R's speed."""
    psi0 = math.atan2(u[1], u[0])
    R1 = R if R_first is None else max(R_first, R)
    span = max(float(np.linalg.norm(goal - p)), target_m)

    def make(side: float, psi: float, ell: float) -> Path | None:
        pts1, q, hdg = _arc_from_pose(p, psi0, side, R1, psi)
        uu = np.array([math.cos(hdg), math.sin(hdg)])
        w = q + uu * ell
        d = goal - w
        back = 1.0 if (uu[0] * d[1] - uu[1] * d[0]) >= 0 else -1.0
        arc2 = _turn_side(w, uu, R, goal, back)  # the short way only: no loop-the-loop jumps
        if arc2 is None or float(np.linalg.norm(goal - arc2[-1])) < min_final_m:
            return None  # keep a final straight: the autopilot settles on the line before the goal
        parts = [p[None, :], pts1]
        if ell > 0:
            parts.append(w[None, :])
        parts += [arc2, goal[None, :]]
        return Path.from_points(np.vstack(parts), kind="sturn")

    tol = max(0.01 * target_m, 30.0)
    best: Path | None = None
    ells = np.linspace(0.0, span, 25)
    for psi in np.radians(np.arange(5.0, 125.0, 5.0)):
        for side in (-1.0, 1.0):
            cands = [make(side, float(psi), float(el)) for el in ells]
            for i in range(len(ells) - 1):
                c0, c1 = cands[i], cands[i + 1]
                if c0 is None or c1 is None or not (c0.length_m <= target_m <= c1.length_m):
                    continue
                lo, hi, cand = float(ells[i]), float(ells[i + 1]), c1
                for _ in range(40):
                    mid = 0.5 * (lo + hi)
                    cm = make(side, float(psi), mid)
                    if cm is None:
                        break
                    if cm.length_m < target_m:
                        lo = mid
                    else:
                        hi, cand = mid, cm
                if abs(cand.length_m - target_m) <= tol and _clear_of(cand, circles):
                    if best is None or abs(cand.length_m - target_m) < abs(best.length_m - target_m):
                        best = cand
        if best is not None:
            return best  # the smallest turn-away angle that works: the gentlest detour
    return None


# --------------------------------------------------------------------------------------------------
# Speed profile
# --------------------------------------------------------------------------------------------------


def ramp_distance(v0: float, vc: float, T: float, a_up: float, a_dn: float) -> float:
    """Distance (m) flown in time T (s) starting at v0, changing speed at a_up/a_dn (> 0, m/s^2)
    towards vc and holding vc once reached."""
    if T <= 0:
        return 0.0
    a = a_up if vc >= v0 else a_dn
    tr = abs(vc - v0) / max(a, _EPS)
    if tr >= T:
        sgn = 1.0 if vc >= v0 else -1.0
        return v0 * T + sgn * 0.5 * a * T * T
    return 0.5 * (v0 + vc) * tr + vc * (T - tr)


def travel_time(D: float, v0: float, vc: float, a_up: float, a_dn: float) -> float:
    """Time (s) to fly D (m) from v0 ramping to vc and holding it."""
    if D <= 0:
        return 0.0
    a = a_up if vc >= v0 else a_dn
    tr = abs(vc - v0) / max(a, _EPS)
    dr = 0.5 * (v0 + vc) * tr
    if dr >= D:
        sgn = 1.0 if vc >= v0 else -1.0
        # v0 t + sgn a t^2 / 2 = D
        if sgn > 0:
            return (-v0 + math.sqrt(v0 * v0 + 2 * a * D)) / a
        disc = v0 * v0 - 2 * a * D
        return (v0 - math.sqrt(max(disc, 0.0))) / a
    return tr + (D - dr) / max(vc, _EPS)


@dataclass(frozen=True)
class AlongProfile:
    """Speed along the rest of a path for any cruise speed: the vehicle starts at v0 (m/s), changes
    speed at a_up / a_dn (> 0, m/s^2) and is held below every turn's limit ahead, slowing for it in
    time and speeding up after it at those same rates (the forward-backward profile of a racing line:
    the minimum of the cones from each turn limit, in closed form). A vehicle faster than a turn
    allows that cannot slow down in time flies it faster (it runs wide). s (m from the vehicle) is
    the grid; envelope (m/s) the turn cones, which do not depend on the cruise speed, so a bisection
    on the cruise speed costs one vector pass per try."""

    s: np.ndarray
    envelope: np.ndarray
    v0: float
    a_up: float
    a_dn: float
    D: float  # remaining length to the goal circle (m), a grid point

    @classmethod
    def build(cls, path: "Path", s0: float, D: float, extend_m: float, v0: float, a_up: float, a_dn: float,
              a_lat_mps2: float, v_floor_mps: float, step_m: float = 100.0) -> "AlongProfile":
        """Profile from arc length s0 over D (m) to the goal circle and extend_m beyond (the plan's
        horizon may run past arrival); turn limits sqrt(a_lat / curvature), never below v_floor."""
        end = D + max(extend_m, 0.0)
        sk, k = path.curvature()
        ahead = (sk > s0) & (sk - s0 <= end) & (k > 1e-9)
        s_turn = sk[ahead] - s0
        grid = np.unique(np.concatenate([np.linspace(0.0, end, max(int(math.ceil(end / step_m)), 1) + 1),
                                         s_turn, [D]]))
        lim = np.full(grid.shape, np.inf)
        if len(s_turn):
            # Limit at every polyline vertex (inf on straights), then at the grid points: a vertex
            # takes its own, a point between two vertices of the same arc is on the arc too (else
            # the cones would let the speed bulge between the vertices).
            c_vert = np.full(len(path.cum), np.inf)
            c_vert[1:-1] = np.where(k > 1e-9, np.maximum(np.sqrt(a_lat_mps2 / np.maximum(k, 1e-12)), v_floor_mps), np.inf)
            np.minimum.at(lim, np.searchsorted(grid, s_turn), c_vert[1:-1][ahead])
            seg = np.clip(np.searchsorted(path.cum, s0 + grid, side="right") - 1, 0, len(path.cum) - 2)
            lim = np.minimum(lim, np.maximum(c_vert[seg], c_vert[seg + 1]))
        # Backward cones (slow down before a turn) and forward cones (speed up after it):
        # min_j sqrt(c_j^2 + 2 a (s_j - s)) over turns ahead is a reverse running minimum.
        qb = np.minimum.accumulate((lim**2 + 2 * a_dn * grid)[::-1])[::-1]
        qf = np.minimum.accumulate(lim**2 - 2 * a_up * grid)
        env = np.minimum(np.sqrt(np.maximum(qb - 2 * a_dn * grid, 0.0)), np.sqrt(np.maximum(qf + 2 * a_up * grid, 0.0)))
        return cls(grid, env, float(v0), float(a_up), float(a_dn), float(D))

    def speeds(self, vc: float) -> np.ndarray:
        """Speed (m/s) on the grid when cruising at vc."""
        up = np.minimum(np.minimum(vc, self.envelope), np.sqrt(self.v0**2 + 2 * self.a_up * self.s))
        floor = np.sqrt(np.maximum(self.v0**2 - 2 * self.a_dn * self.s, 0.0))  # cannot slow faster
        return np.maximum(up, floor)

    def times(self, vc: float) -> tuple[np.ndarray, np.ndarray]:
        """(time s at every grid point, speed m/s there); constant acceleration between points."""
        v = np.maximum(self.speeds(vc), 1e-3)
        dt = 2.0 * np.diff(self.s) / (v[1:] + v[:-1])
        return np.concatenate([[0.0], np.cumsum(dt)]), v

    def time_to_goal(self, vc: float) -> float:
        """Time (s) to fly the remaining D at cruise vc."""
        tau, _ = self.times(vc)
        return float(np.interp(self.D, self.s, tau))

    def sample(self, vc: float, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(speed m/s, distance m) at ``times`` (s from now); past the grid's end at its last speed."""
        tau, v = self.times(vc)
        t = np.asarray(times, float)
        s = np.interp(t, tau, self.s)
        beyond = t > tau[-1]
        s = np.where(beyond, self.s[-1] + v[-1] * (t - tau[-1]), s)
        return np.interp(s, self.s, v), s


def zoh_track(
    p0: np.ndarray, v0: np.ndarray, pr: np.ndarray, vr: np.ndarray, dt: float,
    wn_radps: float = 0.4, zeta: float = 0.9,
    band_mps: tuple[float, float] = (0.0, np.inf), accel_mps2: tuple[float, float] = (np.inf, np.inf),
    a_lat_max_mps2: float = np.inf,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A ZOH double-integrator trajectory from the vehicle's state (p0, v0) onto the reference samples
    pr, vr (N+1, 2): input a_j = feed-forward (vr_{j+1} - vr_j)/dt plus a PD pull (natural frequency
    wn_radps, damping zeta) towards sample j, then limited like the airframe: along-track part inside
    [-accel_mps2[1], accel_mps2[0]] and so that the speed stays in band_mps, lateral part within
    a_lat_max_mps2. The state is integrated exactly, so positions, velocities and inputs are consistent
    (Plan.reference), and the plan starts where the vehicle is (no jump for the autopilot; in the linear
    world the first input corrects the offset)."""
    n = len(pr) - 1
    P = np.zeros((n + 1, 2))
    V = np.zeros((n + 1, 2))
    A = np.zeros((n, 2))
    P[0], V[0] = p0, v0
    kp, kd = wn_radps**2, 2 * zeta * wn_radps
    a_up, a_dn = accel_mps2
    vmin, vmax = band_mps
    for j in range(n):
        a = (vr[j + 1] - vr[j]) / dt + kp * (pr[j] - P[j]) + kd * (vr[j] - V[j])
        sp = float(np.linalg.norm(V[j]))
        if sp > 1e-6:
            e = V[j] / sp
            nrm = np.array([-e[1], e[0]])
            a_al = float(a @ e)
            a_la = float(a @ nrm)
            if sp > vmax:  # above the band: back into it as fast as allowed
                a_al = max(-a_dn, (vmax - sp) / dt)
            elif sp < vmin:
                a_al = min(a_up, (vmin - sp) / dt)
            else:
                lo_al = max(-a_dn, (vmin - sp) / dt)
                hi_al = min(a_up, (vmax - sp) / dt)
                a_al = float(np.clip(a_al, lo_al, hi_al))
            a_la = float(np.clip(a_la, -a_lat_max_mps2, a_lat_max_mps2))
            a = a_al * e + a_la * nrm
        A[j] = a
        P[j + 1] = P[j] + V[j] * dt + 0.5 * dt * dt * a
        V[j + 1] = V[j] + dt * a
    return P, V, A


# --------------------------------------------------------------------------------------------------
# The planner
# --------------------------------------------------------------------------------------------------


@dataclass
class _Agent:
    """Everything one vehicle keeps (nothing here is read by another vehicle's agent)."""

    vid: str
    consensus: ConsensusAgent
    path: Path | None = None
    s_m: float = 0.0
    goal: np.ndarray | None = None
    baseline_speed_mps: float | None = None
    last_replan_s: float = -1e9
    last_try_s: float = -1e9  # last lengthening attempt that found no better path (s)
    stuck: bool = False  # that attempt wanted a longer path: v_min bounds this vehicle's time until a new path
    filt: InformationFilter | None = None
    own_filt: InformationFilter | None = None
    joined_s: float = 0.0
    prev_pos: np.ndarray | None = None


def _edge_map(spec: Any, vehicles: Sequence[str], what: str) -> dict[tuple[str, str], float]:
    if not isinstance(spec, Mapping):
        raise ValueError(f"arrival planner: {what} must be a number or a mapping 'from->to': value")
    out = {}
    for k, v in spec.items():
        parts = str(k).split("->")
        if len(parts) != 2 or parts[0] not in vehicles or parts[1] not in vehicles:
            raise ValueError(f"arrival planner: {what} key {k!r} must be 'from->to' with known ids: {', '.join(vehicles)}")
        out[(parts[0], parts[1])] = float(v)
    return out


class ArrivalPlanner:
    """Consensus simultaneous-arrival planner (see the module docstring; options in DEFAULT_OPTIONS)."""

    def __init__(self, setup: PlannerSetup) -> None:
        self.setup = setup
        o = _check_options(setup.options)
        self.o = o
        vehicles = tuple(setup.vehicles)
        missing = [v for v in vehicles if v not in setup.limits]
        if missing:
            raise ValueError(f"arrival planner: no VehicleLimits for {', '.join(missing)}")
        self.coordination = bool(o["coordination"])
        self.gain = float(o["gain"])
        if not 0.0 < self.gain <= 1.0:
            raise ValueError(f"arrival planner: gain={self.gain} must be in (0, 1]")
        if o["lengthening"] not in ("auto", "loiter", "sturn", "none"):
            raise ValueError(f"arrival planner: lengthening={o['lengthening']!r}; allowed: auto, loiter, sturn, none")
        if o["exchange"] not in ("internal", "link"):
            raise ValueError(f"arrival planner: exchange={o['exchange']!r}; allowed: internal, link")
        self.over_link = o["exchange"] == "link"
        if o["observers"] not in ("in_neighbours", "none", "all"):
            raise ValueError(f"arrival planner: observers={o['observers']!r}; allowed: in_neighbours, none, all")
        schedule = [(0.0, parse_topology(o["topology"], vehicles))]
        for item in o["topology_schedule"]:
            if not isinstance(item, Mapping) or set(item) != {"t_s", "topology"}:
                raise ValueError("arrival planner: topology_schedule items must be {t_s: <s>, topology: <spec>}")
            schedule.append((float(item["t_s"]), parse_topology(item["topology"], vehicles)))
        schedule.sort(key=lambda e: e[0])
        self.topology = TimedTopology(tuple(schedule))
        if isinstance(o["delay_s"], (int, float)):
            delays, default_delay = {}, float(o["delay_s"])
        else:
            delays, default_delay = _edge_map(o["delay_s"], vehicles, "delay_s"), 0.0
        if default_delay < 0 or any(d < 0 for d in delays.values()) or float(o["delay_jitter_s"]) < 0:
            raise ValueError("arrival planner: delays must be >= 0 s")
        if not 0.0 <= float(o["message_loss"]) < 1.0:
            raise ValueError("arrival planner: message_loss must be in [0, 1)")
        self.weights = _edge_map(o["weights"], vehicles, "weights")
        if any(w <= 0 for w in self.weights.values()):
            raise ValueError("arrival planner: weights must be > 0")
        max_delay = max([default_delay, *delays.values()]) + float(o["delay_jitter_s"])
        self.timeout_s = (
            float(o["neighbour_timeout_s"]) if o["neighbour_timeout_s"] is not None else 5 * setup.T_s + max_delay
        )
        self.rng = np.random.default_rng(setup.seed)
        self.channel = DelayChannel(delays, default_delay, float(o["delay_jitter_s"]), float(o["message_loss"]), self.rng)
        self.threats = []
        for th in o["threats"]:
            if not isinstance(th, Mapping) or set(th) != {"x_m", "y_m", "radius_m"}:
                raise ValueError(f"arrival planner: threat {th!r} must be {{x_m, y_m, radius_m}}")
            if float(th["radius_m"]) <= 0:
                raise ValueError(f"arrival planner: threat {th!r}: radius_m must be > 0")
            self.threats.append((np.array([float(th["x_m"]), float(th["y_m"])]), float(th["radius_m"])))
        self.band: dict[str, tuple[float, float]] = {}
        self.accel: dict[str, tuple[float, float]] = {}
        self.turn_R: dict[str, float] = {}
        self.a_lat: dict[str, float] = {}
        self.a_geom: dict[str, float] = {}
        for v in vehicles:
            lim = setup.limits[v]
            lo = max(lim.v_min_mps, float(o["speed_min_mps"])) if o["speed_min_mps"] is not None else lim.v_min_mps
            hi = min(lim.v_max_mps, float(o["speed_max_mps"])) if o["speed_max_mps"] is not None else lim.v_max_mps
            if not (0 < hi and lo < hi):
                raise ValueError(f"arrival planner: vehicle {v}: empty speed band [{lo:g}, {hi:g}] m/s")
            self.band[v] = (lo, hi)
            a_dn = -float(o["accel_min_mps2"]) if o["accel_min_mps2"] is not None else lim.f_max_mps2
            a_up = float(o["accel_max_mps2"]) if o["accel_max_mps2"] is not None else lim.f_max_mps2
            if a_up <= 0 or a_dn <= 0:
                raise ValueError(f"arrival planner: vehicle {v}: need accel_min_mps2 < 0 < accel_max_mps2")
            self.accel[v] = (a_up, a_dn)
            a_lat = float(o["lateral_accel_mps2"]) if o["lateral_accel_mps2"] is not None else lim.f_max_mps2
            if a_lat <= 0:
                raise ValueError("arrival planner: lateral_accel_mps2 must be > 0")
            self.a_lat[v] = a_lat
            # Turns are sized for 80 % of the limit: the rest is authority to correct tracking errors.
            self.a_geom[v] = 0.8 * a_lat
            # Routes (initial turn, threat detours) use the radius flyable at any speed in the band.
            self.turn_R[v] = hi * hi / self.a_geom[v]
        self.r_flyable = max(self.band[v][0] ** 2 / self.a_geom[v] for v in vehicles)
        self.noise_m = float(o["report_noise_m"])
        self.noise_mps = float(o["report_noise_mps"]) if o["report_noise_mps"] is not None else self.noise_m / 10.0
        if self.noise_m < 0 or self.noise_mps < 0 or (self.noise_m > 0 and self.noise_mps <= 0):
            raise ValueError("arrival planner: report noise must be >= 0 (and velocity noise > 0 with position noise)")
        self.dt = float(o["plan_dt_s"]) if o["plan_dt_s"] is not None else setup.T_s
        if self.dt <= 0:
            raise ValueError("arrival planner: plan_dt_s must be > 0")
        self.agents: dict[str, _Agent] = {}
        self._last_t: float | None = None

    # -- per-vehicle helpers ---------------------------------------------------------------------

    def _circles(self, R: float) -> list[tuple[np.ndarray, float]]:
        # Threats inflated by the margin, and at least to the tightest radius the airframe can fly
        # (at the slowest speed of the band, all vehicles): a detour hugging the circle is then
        # flyable, slowing for it where needed (AlongProfile). R: kept for callers.
        m = float(self.o["threat_margin_m"])
        return [(c, max(r + m, self.r_flyable)) for c, r in self.threats]

    def _pref_speed(self, vid: str) -> float:
        lo, hi = self.band[vid]
        if self.o["preferred_speed_mps"] is not None:
            return float(min(max(float(self.o["preferred_speed_mps"]), lo), hi))
        return 0.5 * (lo + hi)

    def _remaining(self, ag: _Agent) -> float:
        """Remaining path length to the goal's tolerance circle (m)."""
        assert ag.path is not None
        return max(ag.path.length_m - ag.s_m - self.setup.goal_tolerance_m, 0.0)

    def _time_model(self, ag: _Agent, D: float, v_now: float, vmin: float, vmax: float):
        """(ttime, cruise, profile): ttime(vc) = time (s) to fly the remaining D (m) from v_now with
        cruise vc, slowing for every turn ahead and speeding up after it at the along-track limits
        (AlongProfile); cruise(T) = (vc, status) with ttime(vc) = T inside [vmin, vmax] ('ok'), or the
        limit and 'early'/'late'. The plan flies the same profile, so the time it takes is the time
        the consensus was told."""
        assert ag.path is not None
        a_up, a_dn = self.accel[ag.vid]
        extend = (max(self.setup.horizon, 2) + 1) * self.dt * vmax + self.setup.goal_tolerance_m
        prof = AlongProfile.build(ag.path, ag.s_m, D, extend, v_now, a_up, a_dn, self.a_geom[ag.vid] * 1.04, vmin)

        def ttime(vc: float) -> float:
            return prof.time_to_goal(vc)

        def cruise(T: float) -> tuple[float, str]:
            if T <= 1e-6 or ttime(vmax) > T:
                return vmax, "late"
            if ttime(vmin) < T:
                return vmin, "early"
            lo, hi = vmin, vmax
            for _ in range(40):
                mid = 0.5 * (lo + hi)
                if ttime(mid) > T:
                    lo = mid
                else:
                    hi = mid
            return 0.5 * (lo + hi), "ok"

        return ttime, cruise, prof

    def _route_R(self, vid: str, speed: float) -> float:
        """Turn radius for routes planned now (m): flyable up to 10 % above the current speed (clipped
        to the band), never more than the radius at v_max."""
        vmin, vmax = self.band[vid]
        return min((1.1 * min(max(speed, vmin), vmax)) ** 2 / self.a_geom[vid], self.turn_R[vid])

    def _route(self, ag: _Agent, pos: np.ndarray, vel: np.ndarray) -> Path:
        """The shortest flyable route from the vehicle's pose to its goal. The turn radius is the
        comfortable one (_route_R) unless the goal lies inside that turn circle: then a fixed-wing
        would have to go the long way round (a loop of several km, which moves the whole team's agreed
        time), so the tightest radius flyable at the current speed (the full lateral limit) is tried
        first."""
        sp = float(np.linalg.norm(vel))
        u = vel / sp if sp > 1e-3 else (ag.goal - pos) / max(float(np.linalg.norm(ag.goal - pos)), _EPS)
        vid = ag.vid
        R = self._route_R(vid, sp)
        circles = self._circles(R)
        first = route_around(pos, ag.goal, circles)[1]
        if turns_long_way(pos, u, R, first):
            v = min(max(sp, self.band[vid][0]), self.band[vid][1])
            for R_try in (v * v / self.a_geom[vid], v * v / self.a_lat[vid]):
                if not turns_long_way(pos, u, R_try, first):
                    R = R_try
                    break
        return build_path(pos, u, ag.goal, R, circles)

    def _set_path(self, ag: _Agent, path: Path, t: float) -> None:
        ag.path = path
        ag.stuck = False
        ag.s_m = 0.0
        ag.last_replan_s = t

    def _new_path(self, ag: _Agent, pos: np.ndarray, vel: np.ndarray, t: float) -> Path:
        """Re-plan the shortest route (becomes the agent's path)."""
        self._set_path(ag, self._route(ag, pos, vel), t)
        assert ag.path is not None
        return ag.path

    def _lengthened_path(self, ag: _Agent, pos: np.ndarray, vel: np.ndarray, T: float, v_now: float, t: float,
                         want: str) -> None:
        """Re-plan with a path long enough to be flown in T (s) at the highest speed from the preferred
        one down to v_min for which the loiter/S-turn geometry exists; turns sized for that speed
        (R = (1.1 v)^2 / a_lat), since the vehicle flies them at it. want: 'longer' (too early) or
        'shorter' (a lengthened path became too long): the new path replaces the current one only if
        it moves the remaining length that way, so a re-plan can never make things worse."""
        vid = ag.vid
        G = self.setup.goal_tolerance_m
        D_now = self._remaining(ag)
        base = self._route(ag, pos, vel)
        vmin, _ = self.band[vid]
        a_up, a_dn = self.accel[vid]
        D0 = max(base.length_m - G, 0.0)
        sp = float(np.linalg.norm(vel))
        u = vel / max(sp, _EPS)
        mode = self.o["lengthening"]
        v_pref = self._pref_speed(vid)
        circles = self._circles(self._route_R(vid, sp))
        chosen: Path | None = None
        # A first turn sized for the current speed with the same 20 % margin as every other turn: at
        # the full lateral limit the autopilot has nothing left to catch up with, and a 6-DOF f16
        # that rolls out of one turn into the other falls behind it for good. Only when nothing fits
        # so is the full limit tried.
        for a_first in (self.a_geom[vid], self.a_lat[vid]):
            for v, phi_max in [(v, 2.0) for v in np.linspace(v_pref, vmin, 6)] + [(vmin, 3.0)]:
                extra = ramp_distance(v_now, float(v), T, a_up, a_dn) - D0
                if extra <= 1.0:
                    chosen = base  # the plain route at this speed is already long enough
                    break
                R_v = float(v) ** 2 / self.a_geom[vid]  # the profile keeps the vehicle at v in these turns
                # Until it has slowed to v (at the along-track limit, plus two steps of autopilot
                # lag) the vehicle flies faster than R_v allows: no weave before that.
                s_free = max(v_now * v_now - float(v) ** 2, 0.0) / (2 * a_dn) + 2 * v_now * self.setup.T_s
                chosen = lengthen(base, pos, u, ag.goal, extra, R_v, mode, phi_max, circles,
                                  R_start=v_now * v_now / a_first, s_free_m=s_free)
                if chosen is not None:
                    break
            if chosen is not None:
                break
        if chosen is None:
            # Nothing fits: one orbit at v_min's radius if that leaves a smaller timing error than
            # flying on early at v_min (late makes the team's value wait for this vehicle).
            # The orbit starts now, so it is no tighter than the current speed allows.
            R_v = max(vmin**2, v_now * v_now) / self.a_geom[vid]
            early_by = T - travel_time(D0, v_now, vmin, a_up, a_dn)
            if mode in ("auto", "loiter") and early_by > 0.5 * 2 * math.pi * R_v / vmin:
                chosen = lengthen(base, pos, u, ag.goal, 2 * math.pi * R_v, R_v, "loiter", circles=circles)
        if chosen is None:
            return
        D_new = max(chosen.length_m - G, 0.0)
        # A new route can be a loop (the goal inside the turn circle from here): longer, but too long
        # to fly in T even at v_max, so it would make the vehicle, and then the team, late.
        reachable = D_new <= ramp_distance(v_now, self.band[vid][1], T, a_up, a_dn)
        if (want == "longer" and D_now + 1.0 < D_new and reachable) or (want == "shorter" and D_new < D_now - 1.0):
            self._set_path(ag, chosen, t)

    def _estimate(self, ag: _Agent, x_meas: np.ndarray, t: float, in_nb: Sequence[str], active: Sequence[str]) -> tuple[np.ndarray, dict]:
        """(position, velocity) the vehicle uses, from the information filter when report noise is set."""
        if self.noise_m <= 0:
            return x_meas, {}
        R = report_covariance(self.noise_m, self.noise_mps)
        sd = np.array([self.noise_m, self.noise_m, self.noise_mps, self.noise_mps])
        if ag.filt is None:
            ag.filt = InformationFilter.empty(float(self.o["process_noise_mps2"]))
            ag.own_filt = InformationFilter.empty(float(self.o["process_noise_mps2"]))
        assert ag.own_filt is not None
        ag.filt.predict(t)
        ag.own_filt.predict(t)
        z_own = x_meas + sd * self.rng.standard_normal(4)
        own = contribution(z_own, R)
        if self.o["observers"] == "in_neighbours":
            observers = list(in_nb)
        elif self.o["observers"] == "all":
            observers = [v for v in active if v != ag.vid]
        else:
            observers = []
        # Each observer measures this vehicle with its own sensor and sends its contribution (i, I).
        contribs = [own] + [contribution(x_meas + sd * self.rng.standard_normal(4), R) for _ in observers]
        ag.filt.fuse(contribs)
        ag.own_filt.fuse([own])
        xf, xo = ag.filt.x, ag.own_filt.x
        diag = {
            "fused_err_m": float(np.linalg.norm(xf[:2] - x_meas[:2])),
            "own_err_m": float(np.linalg.norm(xo[:2] - x_meas[:2])),
            "report_err_m": float(np.linalg.norm(z_own[:2] - x_meas[:2])),
            "n_sources": len(contribs),
        }
        return xf, diag

    # -- the step --------------------------------------------------------------------------------

    def step(self, inp: PlannerInput) -> PlannerOutput:
        t = float(inp.t_s)
        setup = self.setup
        active = [v for v in setup.vehicles if v in set(inp.active)]
        unknown = [v for v in inp.active if v not in setup.vehicles]
        if unknown:
            raise ValueError(f"arrival planner: active vehicle(s) {', '.join(unknown)} not in setup.vehicles")
        in_nb = self.topology.in_neighbours(t, active) if self.coordination else {v: () for v in active}
        # Over the link, a value broadcast by a sender arrives at every aircraft; the receiver keeps
        # those of its in-neighbours (the directed graph is who listens to whom). The delay channel
        # then holds each for at least delay_s after sending (and drops message_loss of them), so a
        # scenario's consensus delay means the same in the linear world, which has no link.
        if self.over_link:
            for t_sent, sender, receiver, xi_abs in inp.messages:
                if receiver in self.agents and sender in in_nb.get(receiver, ()):
                    self.channel.send(Message(float(t_sent), sender, receiver, float(xi_abs) - float(t_sent)))
        # Deliver what arrived by now. Messages to vehicles that left are dropped with them.
        for msg in self.channel.deliver(t):
            ag = self.agents.get(msg.receiver)
            if ag is not None and msg.receiver in active:
                ag.consensus.receive(msg, t)
        for v in list(self.agents):
            if v not in active:
                del self.agents[v]  # left the problem; if it re-joins it starts afresh
        plans: dict[str, Plan] = {}
        stats: list[SolveStats] = []
        arrived: list[str] = []
        info: dict[str, Any] = {
            "eta_s": {},
            "consensus_s": {},
            "predicted_arrival_s": {},
            "speed_cmd_mps": {},
            "speed_limits_mps": {},
            "speed_cap_mps": {},
            "at_speed_limit": {},
            "remaining_m": {},
            "path_length_m": {},
            "path_extra_m": {},
            "path_kind": {},
            "path_deviation_m": {},  # distance off the path before any re-plan this step
            "disagreement_s": {},
            "bound_active": {},
            "status": {},
            "in_neighbours": {v: list(in_nb.get(v, ())) for v in active},
            "messages": [],
            "broadcast": {},  # exchange: link: {vehicle: agreed arrival time (s)} to send over the link
            "filter": {},
            "goals": {},
            "goal_tolerance_m": setup.goal_tolerance_m,
            "coordination": self.coordination,
        }
        for vid in active:
            t_start = time.perf_counter()
            st = inp.states.get(vid)
            if st is None or vid not in inp.goals:
                stats.append(SolveStats(vid, inp.step, time.perf_counter() - t_start, "no_state"))
                continue
            goal = np.asarray(inp.goals[vid], float)
            x_meas = st.as_vector()
            ag = self.agents.get(vid)
            joined = ag is None
            if ag is None:
                ag = _Agent(vid, ConsensusAgent(vid, float("nan"), bool(self.o["delay_compensation"])), joined_s=t)
                self.agents[vid] = ag
            x_est, fdiag = self._estimate(ag, x_meas, t, in_nb.get(vid, ()), active)
            if fdiag:
                info["filter"][vid] = fdiag
            pos, vel = x_est[:2], x_est[2:]
            speed = float(np.linalg.norm(vel))
            vmin, vmax = self.band[vid]
            a_up, a_dn = self.accel[vid]
            R = self.turn_R[vid]
            # Path upkeep: new goal, no path yet, or too far off it.
            dev_lim = float(self.o["replan_deviation_m"]) if self.o["replan_deviation_m"] is not None else 2 * R
            if ag.goal is None or np.linalg.norm(ag.goal - goal) > 1e-6:
                ag.goal = goal
                self._new_path(ag, pos, vel, t)
            else:
                assert ag.path is not None
                s, d = ag.path.project(pos, ag.s_m, back_m=max(2 * speed * setup.T_s, 200.0), ahead_m=max(6 * speed * setup.T_s, 1000.0))
                ag.s_m = s
                info["path_deviation_m"][vid] = float(d)
                missed = (
                    ag.s_m >= ag.path.length_m - 1.0
                    and float(np.linalg.norm(pos - goal)) > setup.goal_tolerance_m
                    and float((goal - pos) @ vel) < 0.0
                )
                if d > dev_lim or missed:
                    # Off the path, or past its end without reaching the goal: a new route (loops back).
                    self._new_path(ag, pos, vel, t)
            D = self._remaining(ag)
            v_now = min(max(speed, 1.0), 10 * vmax)
            ttime, cruise, prof = self._time_model(ag, D, v_now, vmin, vmax)
            if ag.baseline_speed_mps is None:
                ag.baseline_speed_mps = float(min(max(speed, vmin), vmax))
            own_eta = D / v_now
            values: dict[str, float] = {}
            if self.coordination:
                lo = t + ttime(vmax)
                can_lengthen = self.o["lengthening"] != "none"
                # Its latest time is open while it can still lengthen its path; once no lengthened path
                # fits, the time at v_min bounds its value, so the projected consensus moves the team
                # to a time this vehicle can meet instead of one it cannot.
                # Likewise when its value is early by less than lengthening is worth: the team
                # then closes that last gap by meeting it at its v_min time.
                cons = ag.consensus
                t_slow = t + ttime(vmin)
                small_gap = not joined and math.isfinite(cons.xi_s) and 0.0 < cons.xi_s - t_slow <= float(self.o["lengthen_min_early_s"])
                hi = math.inf if can_lengthen and not ag.stuck and not small_gap else t_slow
                if joined or not math.isfinite(cons.xi_s):
                    cons.xi_s = min(max(t + own_eta, lo), hi)
                values = cons.neighbour_values(t, in_nb.get(vid, ()), self.timeout_s)
                w = {s: self.weights.get((s, vid), 1.0) for s in values}
                cons.update(values, w, self.gain, lo, hi)
                info["bound_active"][vid] = bool(cons.xi_s <= lo + 1e-9 or cons.xi_s >= hi - 1e-9)
                disagreement = cons.disagreement_s(values)
                T = cons.xi_s - t
                vc, status = cruise(T)
                margin = float(self.o["lengthen_margin_mps"]) if self.o["lengthen_margin_mps"] is not None else 0.1 * (vmax - vmin)
                settled = disagreement <= float(self.o["settle_tol_s"])
                # Worth lengthening only when the error left at v_min is more than a planner step or
                # two: in the last seconds an S-turn no longer fits and an orbit would overshoot.
                # A stuck vehicle's own value sits at its bound; what it would need to lengthen for
                # is the time its neighbours hold.
                T_len = max([T] + [x - t for x in values.values()]) if ag.stuck else T
                early_by = T_len - ttime(vmin)
                # A stuck vehicle holds the team's value apart by its own bound, so it retries
                # without waiting for agreement.
                too_slow = (
                    can_lengthen and vc < vmin + margin - 1e-9 and (settled or ag.stuck)
                    and early_by > float(self.o["lengthen_min_early_s"])
                )
                # A lengthened path that has become too long (the team moved earlier): shorten it.
                too_long = ag.path is not None and ag.path.extra_m > 0 and status == "late" and settled
                # A failed attempt (no geometry fits) is retried only after 5 steps: the search is the
                # planner's most expensive part and the answer changes slowly.
                if ((too_slow or too_long) and t - ag.last_replan_s >= setup.T_s - 1e-9
                        and t - ag.last_try_s >= 5 * setup.T_s - 1e-9):
                    self._lengthened_path(ag, pos, vel, T_len if too_slow else T, v_now, t, "longer" if too_slow else "shorter")
                    if ag.last_replan_s != t:
                        ag.last_try_s = t
                        ag.stuck = too_slow
                    D = self._remaining(ag)
                    ttime, cruise, prof = self._time_model(ag, D, v_now, vmin, vmax)
                    vc, status = cruise(T)
                    # Lengthening moves this vehicle's earliest time; keep the value feasible for it.
                    lo = t + ttime(vmax)
                    cons.xi_s = max(cons.xi_s, lo)
                xi = cons.xi_s
                if self.over_link:
                    info["broadcast"][vid] = xi  # the harness sends it; absolute agreed arrival time (s)
                else:
                    for r in active:
                        if vid in in_nb.get(r, ()):
                            msg = Message(t, vid, r, xi - t)
                            self.channel.send(msg)
                            info["messages"].append(msg.as_tuple())
            else:
                vc, status = ag.baseline_speed_mps, "baseline"
                disagreement = float("nan")
                xi = t + ttime(vc)
            info["eta_s"][vid] = own_eta
            info["consensus_s"][vid] = xi
            info["predicted_arrival_s"][vid] = t + ttime(vc)
            # What the plan flies over the next step: the cruise speed unless a turn ahead (or the
            # ramp towards vc) holds it lower.
            v_next = float(prof.sample(vc, np.array([self.dt]))[0][0])
            cap = float(min(max(prof.envelope[0], vmin), vmax))
            info["speed_cmd_mps"][vid] = v_next
            info["speed_limits_mps"][vid] = list(self.band[vid])
            info["speed_cap_mps"][vid] = cap
            info["at_speed_limit"][vid] = bool(v_next <= vmin + 1e-6 or v_next >= self.band[vid][1] - 1e-6)
            info["remaining_m"][vid] = D
            assert ag.path is not None
            info["path_length_m"][vid] = ag.path.length_m
            info["path_extra_m"][vid] = ag.path.extra_m
            info["path_kind"][vid] = ag.path.kind
            info["disagreement_s"][vid] = disagreement
            info["status"][vid] = status
            info["goals"][vid] = [float(goal[0]), float(goal[1])]
            plans[vid] = self._plan(ag, t, pos, vel, prof, vc, a_up, a_dn)
            # Arrived: inside the tolerance circle now, or crossed it since the last step (at 200 m/s a
            # 1 s step is longer than the circle's chord, so a vehicle can pass through between steps).
            here = x_meas[:2]
            prev = ag.prev_pos if ag.prev_pos is not None else here
            if _segment_point_dist(prev, here, goal) <= setup.goal_tolerance_m:
                arrived.append(vid)
            ag.prev_pos = here.copy()
            stats.append(
                SolveStats(vid, inp.step, time.perf_counter() - t_start, status, extra={"joined": joined})
            )
        self._last_t = t
        return PlannerOutput(plans=plans, stats=stats, arrived=tuple(arrived), info=info)

    def _plan(self, ag: _Agent, t: float, pos: np.ndarray, vel: np.ndarray, prof: AlongProfile, vc: float,
              a_up: float, a_dn: float) -> Plan:
        """The along-path speed profile (cruise vc) sampled at t + j dt, flown by a ZOH double
        integrator from the vehicle's (estimated) state pos, vel."""
        assert ag.path is not None
        n = max(self.setup.horizon, 2)
        times = np.arange(n + 1) * self.dt
        v, s = prof.sample(vc, times)
        sj = ag.s_m + s
        pr = ag.path.point(sj)
        vr = ag.path.tangent(sj) * v[:, None]
        P, V, A = zoh_track(
            pos, vel, pr, vr, self.dt, band_mps=self.band[ag.vid], accel_mps2=(a_up, a_dn),
            a_lat_max_mps2=self.a_lat[ag.vid],
        )
        dist_goal = np.linalg.norm(P - ag.goal, axis=1)
        inside = np.nonzero(dist_goal <= self.setup.goal_tolerance_m)[0]
        return Plan(
            vehicle=ag.vid,
            t0_s=t,
            dt_s=self.dt,
            positions_m=P,
            velocities_mps=V,
            accels_mps2=A,
            arrival_step=int(inside[0]) if len(inside) else None,
        )
