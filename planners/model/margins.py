"""Robust constraint margins a, b, c, d (Richards & How DMPC), computed from their definitions.

A disturbance w with ||w||_inf <= F_w (per axis, m/s^2) enters as B w. The candidate solution absorbs the
state error e = B w with the deadbeat gain K (L_K = A + B K, L_K^2 = 0): the error j steps later is
L_K^j B w and the input correction K L_K^j B w. Tightening the constraint at prediction step j by the
worst effect of every disturbance that can still arrive before step j gives (sums over i < j):

    a(j) = sum_i ||P L_K^i B||_(inf->inf) F_w     position, per axis (the avoidance / terminal boxes)
    c(j) = sum_i ||S L_K^i B||_(inf->2)   F_w     speed, 2-norm (faces of the speed polygon are unit)
    d(j) = sum_i ||K L_K^i B||_(inf->2)   F_w     force, 2-norm (faces of the force polygon are unit)

with P = [I 0], S = [0 I]; the inf->2 norm of a 2x2 matrix is its largest 2-norm image of a box vertex.
This is the paper's definition (their ||row||_2 * sqrt(2) F_w is the same number for these diagonal
blocks). Because L_K^2 = 0 only two terms are non-zero, so a, c, d are constant from j = 2 on.

Pair margins for ||r_p - r_q||_inf >= L' + b_pq(j):
  centralized     b_pq(j) = a_p(j) + a_q(j)
  decentralized   b_pq(j) = a_p(j) + a_q(j + age_q), age_q = 0 for a plan made this step (q earlier in
                  the order), 1 for last step's plan (q later), more when a plan arrives late.

Sampled separation L' (see :func:`sampled_separation`): the avoidance constraint holds at samples; the
planner also requires the *same* face of the exclusion box at both ends of every step (no corner cutting),
so between samples only the curvature of the ZOH parabola can eat into the margin.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from planners.model.linear_model import deadbeat_gain, double_integrator


def norm_inf_to_inf(M: np.ndarray) -> float:
    """Induced infinity norm: max over ||w||_inf <= 1 of ||M w||_inf (max absolute row sum)."""
    return float(np.max(np.sum(np.abs(M), axis=1)))


def norm_inf_to_2(M: np.ndarray) -> float:
    """max over ||w||_inf <= 1 of ||M w||_2, attained at a vertex of the box (the 2-norm is convex)."""
    n = M.shape[1]
    return float(max(np.linalg.norm(M @ np.array(s)) for s in itertools.product((-1.0, 1.0), repeat=n)))


@dataclass(frozen=True)
class Margins:
    """Margins a (m), c (m/s), d (m/s^2) indexed by prediction step j = 0 .. len-1."""

    a: np.ndarray
    c: np.ndarray
    d: np.ndarray

    def a_at(self, j: int) -> float:
        return float(self.a[min(j, len(self.a) - 1)])

    def c_at(self, j: int) -> float:
        return float(self.c[min(j, len(self.c) - 1)])

    def d_at(self, j: int) -> float:
        return float(self.d[min(j, len(self.d) - 1)])


def robust_margins(T_s: float, f_w_mps2: float, n_steps: int) -> Margins:
    """Margins for steps 0 .. n_steps + 2 (extra entries cover plans that are one or two steps old)."""
    if f_w_mps2 < 0:
        raise ValueError(f"disturbance bound F_w must be >= 0, got {f_w_mps2}")
    A, B = double_integrator(T_s)
    K = deadbeat_gain(T_s)
    LK = A + B @ K
    P = np.hstack([np.eye(2), np.zeros((2, 2))])
    S = np.hstack([np.zeros((2, 2)), np.eye(2)])
    m = n_steps + 3
    a, c, d = np.zeros(m), np.zeros(m), np.zeros(m)
    Li = np.eye(4)
    for j in range(1, m):
        # step j accumulates the disturbance that arrived i = j-1 steps earlier, propagated by L_K^i
        a[j] = a[j - 1] + norm_inf_to_inf(P @ Li @ B) * f_w_mps2
        c[j] = c[j - 1] + norm_inf_to_2(S @ Li @ B) * f_w_mps2
        d[j] = d[j - 1] + norm_inf_to_2(K @ Li @ B) * f_w_mps2
        Li = LK @ Li
    return Margins(a=a, c=c, d=d)


def pair_margin_centralized(mp: Margins, mq: Margins, j: int) -> float:
    """b_pq(j) = a_p(j) + a_q(j) (m)."""
    return mp.a_at(j) + mq.a_at(j)


def pair_margin_decentralized(mp: Margins, mq: Margins, j: int, age_q: int) -> float:
    """b_pq(j) = a_p(j) + a_q(j + age_q) (m): age_q = 0 for q earlier in the order, 1 for q later."""
    return mp.a_at(j) + mq.a_at(j + age_q)


def sampled_separation(L_m: float, T_s: float, f_axis_p: float, f_axis_q: float, f_w_p: float,
                       f_w_q: float) -> float:
    """L' (m) such that separation >= L' at samples (same box face at both ends of a step) implies
    continuous-time separation >= L.

    Derivation: over one step the relative position along an axis is a parabola
    d(tau) = d_0 + v tau + alpha tau^2 / 2 with |alpha| <= f_axis_p + f_w_p + f_axis_q + f_w_q (per-axis
    control bound of each force polygon plus each disturbance bound). If s d(0) >= L' and s d(T) >= L'
    for the same face (sign s, axis), the parabola lies above its chord except for the curvature term,
    which is at most |alpha| T^2 / 8 at mid-step. So L' = L + (sum of per-axis accelerations) T^2 / 8.
    The face stays fixed over the step, so the chord never cuts a corner of the exclusion box.
    """
    alpha = f_axis_p + f_w_p + f_axis_q + f_w_q
    return float(L_m + alpha * T_s**2 / 8.0)
