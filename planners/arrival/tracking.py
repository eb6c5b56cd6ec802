"""The plan as a flyable trajectory: a zero-order-hold double integrator pulled onto the along-path
reference, with the airframe's speed band and acceleration limits.

Units: m, s, m/s, m/s^2; frame ENU (x east, y north). Pure: numpy only.
"""
from __future__ import annotations

import numpy as np


def zoh_track(
    p0: np.ndarray, v0: np.ndarray, pr: np.ndarray, vr: np.ndarray, dt: float,
    wn_radps: float = 0.4, zeta: float = 0.9,
    band_mps: tuple[float, float] = (0.0, np.inf), accel_mps2: tuple[float, float] = (np.inf, np.inf),
    a_lat_max_mps2: float = np.inf,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A ZOH double-integrator trajectory from the vehicle's state (p0, v0) onto the reference samples
    pr, vr (N+1, 2): input a_j = feed-forward (vr_{j+1} - vr_j)/dt plus a PD pull (natural frequency
    wn_radps, damping zeta) towards sample j, then limited like the airframe: along-track part inside
    [-accel_mps2[1], accel_mps2[0]] and so that the speed stays in band_mps, lateral part within
    a_lat_max_mps2. The state is integrated exactly, so positions, velocities and inputs are consistent
    (Plan.reference), and the plan starts where the vehicle is (no jump for the autopilot; in the linear
    world the first input corrects the offset)."""
    n = len(pr) - 1
    P = np.zeros((n + 1, 2))
    V = np.zeros((n + 1, 2))
    A = np.zeros((n, 2))
    P[0], V[0] = p0, v0
    kp, kd = wn_radps**2, 2 * zeta * wn_radps
    a_up, a_dn = accel_mps2
    vmin, vmax = band_mps
    for j in range(n):
        a = (vr[j + 1] - vr[j]) / dt + kp * (pr[j] - P[j]) + kd * (vr[j] - V[j])
        sp = float(np.linalg.norm(V[j]))
        if sp > 1e-6:
            e = V[j] / sp
            nrm = np.array([-e[1], e[0]])
            a_al = float(a @ e)
            a_la = float(a @ nrm)
            if sp > vmax:  # above the band: back into it as fast as allowed
                a_al = max(-a_dn, (vmax - sp) / dt)
            elif sp < vmin:
                a_al = min(a_up, (vmin - sp) / dt)
            else:
                lo_al = max(-a_dn, (vmin - sp) / dt)
                hi_al = min(a_up, (vmax - sp) / dt)
                a_al = float(np.clip(a_al, lo_al, hi_al))
            a_la = float(np.clip(a_la, -a_lat_max_mps2, a_lat_max_mps2))
            a = a_al * e + a_la * nrm
        A[j] = a
        P[j + 1] = P[j] + V[j] * dt + 0.5 * dt * dt * a
        V[j + 1] = V[j] + dt * a
    return P, V, A
