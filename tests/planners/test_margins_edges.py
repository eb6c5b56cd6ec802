"""The robust margins' edges, by hand: their length, the index past the end, a negative bound refused,
the sampled separation with four different accelerations and the decentralized age."""
import numpy as np
import pytest

from planners.model.margins import (
    norm_inf_to_2,
    norm_inf_to_inf,
    pair_margin_decentralized,
    robust_margins,
    sampled_separation,
)


def test_margins_cover_plans_two_steps_old_and_stay_constant_past_the_end():
    m = robust_margins(2.0, 0.1, 4)
    assert len(m.a) == len(m.c) == len(m.d) == 4 + 3
    # T = 2, F_w = 0.1: a = T^2 F_w = 0.4 m, c = 2 sqrt(2) T F_w, d = 3 sqrt(2) F_w from step 2 on
    assert m.a_at(100) == pytest.approx(0.4) and m.c_at(100) == pytest.approx(0.4 * 2**0.5)
    assert m.d_at(100) == pytest.approx(0.3 * 2**0.5) and m.a_at(1) == pytest.approx(0.2)
    assert robust_margins(2.0, 0.0, 4).a_at(5) == 0.0
    with pytest.raises(ValueError, match="F_w must be >= 0"):
        robust_margins(2.0, -1e-9, 4)


def test_norms_at_a_box_vertex():
    M = np.array([[1.0, -2.0], [3.0, 0.5]])
    assert norm_inf_to_inf(M) == 3.5  # the larger absolute row sum
    assert norm_inf_to_2(M) == pytest.approx(np.hypot(3.0, 2.5))  # vertex (1, -1): (3, 2.5)


def test_sampled_separation_and_the_decentralized_age_by_hand():
    # L' = L + (0.1 + 0.01 + 0.2 + 0.02) T^2 / 8 = 1 + 0.33 x 4 / 8
    assert sampled_separation(1.0, 2.0, 0.1, 0.2, 0.01, 0.02) == pytest.approx(1.165)
    mp, mq = robust_margins(1.0, 0.1, 5), robust_margins(1.0, 0.2, 5)
    # b(1) with q one step old: a_p(1) + a_q(2) = 0.05 + 0.2; two steps old: a_q(3), the same 0.2
    assert pair_margin_decentralized(mp, mq, 1, 1) == pytest.approx(0.25)
    assert pair_margin_decentralized(mp, mq, 0, 2) == pytest.approx(0.2)
