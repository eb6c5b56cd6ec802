"""Along-track authority on real JSBSim, the speed band it allows, and the recommendation rules."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from aircraft.envelope import STALL_MARGIN, band_for, scan, throttle_step
from aircraft.profile import load_profile
from aircraft.recommend import FORCE_MARGIN_FACTOR, margins, quantile_of, recommend, round_up
from planners.model.margins import robust_margins


def test_c172p_authority_where_the_profile_band_lies():
    prof = load_profile("c172p")
    res = scan(prof, speeds=[44.0, 50.0, 56.0])
    assert res["speed_mps"] == [44.0, 50.0, 56.0]
    up, down = np.array(res["full_throttle_mps2"]), np.array(res["idle_mps2"])
    # A propeller gives less thrust as speed rises and drag grows: full throttle weakens, idle strengthens.
    assert up[0] > up[1] > up[2] > 0 and 0 < down[0] < down[1] < down[2]
    # The profile's F is no more than what the weakest end of its band measurably does (within 5 %).
    assert prof.f_max_mps2 <= 1.05 * min(res["authority_mps2"])


def test_scan_stops_near_the_level_flight_maximum():
    res = scan(load_profile("c172p"))
    assert res["full_throttle_mps2"][-1] < 0.25 * max(res["full_throttle_mps2"])
    assert res["speed_mps"][-1] < 80.0  # a c172p tops out near 65 m/s at 1000 m


def _synthetic(speeds, auth):
    return {"speed_mps": list(speeds), "authority_mps2": list(auth), "full_throttle_mps2": list(auth),
            "idle_mps2": list(auth)}


def test_band_is_the_contiguous_run_around_cruise_with_headroom_and_stall_margin():
    prof = dataclasses.replace(load_profile("c172p"), v_min_mps=30.0, v_max_mps=62.0)  # cruise 50, stall 25, bank 25 deg
    floor = STALL_MARGIN * prof.stall_mps * math.sqrt(1 / math.cos(prof.max_bank_rad))
    v = [30, 35, 38, 42, 46, 50, 54, 58, 62]
    a = [2.0, 2.0, 2.0, 0.5, 1.0, 1.0, 1.0, 0.5, 1.0]
    assert band_for(_synthetic(v, a), prof, 0.9, 0.9) == (46.0, 54.0)  # 42 and 58 lack authority
    assert band_for(_synthetic(v, a), prof, 0.45, 0.9) == (35.0, 62.0)  # 30 is under the stall margin
    assert 30 < floor < 35
    assert band_for(_synthetic(v, a), prof, 0.95, 0.9) is None  # cruise itself cannot give F / headroom
    # The profile's own band bounds it: limits a throttle scan cannot see.
    narrow = dataclasses.replace(prof, v_min_mps=38.0, v_max_mps=58.0)
    assert band_for(_synthetic(v, a), narrow, 0.45, 0.9) == (38.0, 58.0)


def test_recommendation_rounds_f_w_up_and_shows_the_margin():
    prof = load_profile("c172p")
    env = _synthetic([46, 50, 54], [1.0, 1.0, 1.0])
    flight = {"f_max_mps2": 0.78, "v_band_mps": [46.0, 54.0], "w_inf_series_mps2": [0.01, 0.02, 0.0312, 0.005]}
    rec = recommend(prof, env, flight, quantile=1.0, headroom=0.9)
    assert rec["f_w_mps2"] == pytest.approx(0.035) and rec["w_at_quantile_mps2"] == pytest.approx(0.0312)
    assert (rec["v_min_mps"], rec["v_max_mps"]) == (46.0, 54.0)
    assert rec["f_max_supported_mps2"] == pytest.approx(0.9)
    # d = 3 sqrt(2) F_w: 4.2426407 x 0.035 = 0.1484924 m/s^2, leaving 0.78 - 0.1484924 = 0.6315076
    assert rec["force_margin_mps2"] == pytest.approx(0.1484924, abs=1e-7)
    assert rec["holds"] and rec["force_left_mps2"] == pytest.approx(0.6315076, abs=1e-7)
    lower = recommend(prof, env, flight, quantile=0.5, headroom=0.9)
    assert lower["f_w_mps2"] < rec["f_w_mps2"]


def test_margins_fail_when_the_disturbance_eats_the_force_bound():
    m = margins(0.78, 0.2, 44.0)
    assert not m["holds"] and m["force_left_mps2"] < 0 and m["tightest_turn_radius_m"] == math.inf
    assert m["f_w_limit_mps2"] == pytest.approx(0.1838478, abs=1e-7)  # 0.78 / (3 sqrt(2))
    assert m["force_margin_mps2"] == pytest.approx(0.8485281, abs=1e-7)  # 3 sqrt(2) x 0.2


def test_the_force_margin_factor_is_the_planners_deadbeat_margin():
    """3 sqrt(2) from the deadbeat correction: K B = -2 and K L_K B = 1 per axis, whose box images have
    2-norms 2 sqrt(2) and sqrt(2); the planner's own margins d must give the same number."""
    assert FORCE_MARGIN_FACTOR == pytest.approx(4.2426407, abs=1e-7)
    for T_s in (1.0, 5.0):
        assert robust_margins(T_s, 0.035, 10).d[-1] == pytest.approx(margins(0.78, 0.035, 44.0)["force_margin_mps2"])


def test_rounding_and_quantile_rules():
    assert round_up(0.03) == pytest.approx(0.03) and round_up(0.0301) == pytest.approx(0.035)
    assert quantile_of([1.0, 2.0, 3.0], 1.0) == 3.0 and quantile_of([], 0.9) == 0.0
    with pytest.raises(ValueError, match="quantile"):
        quantile_of([1.0], 0.0)


def test_throttle_step_sign():
    prof = load_profile("c172p")
    assert throttle_step(prof, 50.0, 1.0) > 0.5 > 0 > -0.5 > throttle_step(prof, 50.0, 0.0)
