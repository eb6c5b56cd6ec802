"""Avoidance with eight faces, for the sub-problems of runs that fly routes (planners/dmpc/routes/route_planner.py).

The sampled avoidance of planners/dmpc/avoidance.py asks, on every interval j -> j+1, that one face of the
box ||r_p - r_q||_inf >= L' + b hold at both ends. Here the faces are the four of the box and the four
diagonal half-planes n . (r_p - r_q) >= (L' + b) |n|_1 with n = (+-1, +-1): each excludes the box (the box's
largest n . D is (L' + b) |n|_1), and the sampled-separation argument of planners/model/margins.py carries over
face by face: along n the relative position is a parabola of curvature at most |n|_1 times the per-axis
one, so a chord at (L' + b) |n|_1 keeps n . D >= (L + b) |n|_1 between the samples, and the position
margins enter as a |n|_1. Why more faces: two continuations passing diagonally (reciprocal routes at
45 degrees, a crossing's corner) hold a diagonal face for ever where no axis face holds across one step,
so the ordering region of planners/dmpc/terminal_sets.py shrinks to what the geometry needs.

Every vehicle of such a run is solved with these faces, so the constraint that one vehicle's plan met is
the one the other vehicle's candidate is checked against.
"""
from __future__ import annotations

import numpy as np

from planners.dmpc.problem import Build, RowBlock, Traj, VehVars
from planners.milp.container import INF

# Integer face normals n: the half-plane n . (r_p - r_q) >= (L' + b) |n|_1.
FACES8 = np.array([(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)], float)
NORM1 = np.sum(np.abs(FACES8), axis=1)


def _extent(lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """min and max (n, 8) of n_f . D over the per-axis boxes lo <= D <= hi (n, 2)."""
    a = lo[:, None, :] * FACES8[None, :, :]
    b = hi[:, None, :] * FACES8[None, :, :]
    return np.sum(np.minimum(a, b), axis=2), np.sum(np.maximum(a, b), axis=2)


def add_avoidance8(bd: Build, vp: VehVars, Lb: np.ndarray, rq: np.ndarray, T_q: int, groups: list) -> None:
    """Avoidance of vehicle p against a fixed trajectory rq (grid positions, T_q intervals), Lb[j] = L' +
    b_pq(j) (m), as planners/dmpc/avoidance.py:add_avoidance but with the eight faces. ``groups`` gets one
    (interval j, binary columns, their faces, rq, Lb) per interval with binaries (for :func:`localize8`)."""
    m = bd.milp
    n_int = min(vp.H, T_q)
    if n_int <= 0:
        return
    n = n_int + 1
    Lb = np.asarray(Lb, float)[:n]
    r = np.asarray(rq, float)[:n]
    thr = Lb[:, None] * NORM1[None, :]  # (n, 8)
    mins, _ = _extent(vp.lo[:n] - r, vp.hi[:n] - r)
    pmn, pmx = _extent(vp.plo[:n] - r, vp.phi[:n] - r)
    certain = pmn >= thr  # (no tolerance: a face is taken as certain only when it is)
    can = pmx >= thr - bd.tol
    certain_int = certain[:-1] & certain[1:]
    can_int = can[:-1] & can[1:]
    block = RowBlock(bd)
    row = block.row

    # intervals where some face holds for every reachable pair of positions need nothing (most of them)
    certain_any = certain_int.any(axis=1)
    bd.n_intervals += n_int
    bd.n_pairs_pruned += int(np.count_nonzero(certain_any))
    for j in np.flatnonzero(~certain_any).tolist():
        act = vp.act(j)
        if not act:
            continue
        possible = [f for f in range(8) if can_int[j, f]]
        if not possible:
            row(act, [1.0] * len(act), -INF, 0.0)  # no face can hold: p must have arrived before it
            continue
        zc = [int(c) for c in m.add_binaries(len(possible))]
        bd.n_bin_avoid += len(possible)
        bd.avoid_interval.update((c, j) for c in zc)
        for z, f in zip(zc, possible):
            nf = FACES8[f]
            for t in (j, j + 1):
                M = thr[t, f] - mins[t, f]
                if M <= 0:
                    continue
                # n_f . r_p - M z >= thr + n_f . r_q - M
                row([vp.xcols[t, 0], vp.xcols[t, 1], z], [nf[0], nf[1], -M], float(thr[t, f] + nf @ r[t] - M),
                    INF, z)
        row(zc + act, [1.0] * len(zc) + [-1.0] * len(act), 0.0, INF)  # cover: sum z >= (interval flown)
        bd.groups.append(list(zc))
        bd.fixed_bins.extend(zc)
        groups.append((j, list(zc), list(possible), r, Lb))
    block.flush()


def _faces_held(xs: np.ndarray, rq: np.ndarray, Lb: np.ndarray, n: int, tol: float) -> np.ndarray:
    """(n, 8): face f holds at both ends of interval j (to tol)."""
    D = xs[:n + 1, :2] - rq[:n + 1]
    held = D @ FACES8.T >= (Lb[:n + 1, None] * NORM1[None, :]) - tol
    return held[:-1] & held[1:]


def pair_ok8(tr: Traj, rq: np.ndarray, T_q: int, Lb: np.ndarray, tol: float) -> bool:
    """Every interval both fly has a face (of the eight) at both ends."""
    n = min(tr.arrival, T_q)
    return n <= 0 or bool(np.all(np.any(_faces_held(tr.xs, rq, Lb, n, tol), axis=1)))


def check_pair8(tr: Traj, rq: np.ndarray, T_q: int, Lb: np.ndarray, tol: float) -> list[str]:
    """Violations (text) of the eight-face interval avoidance of tr against positions rq."""
    n = min(tr.arrival, T_q)
    if n <= 0:
        return []
    ok = np.any(_faces_held(tr.xs, rq, Lb, n, tol), axis=1)
    out = []
    for j in np.nonzero(~ok)[0]:
        d0 = np.max(np.abs(tr.xs[j, :2] - rq[j]))
        d1 = np.max(np.abs(tr.xs[j + 1, :2] - rq[j + 1]))
        out.append(f"separation on step {j}->{j + 1}: {d0:.4g}, {d1:.4g} vs {Lb[j]:.4g}, {Lb[j + 1]:.4g}")
    return out


def localize8(bd: Build, inc: Traj, groups: list, radius: float, tol: float) -> int:
    """planners/dmpc/anchored.py:localize for the eight faces: on intervals where the incumbent keeps farther
    than radius x (L' + b) from the other's region, only the faces it satisfies stay allowed. Returns the
    number of binaries fixed."""
    n_fixed = 0
    xs = inc.xs
    for j, cols, faces, r, Lb in groups:
        if j + 1 > inc.arrival:
            continue
        marg = [min(FACES8[f] @ (xs[t, :2] - r[t]) - Lb[t] * NORM1[f] for t in (j, j + 1)) / NORM1[f]
                for f in faces]
        if max(marg) <= radius * Lb[j]:
            continue
        for c, mg in zip(cols, marg):
            if mg < -tol:
                bd.milp.ub[c] = 0.0
                n_fixed += 1
    return n_fixed
