"""Speed along a path: constant-acceleration ramps, the travel time they give, and the along-path profile
(slow before turns, speed up after them) that is both the consensus's time model and the plan's speed.

Units: m, s, m/s, m/s^2. Pure: numpy only.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from planners.arrival.path import EPS, Path


def ramp_distance(v0: float, vc: float, T: float, a_up: float, a_dn: float) -> float:
    """Distance (m) flown in time T (s) starting at v0, changing speed at a_up/a_dn (> 0, m/s^2)
    towards vc and holding vc once reached."""
    if T <= 0:
        return 0.0
    a = a_up if vc >= v0 else a_dn
    tr = abs(vc - v0) / max(a, EPS)
    if tr >= T:
        sgn = 1.0 if vc >= v0 else -1.0
        return v0 * T + sgn * 0.5 * a * T * T
    return 0.5 * (v0 + vc) * tr + vc * (T - tr)


def travel_time(D: float, v0: float, vc: float, a_up: float, a_dn: float) -> float:
    """Time (s) to fly D (m) from v0 ramping to vc and holding it."""
    if D <= 0:
        return 0.0
    a = a_up if vc >= v0 else a_dn
    tr = abs(vc - v0) / max(a, EPS)
    dr = 0.5 * (v0 + vc) * tr
    if dr >= D:
        sgn = 1.0 if vc >= v0 else -1.0
        # v0 t + sgn a t^2 / 2 = D
        if sgn > 0:
            return (-v0 + math.sqrt(v0 * v0 + 2 * a * D)) / a
        disc = v0 * v0 - 2 * a * D
        return (v0 - math.sqrt(max(disc, 0.0))) / a
    return tr + (D - dr) / max(vc, EPS)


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
    def build(cls, path: Path, s0: float, D: float, extend_m: float, v0: float, a_up: float, a_dn: float,
              a_lat_mps2: float, v_floor_mps: float, step_m: float = 100.0) -> AlongProfile:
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


@dataclass(frozen=True)
class TimeModel:
    """A vehicle's arrival-time model for the rest of its path: time(vc) = time (s) to fly the remaining
    length at cruise vc (m/s) along ``profile`` (slowing for every turn ahead, speeding up after it);
    cruise(T) = the cruise speed that takes T (s) inside [v_min, v_max]. The plan flies the same profile,
    so the time it takes is the time the consensus was told."""

    profile: AlongProfile
    v_min: float
    v_max: float

    def time(self, vc: float) -> float:
        return self.profile.time_to_goal(vc)

    def cruise(self, T: float) -> tuple[float, str]:
        """(vc, status): vc with time(vc) = T and 'ok', or the band's limit and 'late' (even v_max takes
        longer than T) or 'early' (even v_min takes less). By bisection: time(vc) falls as vc rises."""
        vmin, vmax = self.v_min, self.v_max
        if T <= 1e-6 or self.time(vmax) > T:
            return vmax, "late"
        if self.time(vmin) < T:
            return vmin, "early"
        lo, hi = vmin, vmax
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            if self.time(mid) > T:
                lo = mid
            else:
                hi = mid
        return 0.5 * (lo + hi), "ok"
