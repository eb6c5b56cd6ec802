"""Shortest flyable routes: around threat circles (visibility graph) and with corners filleted to the turn
radius, after the initial turn from the vehicle's heading.

Units: m, rad; frame ENU (x east, y north). Pure: numpy only.
"""
from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from planners.arrival.path import EPS, Path, arc_points, segment_point_dist, turn_to


def _segment_hits_circle(a: np.ndarray, b: np.ndarray, c: np.ndarray, r: float) -> bool:
    """True when the segment a-b passes inside the circle (centre c, radius r in m)."""
    return segment_point_dist(a, b, c) < r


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
        if l1 < EPS or l2 < EPS:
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
        out.extend(arc_points(centre, r, a0, side * theta))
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


def build_path(p: np.ndarray, u: np.ndarray, goal: np.ndarray, R: float, circles) -> Path:
    """Shortest flyable route from (p, heading u) to goal: initial turn of radius R, threat detour,
    corners filleted to R."""
    pts = base_route(p, u, goal, R, circles)
    arc = turn_to(p, u, R, route_around(p, goal, circles)[1])
    n_fixed = 0 if arc is None else len(arc)
    return Path.from_points(_poly_with_fillets(pts, n_fixed, R))
