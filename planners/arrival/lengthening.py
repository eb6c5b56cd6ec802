"""Making a path longer on purpose, so that a vehicle that would arrive early can fly at a speed with
margin both ways instead of at its minimum: a loiter orbit when the extra length is at least one orbit,
S-turns on the longest straight otherwise, or a dogleg from the vehicle when neither fits. Every candidate
keeps clear of the threat circles.

Units: m, rad; frame ENU (x east, y north). Pure: numpy only.
"""
from __future__ import annotations

import math

import numpy as np

from planners.arrival.path import Path, arc_from_pose, arc_points, turn_side


def weave(a: np.ndarray, e: np.ndarray, R: float, phi: float, n_cells: int) -> np.ndarray:
    """S-turns from a along unit direction e: n_cells cells of arcs (left phi, right 2 phi, left phi),
    radius R. Each cell ends on the line with the original heading, 4 R sin(phi) further on, having flown
    4 R phi (m): the stretch phi / sin(phi) is continuous in phi and the curvature is 1/R throughout."""
    psi = math.atan2(e[1], e[0])
    out = []
    p = np.asarray(a, float)
    for _ in range(n_cells):
        for side, sw in ((1.0, phi), (-1.0, 2 * phi), (1.0, phi)):
            pts, p, psi = arc_from_pose(p, psi, side, R, sw)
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
        loop = arc_points(c, R_l, a0, side * 2 * math.pi * k)
        out = Path.from_points(np.vstack([p[None, :], loop, base.pts[1:]]), extra_m=2 * math.pi * k * R_l, kind="loiter")
        if clear_of(out, circles):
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
        if clear_of(out, circles):
            return out
        break
    if len(base.pts) and not circles_on_route(base, circles):
        leg = dogleg(p, u, goal, base.length_m + extra_m, R, circles, R_first=R_start)
        if leg is not None:
            leg.extra_m = leg.length_m - base.length_m
            return leg
    return None


def circles_on_route(base: Path, circles) -> bool:
    """True when the route had to go round a threat (the dogleg from the start would ignore that
    detour's shape, so it is only used on threat-free routes)."""
    for c, r in circles:
        if np.min(np.linalg.norm(base.pts - c, axis=1)) < 1.5 * r:
            return True
    return False


def clear_of(path: Path, circles) -> bool:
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
        pts1, q, hdg = arc_from_pose(p, psi0, side, R1, psi)
        uu = np.array([math.cos(hdg), math.sin(hdg)])
        w = q + uu * ell
        d = goal - w
        back = 1.0 if (uu[0] * d[1] - uu[1] * d[0]) >= 0 else -1.0
        arc2 = turn_side(w, uu, R, goal, back)  # the short way only: no loop-the-loop jumps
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
                if abs(cand.length_m - target_m) <= tol and clear_of(cand, circles):
                    if best is None or abs(cand.length_m - target_m) < abs(best.length_m - target_m):
                        best = cand
        if best is not None:
            return best  # the smallest turn-away angle that works: the gentlest detour
    return None


# --------------------------------------------------------------------------------------------------
# Speed profile
