"""Separation between aircraft over continuous time, from a world's truth.

The planner's metric is the inf-norm of the horizontal offset (the box of side 2L the MILP keeps clear);
the operational figures are horizontal (Euclidean) and vertical distances. Separation counts only while
both aircraft of a pair are in the problem.

Between truth samples:
* linear world: the motion is an exact ZOH parabola per segment, so the continuous-time minimum is
  exact (:func:`min_separation_exact` on every overlapping pair of segments);
* JSBSim world: the truth is sampled; between samples the offset is bounded from the samples: the
  inf-norm of the linear interpolation of the offset, minus the largest deviation of a path from its
  chord, A h^2 / 8 for a relative acceleration bounded by A over a sample interval h. A is each
  aircraft's largest sampled acceleration (finite differences of the truth velocity), so the bound is
  as good as the sampling rate (>= 10 Hz) resolves the manoeuvres.
Units: m, s, m/s, m/s^2.
"""
from __future__ import annotations

from collections.abc import Mapping
from itertools import combinations
from typing import Any

import numpy as np

from harness.sim.results import WorldResult


def _roots(c0: float, c1: float, c2: float) -> list[float]:
    if abs(c2) < 1e-15:
        return [-c0 / c1] if abs(c1) > 1e-15 else []
    disc = c1 * c1 - 4 * c2 * c0
    if disc < 0:
        return []
    sq = np.sqrt(disc)
    return [(-c1 - sq) / (2 * c2), (-c1 + sq) / (2 * c2)]


def min_separation_exact(xa: np.ndarray, aa: np.ndarray, xb: np.ndarray, ab: np.ndarray, T: float) -> tuple[float, float]:
    """Exact minimum over [0, T] of ||r_a(t) - r_b(t)||_inf for two ZOH double integrators.

    xa, xb: states (4,) = (x, y, vx, vy) at the start; aa, ab: constant accelerations (2,). Returns
    (minimum (m), time of the minimum (s) after the start). The minimum of max(|dx|, |dy|) of two
    parabolas lies at an endpoint, a root or vertex of dx or dy, or where dx = +-dy: all roots of
    quadratics, enumerated.
    """
    d = np.asarray(xa, float) - np.asarray(xb, float)
    da = np.asarray(aa, float) - np.asarray(ab, float)
    cx = (d[0], d[2], 0.5 * da[0])
    cy = (d[1], d[3], 0.5 * da[1])
    cand = [0.0, T]
    for c in (cx, cy):
        cand += _roots(*c)
        if abs(c[2]) > 1e-15:
            cand.append(-c[1] / (2 * c[2]))
    for sg in (1.0, -1.0):
        cand += _roots(cx[0] - sg * cy[0], cx[1] - sg * cy[1], cx[2] - sg * cy[2])
    ts = np.clip(np.array([t for t in cand if np.isfinite(t)]), 0.0, T)
    dx = cx[0] + cx[1] * ts + cx[2] * ts**2
    dy = cy[0] + cy[1] * ts + cy[2] * ts**2
    vals = np.maximum(np.abs(dx), np.abs(dy))
    i = int(np.argmin(vals))
    return float(vals[i]), float(ts[i])


def _propagate(row: np.ndarray, t: float) -> np.ndarray:
    """State (4,) at time t of a segment row (t0, t1, x, y, vx, vy, ax, ay, active)."""
    tau = t - row[0]
    return np.array([row[2] + row[4] * tau + 0.5 * row[6] * tau * tau, row[3] + row[5] * tau + 0.5 * row[7] * tau * tau,
                     row[4] + row[6] * tau, row[5] + row[7] * tau])


def exact_min_separation(result: WorldResult, setup: Any = None) -> dict[tuple[str, str], tuple[float, float]]:
    """Exact continuous-time minimum inf-norm separation (m) and its time (s) per pair, over the time both
    were in the problem, from the ZOH segments of a linear-world result. Pairs never in the problem
    together get (inf, nan). ``setup`` is accepted for older callers and not needed."""
    segs = result.segments
    out = {}
    for a, b in combinations(list(segs), 2):
        best = (float("inf"), float("nan"))
        sa, sb = segs[a], segs[b]
        for ra in sa[sa[:, 8] > 0.5]:
            ov = sb[(sb[:, 8] > 0.5) & (sb[:, 0] < ra[1] - 1e-12) & (sb[:, 1] > ra[0] + 1e-12)]
            for rb in ov:
                t0, t1 = max(ra[0], rb[0]), min(ra[1], rb[1])
                m, tm = min_separation_exact(_propagate(ra, t0), ra[6:8], _propagate(rb, t0), rb[6:8], t1 - t0)
                if m < best[0]:
                    best = (m, t0 + tm)
        out[(a, b)] = best
    return out


