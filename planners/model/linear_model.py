"""The planner's linear vehicle model: ZOH double integrator, polygon envelopes, deadbeat gain.

State x = (r_x, r_y, v_x, v_y) in R^4 (m, m/s, local ENU), input u = force per unit mass (m/s^2),
held constant over each step of T seconds (zero-order hold):

    x(k+1) = A x(k) + B (u(k) + w(k)),   A = [[I, T I], [0, I]],   B = [[T^2/2 I], [T I]]

Speed and force bounds are polygons ``G v <= V`` with unit-vector rows (the circle of radius V is
inscribed). The deadbeat gain K makes L_K = A + B K nilpotent of order two (L_K^2 = 0): any state error
is removed in two steps, which is what bounds the robust margins (planners/model/margins.py).
"""
from __future__ import annotations

import numpy as np


def double_integrator(T_s: float) -> tuple[np.ndarray, np.ndarray]:
    """(A, B) of the 2-D ZOH double integrator for step T_s (s); A is 4x4, B is 4x2."""
    if not T_s > 0:
        raise ValueError(f"time step T_s must be > 0 s, got {T_s!r}")
    I = np.eye(2)
    Z = np.zeros((2, 2))
    A = np.block([[I, T_s * I], [Z, I]])
    B = np.vstack([0.5 * T_s**2 * I, T_s * I])
    return A, B


def polygon(n_sides: int) -> np.ndarray:
    """Rows of G (n, 2): unit outward normals at angles 2 pi i / n, the first along +x.

    {z : G z <= R} is the regular n-gon circumscribing the circle of radius R.
    """
    if n_sides < 3:
        raise ValueError(f"a polygon needs >= 3 sides, got {n_sides}")
    ang = 2.0 * np.pi * np.arange(n_sides) / n_sides
    G = np.column_stack([np.cos(ang), np.sin(ang)])
    G[np.abs(G) < 1e-12] = 0.0  # exact zeros (cos 90 deg), no 1e-17 matrix entries
    return G


def polygon_vertices(G: np.ndarray, bound: float) -> np.ndarray:
    """Vertices (n, 2) of {z : G z <= bound} for G from :func:`polygon` (consecutive faces meet)."""
    n = G.shape[0]
    verts = []
    for i in range(n):
        M = np.vstack([G[i], G[(i + 1) % n]])
        verts.append(np.linalg.solve(M, np.full(2, bound)))
    return np.array(verts)


def polygon_axis_extent(G: np.ndarray, bound: float) -> float:
    """Largest |z_x| or |z_y| over the polygon {G z <= bound}: the per-axis bound it implies."""
    return float(np.max(np.abs(polygon_vertices(G, bound))))


def deadbeat_gain(T_s: float) -> np.ndarray:
    """K (2x4) with (A + B K)^2 = 0, by Ackermann's formula per axis (desired polynomial z^2).

    For the double integrator this gives K = [-1/T^2 I, -3/(2T) I]; it is computed, not typed in, and
    the nilpotency is checked.
    """
    a = np.array([[1.0, T_s], [0.0, 1.0]])
    b = np.array([[0.5 * T_s**2], [T_s]])
    ctrb = np.hstack([b, a @ b])
    k_axis = -np.array([[0.0, 1.0]]) @ np.linalg.inv(ctrb) @ (a @ a)  # (1, 2): [k_r, k_v]
    K = np.zeros((2, 4))
    for ax in range(2):
        K[ax, ax] = k_axis[0, 0]
        K[ax, 2 + ax] = k_axis[0, 1]
    A, B = double_integrator(T_s)
    LK = A + B @ K
    if np.max(np.abs(LK @ LK)) > 1e-9 * max(1.0, T_s**2):
        raise RuntimeError("deadbeat gain is not nilpotent (numerical problem)")
    return K


def simulate(x0: np.ndarray, accels: np.ndarray, T_s: float) -> np.ndarray:
    """States (n+1, 4) from x0 (4,) under ZOH inputs accels (n, 2)."""
    A, B = double_integrator(T_s)
    xs = np.empty((accels.shape[0] + 1, 4))
    xs[0] = x0
    for j in range(accels.shape[0]):
        xs[j + 1] = A @ xs[j] + B @ accels[j]
    return xs
