"""Known-answer tests of the linear model and the robust margins (computed from their definitions)."""
from __future__ import annotations

import numpy as np
import pytest

from planners.model.linear_model import deadbeat_gain, double_integrator, polygon, polygon_axis_extent, simulate
from planners.model.margins import (
    norm_inf_to_2,
    pair_margin_centralized,
    pair_margin_decentralized,
    robust_margins,
    sampled_separation,
)


@pytest.mark.parametrize("T", [0.5, 1.0, 5.0])
def test_deadbeat_gain_is_nilpotent_and_matches_closed_form(T):
    A, B = double_integrator(T)
    K = deadbeat_gain(T)
    LK = A + B @ K
    assert np.allclose(LK @ LK, 0.0, atol=1e-9)
    assert np.allclose(K[0, :], [-1 / T**2, 0, -3 / (2 * T), 0])
    assert np.allclose(K @ B, -2 * np.eye(2))
    assert np.allclose(K @ LK @ B, np.eye(2))


@pytest.mark.parametrize("T,fw", [(1.0, 0.02), (5.0, 0.3), (0.7, 1.1)])
def test_margins_from_definitions_equal_closed_form(T, fw):
    m = robust_margins(T, fw, 10)
    s2 = np.sqrt(2.0)
    a = [0, T**2 / 2 * fw] + [T**2 * fw] * (len(m.a) - 2)
    c = [0, s2 * T * fw] + [2 * s2 * T * fw] * (len(m.c) - 2)
    d = [0, 2 * s2 * fw] + [3 * s2 * fw] * (len(m.d) - 2)
    assert np.allclose(m.a, a) and np.allclose(m.c, c) and np.allclose(m.d, d)


def test_pair_margins():
    mp, mq = robust_margins(1.0, 0.1, 5), robust_margins(1.0, 0.2, 5)
    assert pair_margin_centralized(mp, mq, 0) == 0.0
    assert pair_margin_decentralized(mp, mq, 0, 0) == 0.0
    assert np.isclose(pair_margin_decentralized(mp, mq, 0, 1), mq.a[1])  # b_pq(0) = a_q(1) for later q
    for j in range(2, 5):  # both cases agree from j = 2 on
        assert np.isclose(pair_margin_decentralized(mp, mq, j, 1), pair_margin_centralized(mp, mq, j))


def test_margin_is_the_worst_case_effect_of_a_box_disturbance():
    """Sample disturbances: the candidate's deviation never exceeds the margins, and vertices reach them."""
    T, fw = 2.0, 0.3
    A, B = double_integrator(T)
    K = deadbeat_gain(T)
    m = robust_margins(T, fw, 5)
    rng = np.random.default_rng(0)
    for w in list(rng.uniform(-fw, fw, (200, 2))) + [np.array([fw, fw]), np.array([fw, -fw])]:
        e = B @ w  # the state error the candidate corrects
        dev0, dev1 = e, (A + B @ K) @ e
        assert np.max(np.abs(dev0[:2])) <= m.a[1] - m.a[0] + 1e-12
        assert np.max(np.abs(dev1[:2])) <= m.a[2] - m.a[1] + 1e-12
        assert np.linalg.norm(K @ e) <= m.d[1] + 1e-12
        assert np.linalg.norm(dev0[2:]) <= m.c[1] + 1e-12
    assert np.isclose(norm_inf_to_2(K @ B) * fw, m.d[1])


def test_sampled_separation_bound_holds_for_worst_parabola():
    """Two vehicles pushing towards each other at full force between samples: the dip equals the bound."""
    L, T, F, Fw = 1.0, 1.0, 0.2, 0.02
    Lp = sampled_separation(L, T, F, F, Fw, Fw)
    alpha = 2 * (F + Fw)
    # d(0) = d(T) = L' on the same face, relative acceleration alpha towards each other mid-step:
    # d(t) = L' - v t + alpha t^2 / 2 with v = alpha T / 2 dips by alpha T^2 / 8 at t = T / 2
    v = alpha * T / 2
    t = np.linspace(0, T, 1001)
    d2 = Lp - v * t + alpha * t**2 / 2
    assert np.min(d2) >= L - 1e-12 and np.isclose(np.min(d2), L)


def test_polygon_and_simulation():
    G = polygon(8)
    assert np.allclose(np.linalg.norm(G, axis=1), 1.0)
    assert np.isclose(polygon_axis_extent(G, 2.0), 2.0)  # faces along the axes: per-axis bound is exact
    A, B = double_integrator(1.0)
    xs = simulate(np.array([0, 0, 1.0, 0]), np.array([[0.0, 1.0], [0.0, -1.0]]), 1.0)
    assert np.allclose(xs[1], A @ [0, 0, 1, 0] + B @ [0, 1])
    assert np.allclose(xs[2], [2.0, 1.0, 1.0, 0.0])
