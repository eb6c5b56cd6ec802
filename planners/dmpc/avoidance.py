"""Avoidance rows of the trajectory MILP (planners/dmpc/problem.py): for every interval j -> j+1 that both
vehicles are still in the problem, one face of the box ||r_p - r_q||_inf >= L' + b_pq holds at both ends
of the interval, one binary per face that reachability allows (none where it proves a face holds).
"""
from __future__ import annotations

import numpy as np

from planners.dmpc.problem import FACES, Build, RowBlock, VehVars
from planners.milp.container import INF


def add_avoidance(bd: Build, vp: VehVars, Lb: np.ndarray, *, rq: np.ndarray | None = None,
                  T_q: int | None = None, vq: VehVars | None = None) -> bool:
    """Avoidance of vehicle p against a fixed trajectory rq (grid positions, arrival T_q) or against
    another vehicle's variables vq. Lb[j] = L' + b_pq(j) (m). Returns False if provably infeasible."""
    m = bd.milp
    s = bd.slack("avoid")
    n_int = min(vp.H, T_q) if vq is None else min(vp.H, vq.H)
    if n_int <= 0:
        return True
    n = n_int + 1
    Lb = np.asarray(Lb, float)
    # per point t and axis: bounds of (r_p - r_q) over every value the variables can take (big-M) and
    # over the values they can take while the interval is flown (pruning), from the reach boxes
    if vq is None:
        r = np.asarray(rq, float)[:n]
        dlo, dhi = vp.lo[:n] - r, vp.hi[:n] - r
        plo, phi = vp.plo[:n] - r, vp.phi[:n] - r
    else:
        dlo, dhi = vp.lo[:n] - vq.hi[:n], vp.hi[:n] - vq.lo[:n]
        plo, phi = vp.plo[:n] - vq.phi[:n], vp.phi[:n] - vq.plo[:n]
    lb_t = Lb[:n, None]
    # face f = (axis, sign): s (r_p - r_q)[axis] >= Lb; columns of these (n, 4) arrays follow FACES
    mins = np.column_stack([dlo[:, 0], -dhi[:, 0], dlo[:, 1], -dhi[:, 1]])
    pmn = np.column_stack([plo[:, 0], -phi[:, 0], plo[:, 1], -phi[:, 1]])
    pmx = np.column_stack([phi[:, 0], -plo[:, 0], phi[:, 1], -plo[:, 1]])
    certain = pmn >= lb_t  # (no tolerance: a face is taken as certain only when it is)
    can = pmx >= lb_t - bd.tol
    certain_int = certain[:-1] & certain[1:]  # (n_int, 4): the face holds at both ends of the interval
    can_int = can[:-1] & can[1:]
    block = RowBlock(bd)
    row = block.row

    # intervals where some face holds for every reachable pair of positions need nothing (most of them)
    certain_any = certain_int.any(axis=1)
    bd.n_intervals += n_int
    bd.n_pairs_pruned += int(np.count_nonzero(certain_any))
    for j in np.flatnonzero(~certain_any).tolist():
        act_p = vp.act(j)
        act_q = vq.act(j) if vq is not None else []
        if vq is not None and not act_q:
            continue
        if not act_p:
            continue
        possible = [f for f in range(4) if can_int[j, f]]
        if not possible and s is None:
            # no face can hold: p (or q) must have arrived before this interval
            cols = act_p + act_q
            row(cols, [1.0] * len(cols), -INF, 1.0 if vq is not None else 0.0)
            continue
        if not possible:
            possible = list(range(4))
        # (binaries are columns: adding them does not disturb the row indices of this block)
        zc = [int(c) for c in m.add_binaries(len(possible))]
        bd.n_bin_avoid += len(possible)
        bd.avoid_interval.update((c, j) for c in zc)
        for z, f in zip(zc, possible):
            ax, sg = FACES[f]
            for t in (j, j + 1):
                M = Lb[t] - mins[t, f] + (2.0 * Lb[t] if s is not None else 0.0)
                if M <= 0:
                    continue
                if vq is None:
                    cols, vals, lo = [vp.xcols[t, ax], z], [sg, -M], Lb[t] + sg * r[t, ax] - M
                else:
                    cols, vals, lo = [vp.xcols[t, ax], vq.xcols[t, ax], z], [sg, -sg, -M], Lb[t] - M
                if s is not None:
                    cols, vals = cols + [s], vals + [Lb[t]]
                row(cols, vals, float(lo), INF, z)
        # cover row: sum z >= act_p (+ act_q - 1)
        row(zc + act_p + act_q, [1.0] * len(zc) + [-1.0] * (len(act_p) + len(act_q)),
            -1.0 if vq is not None else 0.0, INF)
        bd.groups.append(list(zc))
        if vq is None:
            bd.avoid_groups.append((rq, Lb, j, list(zc), list(possible)))
        bd.fixed_bins.extend(zc)
    block.flush()
    return True
