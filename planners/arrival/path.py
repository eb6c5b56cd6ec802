"""Paths and turns: a dense polyline with arc length, and the constant-radius arcs a fixed-wing flies.

A :class:`Path` is what every vehicle flies and what the speed profile is computed along; the arc
helpers here (turn towards a point, arc from a pose) are the primitives routes and lengthened paths are
built from. Units: m, rad; frame ENU (x east, y north). Pure: numpy only.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# Lengths and squared lengths below this (m, m^2) count as zero (guards divisions).
EPS = 1e-9


@dataclass
class Path:
    """A dense polyline pts (M, 2) with cumulative arc length cum (M,) (m). extra_m: length added on
    purpose (loiter/S-turn) over the shortest route; kind: 'route' | 'loiter' | 'sturn'."""

    pts: np.ndarray
    cum: np.ndarray
    extra_m: float = 0.0
    kind: str = "route"

    @classmethod
    def from_points(cls, pts: np.ndarray, extra_m: float = 0.0, kind: str = "route") -> Path:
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
        return self.cum[1:-1], dh / np.maximum(0.5 * (ds[1:] + ds[:-1]), EPS)

    def point(self, s: np.ndarray | float) -> np.ndarray:
        """Point(s) at arc length s; past the end the last segment continues straight."""
        s = np.atleast_1d(np.asarray(s, float))
        idx = np.clip(np.searchsorted(self.cum, s, side="right") - 1, 0, len(self.cum) - 2)
        seg = self.pts[idx + 1] - self.pts[idx]
        seg_len = self.cum[idx + 1] - self.cum[idx]
        u = seg / np.maximum(seg_len, EPS)[:, None]
        return self.pts[idx] + u * (s - self.cum[idx])[:, None]

    def tangent(self, s: np.ndarray | float) -> np.ndarray:
        """Unit tangent(s): the segment directions, interpolated linearly in s between segment
        midpoints, so the dense polyline reads as a smooth curve."""
        s = np.atleast_1d(np.asarray(s, float))
        seg = np.diff(self.pts, axis=0)
        seg_len = np.diff(self.cum)
        dirs = seg / np.maximum(seg_len, EPS)[:, None]
        mids = 0.5 * (self.cum[:-1] + self.cum[1:])
        tx = np.interp(s, mids, dirs[:, 0])
        ty = np.interp(s, mids, dirs[:, 1])
        d = np.column_stack([tx, ty])
        n = np.linalg.norm(d, axis=1)
        return d / np.maximum(n, EPS)[:, None]

    def project(self, p: np.ndarray, s_hint: float, back_m: float, ahead_m: float) -> tuple[float, float]:
        """Arc length of the nearest point to p within [s_hint - back_m, s_hint + ahead_m]; and the
        distance to it (m). The window keeps a loiter orbit from short-cutting to its crossing point."""
        lo = max(int(np.searchsorted(self.cum, s_hint - back_m, side="right")) - 1, 0)
        hi = min(max(int(np.searchsorted(self.cum, s_hint + ahead_m, side="left")), lo + 1), len(self.cum) - 1)
        a = self.pts[lo:hi]
        b = self.pts[lo + 1 : hi + 1]
        ab = b - a
        L2 = np.maximum(np.einsum("ij,ij->i", ab, ab), EPS)
        tt = np.clip(np.einsum("ij,ij->i", p - a, ab) / L2, 0.0, 1.0)
        q = a + ab * tt[:, None]
        d = np.linalg.norm(q - p, axis=1)
        k = int(np.argmin(d))
        return float(self.cum[lo + k] + tt[k] * math.sqrt(L2[k])), float(d[k])


def arc_points(c: np.ndarray, R: float, a0: float, sweep: float, step_rad: float = math.radians(1.0)) -> np.ndarray:
    """Points on a circle (centre c, radius R) from angle a0 through signed sweep (rad), a0 excluded."""
    n = max(int(math.ceil(abs(sweep) / step_rad)), 1)
    ang = a0 + sweep * np.arange(1, n + 1) / n
    return c + R * np.column_stack([np.cos(ang), np.sin(ang)])


def turn_to(p: np.ndarray, u: np.ndarray, R: float, w: np.ndarray) -> np.ndarray | None:
    """Arc of radius R from p (unit heading u) turning until the heading points at w; returns the arc's
    points (the last is the tangent point), or None when no turn is needed. Turns towards w's side, or
    the other way round when w lies inside that turn circle (the long way, as a fixed-wing must)."""
    pref = turn_side_towards(p, u, w)
    if pref is None:
        return None
    for side in (pref, -pref):
        arc = turn_side(p, u, R, w, side)
        if arc is not None:
            return arc
    return None


def turns_long_way(p: np.ndarray, u: np.ndarray, R: float, w: np.ndarray) -> bool:
    """True when reaching w from (p, heading u) with turns of radius R means turning away from it
    (w lies inside the turn circle on its own side)."""
    pref = turn_side_towards(p, u, w)
    return pref is not None and turn_side(p, u, R, w, pref) is None


def turn_side_towards(p: np.ndarray, u: np.ndarray, w: np.ndarray) -> float | None:
    """+1 (left) or -1 (right): the side of (p, heading u) that w lies on; None when no turn is
    needed (w is at p, or dead ahead)."""
    d = w - p
    cross = u[0] * d[1] - u[1] * d[0]
    dist = float(np.linalg.norm(d))
    if dist < EPS or (abs(cross) / dist < 1e-4 and float(u @ d) > 0):
        return None
    return 1.0 if cross >= 0 else -1.0


def turn_side(p: np.ndarray, u: np.ndarray, R: float, w: np.ndarray, side: float) -> np.ndarray | None:
    """Arc of radius R (m) from p (unit heading u) turning to one side (+1 left, -1 right) until the
    heading points at w; its points (the last is the tangent point), or None when w lies inside that
    turn circle (no tangent from it) or no turn is needed."""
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
    return arc_points(c, R, a0, sweep)


def arc_from_pose(p: np.ndarray, psi: float, side: float, R: float, sweep: float) -> tuple[np.ndarray, np.ndarray, float]:
    """Arc of radius R from position p with heading angle psi (rad from +x), turning left (side=+1)
    or right (-1) through sweep > 0 (rad). Returns (points without p, end point, end heading)."""
    c = p + side * R * np.array([-math.sin(psi), math.cos(psi)])
    a0 = math.atan2(p[1] - c[1], p[0] - c[0])
    pts = arc_points(c, R, a0, side * sweep)
    return pts, pts[-1], psi + side * sweep


def segment_point_dist(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> float:
    """Distance (m) from point c to the segment a-b."""
    ab = b - a
    L2 = float(ab @ ab)
    t = 0.0 if L2 < EPS else float(np.clip((c - a) @ ab / L2, 0.0, 1.0))
    return float(np.linalg.norm(a + t * ab - c))
