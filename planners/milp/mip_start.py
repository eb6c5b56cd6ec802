"""Between trajectories and the MILP's column vector: a full MIP start from trajectories (binaries set
from the geometry), trajectories from a solution (states re-simulated exactly from the inputs).
"""
from __future__ import annotations

import numpy as np

from planners.dmpc.problem import Build, Traj
from planners.model.linear_model import simulate


def start_vector(bd: Build, trajs: list[Traj]) -> np.ndarray | None:
    """A full MIP start from one trajectory per vehicle in bd.vehicles (None if it does not fit)."""
    m = bd.milp
    x = np.zeros(m.n_cols)
    for vv, tr in zip(bd.vehicles, trajs):
        n = tr.arrival
        if n > vv.H or n not in vv.bcols:
            return None
        xs = np.vstack([tr.xs, np.repeat(tr.xs[-1:], vv.H - n, axis=0)])
        us = np.vstack([tr.us, np.zeros((vv.H - n, 2))])
        # past arrival: coast at constant velocity (positions follow the dynamics)
        for j in range(n, vv.H):
            xs[j + 1, :2] = xs[j, :2] + vv.vm.T_s * xs[j, 2:]
        x[vv.xcols.ravel()] = xs.ravel()
        x[vv.ucols.ravel()] = us.ravel()
        if vv.tcols is not None:
            x[vv.tcols.ravel()] = np.abs(us).ravel()
        for j, c in vv.bcols.items():
            x[c] = 1.0 if j == n else 0.0
    for c in bd.slacks.values():
        x[c] = 0.0
    # set every avoidance / min-speed binary to 1, find the big-M rows that then fail
    fb = np.array(bd.fixed_bins, dtype=np.int64)
    if fb.size:
        x[fb] = 1.0
        lo, _ = m.row_bounds()
        ax = m.product(x)
        bad = np.nonzero(ax < lo - 1e-9)[0]
        for r in bad:
            c = bd.row_bin.get(int(r))
            if c is not None:
                x[c] = 0.0
        viol: dict[str, float] = {}
        if bd.soft:
            for r in bad:
                c = bd.row_bin.get(int(r))
                if c is not None:
                    viol[c] = max(viol.get(c, 0.0), float(lo[r] - ax[r]))
        for g in bd.groups:
            on = [c for c in g if x[c] > 0.5]
            for c in g:
                x[c] = 0.0
            if on:
                x[on[0]] = 1.0
            elif bd.soft and g:
                x[min(g, key=lambda c: viol.get(c, 0.0))] = 1.0
    if bd.soft and bd.slacks:
        # the smallest slack per family that makes every row hold
        A = m.matrix().tocsr()
        lo, hi = m.row_bounds()
        ax = A @ x
        need = {c: 0.0 for c in bd.slacks.values()}
        for r in np.nonzero((ax < lo - 1e-9) | (ax > hi + 1e-9))[0]:
            row = A.getrow(int(r))
            for c, a in zip(row.indices, row.data):
                if c in need and a != 0.0:
                    v = (lo[r] - ax[r]) / a if ax[r] < lo[r] else (ax[r] - hi[r]) / -a
                    if v > 0:
                        need[c] = max(need[c], v * (1.0 + 1e-9) + 1e-12)
        for c, v in need.items():
            x[c] = v
    return x


def extract(bd: Build, x: np.ndarray) -> list[Traj]:
    """Trajectories from a solution vector: inputs up to the chosen arrival step, states re-simulated
    exactly from the measured state (so dynamics hold to machine precision)."""
    out = []
    for vv in bd.vehicles:
        js = sorted(vv.bcols)
        vals = np.array([x[vv.bcols[j]] for j in js])
        n = js[int(np.argmax(vals))]
        us = x[vv.ucols[:n].ravel()].reshape(n, 2)
        xs = simulate(vv.x0, us, vv.vm.T_s)
        out.append(Traj(xs=xs, us=us))
    return out