def _aligned(world: WorldResult, a: str, b: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Times and indices into tracks a and b at common sample times (the tracks share the truth clock)."""
    ta, tb = world.tracks[a].t_s, world.tracks[b].t_s
    ka, kb = np.round(ta * 1e6).astype(np.int64), np.round(tb * 1e6).astype(np.int64)
    common, ia, ib = np.intersect1d(ka, kb, assume_unique=False, return_indices=True)
    return common / 1e6, ia, ib


def pair_series(world: WorldResult) -> dict[tuple[str, str], dict[str, np.ndarray]]:
    """Per pair (a, b): t_s, sep_inf_m (planner metric), horizontal_m, vertical_m, active (both in the
    problem), at the common truth samples. Inactive samples are kept (active False) for plots."""
    out: dict[tuple[str, str], dict[str, np.ndarray]] = {}
    for a, b in combinations(world.tracks, 2):
        t, ia, ib = _aligned(world, a, b)
        A, B = world.tracks[a], world.tracks[b]
        d = A.pos_m[ia] - B.pos_m[ib]
        out[(a, b)] = {
            "t_s": t,
            "sep_inf_m": np.max(np.abs(d[:, :2]), axis=1),
            "horizontal_m": np.hypot(d[:, 0], d[:, 1]),
            "vertical_m": np.abs(d[:, 2]),
            "active": A.active[ia] & B.active[ib],
            "ia": ia,
            "ib": ib,
        }
    return out


def max_sampled_accel(world: WorldResult) -> dict[str, float]:
    """Per aircraft the largest horizontal acceleration per axis seen between truth samples (m/s^2)."""
    out = {}
    for v, tr in world.tracks.items():
        if tr.t_s.size < 2:
            out[v] = 0.0
            continue
        dv = np.diff(tr.vel_mps[:, :2], axis=0)
        dt = np.diff(tr.t_s)[:, None]
        acc = np.abs(dv / np.where(dt > 0, dt, np.inf))
        out[v] = float(np.nanmax(acc)) if acc.size else 0.0
    return out


def chord_min_inf(d0: np.ndarray, d1: np.ndarray) -> np.ndarray:
    """Minimum over s in [0, 1] of ||d0 + s (d1 - d0)||_inf, row-wise for offsets (n, 2) (m).

    The function is convex and piecewise linear: its minimum is at an endpoint, a zero of one axis,
    or where |dx| = |dy|."""
    dd = d1 - d0
    cands = [np.zeros(len(d0)), np.ones(len(d0))]
    with np.errstate(divide="ignore", invalid="ignore"):
        for ax in (0, 1):
            cands.append(-d0[:, ax] / dd[:, ax])
        for sg in (1.0, -1.0):
            cands.append(-(d0[:, 0] - sg * d0[:, 1]) / (dd[:, 0] - sg * dd[:, 1]))
    best = np.full(len(d0), np.inf)
    for s in cands:
        s = np.clip(np.nan_to_num(s, nan=0.0, posinf=0.0, neginf=0.0), 0.0, 1.0)[:, None]
        best = np.minimum(best, np.max(np.abs(d0 + s * dd), axis=1))
    return best


def intersample_lower_bound(world: WorldResult, series: Mapping[tuple[str, str], Mapping[str, np.ndarray]] | None = None
                            ) -> dict[tuple[str, str], float]:
    """Per pair a lower bound (m) of the inf-norm separation over continuous time while both were in the
    problem, from the sampled truth (see the module doc); inf for pairs never in the problem together."""
    series = pair_series(world) if series is None else series
    amax = max_sampled_accel(world)
    out = {}
    for (a, b), s in series.items():
        act = s["active"]
        both = act[:-1] & act[1:]
        if not both.any():
            out[(a, b)] = float("inf") if not act.any() else float(np.min(s["sep_inf_m"][act]))
            continue
        A, B = world.tracks[a], world.tracks[b]
        d = A.pos_m[s["ia"], :2] - B.pos_m[s["ib"], :2]
        i = np.flatnonzero(both)
        h = s["t_s"][i + 1] - s["t_s"][i]
        lo = chord_min_inf(d[i], d[i + 1]) - (amax[a] + amax[b]) * h * h / 8.0
        out[(a, b)] = float(min(lo.min(), np.min(s["sep_inf_m"][act])))
    return out
