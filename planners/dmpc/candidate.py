"""The candidate solution (previous plan shifted, plus the deadbeat correction) and the numeric checks of
a trajectory against every tightened constraint, which every plan passes before it is flown.
"""
from __future__ import annotations

import numpy as np

from planners.dmpc.problem import FACES, Traj, VehicleModel
from planners.model.linear_model import simulate


def candidate_from(vm: VehicleModel, prev_xs: np.ndarray, prev_us: np.ndarray, shift: int,
                   x_meas: np.ndarray) -> Traj | None:
    """Previous plan shifted by ``shift`` steps plus the deadbeat correction of e = x_meas - x_pred.

    x_pred is the previous plan's state at the current time; e may be any 4-vector (6-DOF tracking
    error, not only B w). Inputs: u_j = u_old(j + shift) + K L_K^j e (zero for j >= 2). None when the
    previous plan has no steps left.
    """
    n = prev_us.shape[0] - shift
    if n < 1:
        return None
    e = np.asarray(x_meas, float) - prev_xs[shift]
    us = prev_us[shift:].copy()
    LK = vm.LK
    ej = e.copy()
    for j in range(min(2, n)):
        us[j] = us[j] + vm.K @ ej
        ej = LK @ ej
    xs = simulate(np.asarray(x_meas, float), us, vm.T_s)
    return Traj(xs=xs, us=us)


def check_vehicle(vm: VehicleModel, tr: Traj, goal: np.ndarray, G_tol: float, tol: float) -> list[str]:
    """Violations (text) of the vehicle's own constraints by trajectory tr (empty when feasible)."""
    out = []
    lim, mg = vm.limits, vm.margins
    n = tr.arrival
    for j in range(1, n + 1):
        air = tr.xs[j, 2:] - vm.wind
        lhs = vm.G @ air
        if np.max(lhs) > lim.v_max_mps - mg.c_at(j) + tol:
            out.append(f"speed at step {j}: {np.max(lhs):.4g} > {lim.v_max_mps - mg.c_at(j):.4g}")
        if vm.G_in is not None:
            g = vm.G_in @ air
            if np.max(g) < lim.v_min_mps + mg.c_at(j) - tol:
                out.append(f"min speed at step {j}: {np.max(g):.4g} < {lim.v_min_mps + mg.c_at(j):.4g}")
    for j in range(n):
        lhs = vm.G @ tr.us[j]
        if np.max(lhs) > lim.f_max_mps2 - mg.d_at(j) + tol:
            out.append(f"force at step {j}: {np.max(lhs):.4g} > {lim.f_max_mps2 - mg.d_at(j):.4g}")
    err = np.max(np.abs(tr.xs[n, :2] - goal))
    if err > G_tol - mg.a_at(n) + tol:
        out.append(f"terminal box at step {n}: {err:.4g} > {G_tol - mg.a_at(n):.4g}")
    return out


def check_pair(tr: Traj, rq: np.ndarray, T_q: int, Lb: np.ndarray, tol: float) -> list[str]:
    """Violations of the interval avoidance constraint of trajectory tr against positions rq."""
    out = []
    n = min(tr.arrival, T_q)
    for j in range(n):
        ok = False
        for ax, sg in FACES:
            if (sg * (tr.xs[j, ax] - rq[j, ax]) >= Lb[j] - tol
                    and sg * (tr.xs[j + 1, ax] - rq[j + 1, ax]) >= Lb[j + 1] - tol):
                ok = True
                break
        if not ok:
            d0 = np.max(np.abs(tr.xs[j, :2] - rq[j]))
            d1 = np.max(np.abs(tr.xs[j + 1, :2] - rq[j + 1]))
            out.append(f"separation on step {j}->{j + 1}: {d0:.4g}, {d1:.4g} vs {Lb[j]:.4g}, {Lb[j + 1]:.4g}")
    return out
