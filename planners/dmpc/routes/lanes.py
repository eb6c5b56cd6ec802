"""Routes as the DMPC's receding terminal sets sees them: legs as lanes, progress along them, cost-to-go.

A route is the vehicle's start followed by its waypoints (the last being the goal), in the planner's
local ENU frame (m). Each leg i (from point i to point i+1) is a :class:`Lane`: the straight line
through the leg's origin with unit direction d and left normal n = (-d_y, d_x). A position r has
along-track coordinate ``along(r) = d . (r - origin)`` (m) and cross-track ``cross(r) = n . (r - origin)``
(m); a velocity v has ``d . v`` along and ``n . v`` across (m/s).

Cost-to-go along the route (receding horizon with a cost-to-go, after Bellingham, Richards and How):
from along-track position a on lane i, the rest of the route is ``|length_i - a| + rest_i`` (m),
rest_i the summed length of the legs after leg i. The absolute value makes an overshoot of the leg's
end waypoint cost as much as falling short of it, so staying on a leg past its end never looks like
progress. Converted to planner steps by the vehicle's top speed, it is added to the horizon length, so
a plan that ends on a lane always costs more than any plan that arrives within the horizon.

Offset lanes (:func:`offset_lane`): parallel to a leg, to its right (preferred: traffic keeps right) or
left. Two aircraft on reciprocal routes over the same line cannot be ordered (one must pass through the
other), and aircraft converging at a shallow angle need long gaps; an offset separates them in space
instead. Offsets on both sides: reciprocal lines a little apart on the "wrong" side for keeping right
are passed by one aircraft moving left, without waiting for the other to move.

Waypoint altitudes and times are not used here (the planner is 2-D and minimises time).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# Legs shorter than this (m) are merged away: a repeated waypoint has no direction.
MIN_LEG_M = 1.0


@dataclass(frozen=True)
class Lane:
    """Leg ``index`` of a route as a line: origin (2,) m, unit direction d (2,), length_m of the leg,
    rest_m the route length after it (m), final: the leg ends at the goal."""

    index: int
    origin: np.ndarray
    d: np.ndarray
    length_m: float
    rest_m: float
    final: bool
    offset: int = 0  # parallel to the leg, this many offset steps to its right (negative: left; 0: the leg)

    @property
    def n(self) -> np.ndarray:
        """Left unit normal (2,)."""
        return np.array([-self.d[1], self.d[0]])

    @property
    def end(self) -> np.ndarray:
        """The leg's end waypoint (2,) m."""
        return self.origin + self.length_m * self.d

    def along(self, r: np.ndarray) -> float:
        """Along-track coordinate (m) of position r (2,)."""
        return float(self.d @ (np.asarray(r, float) - self.origin))

    def cross(self, r: np.ndarray) -> float:
        """Cross-track coordinate (m, positive left of the lane) of position r (2,)."""
        return float(self.n @ (np.asarray(r, float) - self.origin))

    def remaining_m(self, along: float) -> float:
        """Route length (m) left from along-track position ``along`` on this lane."""
        return abs(self.length_m - along) + self.rest_m


@dataclass(frozen=True)
class Route:
    """A vehicle's route: its lanes in order (at least one; the last ends at the goal)."""

    lanes: tuple[Lane, ...]

    @property
    def goal(self) -> np.ndarray:
        return self.lanes[-1].end

    @property
    def length_m(self) -> float:
        return float(sum(l.length_m for l in self.lanes))

    @classmethod
    def through(cls, start: np.ndarray, waypoints: np.ndarray) -> Route:
        """The route from ``start`` (2,) through ``waypoints`` (n, 2), the last being the goal (m).
        Raises ValueError when the goal is the start (no direction to fly)."""
        pts = [np.asarray(start, float).reshape(2)]
        for w in np.asarray(waypoints, float).reshape(-1, 2):
            if np.linalg.norm(w - pts[-1]) >= MIN_LEG_M:
                pts.append(w.copy())
        if len(pts) < 2:
            raise ValueError("route: the goal is at the start")
        lengths = [float(np.linalg.norm(b - a)) for a, b in zip(pts[:-1], pts[1:])]
        lanes = []
        for i, (a, b) in enumerate(zip(pts[:-1], pts[1:])):
            lanes.append(Lane(index=i, origin=a, d=(b - a) / lengths[i], length_m=lengths[i],
                              rest_m=float(sum(lengths[i + 1:])), final=i == len(lengths) - 1))
        return cls(tuple(lanes))

    def options(self, leg: int, offset_m: float = 0.0, n_offsets: int = 0) -> tuple[Lane, ...]:
        """The lanes a plan made on leg ``leg`` may end on: that leg, ``n_offsets`` lanes parallel to it
        on each side at 1, 2, .. times ``offset_m`` (m) (right ones first), and the next leg (the turn
        onto it happens inside the horizon)."""
        here = self.lanes[leg]
        ks = list(range(1, n_offsets + 1)) + [-k for k in range(1, n_offsets + 1)]
        out = [here] + [offset_lane(here, k, offset_m) for k in ks]
        return tuple(out + list(self.lanes[leg + 1:leg + 2]))


def offset_lane(lane: Lane, k: int, offset_m: float) -> Lane:
    """The lane parallel to ``lane``, k * offset_m (m) to its right (left for k < 0): traffic on reciprocal
    or converging routes moves off its route to pass (keeping right, as strategic lateral offsets do, by
    preference) and comes back after."""
    return Lane(index=lane.index, origin=lane.origin - k * offset_m * lane.n, d=lane.d, length_m=lane.length_m,
                rest_m=lane.rest_m, final=lane.final, offset=k)


def on_lane(lane: Lane, r: np.ndarray, v: np.ndarray, tol: float) -> bool:
    """The state (r (2,) m, v (2,) m/s) is on the lane and flying along it, to tol (m, m/s)."""
    return abs(lane.cross(r)) <= tol and abs(float(lane.n @ v)) <= tol and float(lane.d @ v) > 0.0
