"""aircraft.calibration on real JSBSim: w as the audit computes it, the planner-envelope schedule, determinism."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aircraft.calibration import Segment, calibrate, equivalent_disturbance, schedule, step_input
from aircraft.profile import load_profile


@settings(max_examples=50, deadline=None)
@given(
    x0=st.lists(st.floats(-1e4, 1e4), min_size=4, max_size=4),
    u=st.lists(st.floats(-5, 5), min_size=2, max_size=2),
    w=st.lists(st.floats(-1, 1), min_size=2, max_size=2),
    T=st.floats(0.5, 10.0),
)
def test_equivalent_disturbance_inverts_the_double_integrator(x0, u, w, T):
    x0, u, w = np.array(x0), np.array(u), np.array(w)
    A = np.block([[np.eye(2), T * np.eye(2)], [np.zeros((2, 2)), np.eye(2)]])
    B = np.vstack([T * T / 2 * np.eye(2), T * np.eye(2)])
    x1 = A @ x0 + B @ (u + w)
    got = equivalent_disturbance(np.vstack([x0, x1]), u[None, :], T)
    assert np.allclose(got[0], w, atol=1e-6 * (1 + np.abs(x0).max() / T**2))


def test_equivalent_disturbance_is_the_audits():
    # The harness audit computes w = pinv(B) (x1 - A x0) - u: the same numbers.
    from planners.model.linear_model import double_integrator

    rng = np.random.default_rng(4)
    X, U = rng.normal(size=(6, 4)) * 100, rng.normal(size=(5, 2))
    A, B = double_integrator(5.0)
    want = np.array([np.linalg.pinv(B) @ (X[k + 1] - A @ X[k]) - U[k] for k in range(5)])
    assert np.allclose(equivalent_disturbance(X, U, 5.0), want)


def test_schedule_covers_the_planners_envelope():
    segs = schedule(0.78, 44.0, 56.0, 50.0, 5.0, np.random.default_rng(0), n_random=10)
    names = {s.name for s in segs}
    assert {"turn at cruise", "turn at v_min", "turn at v_max", "speed change", "reversal every step",
            "random at the force bound", "random inside the force bound"} <= names
    for s in segs:
        assert math.hypot(s.a_lat, s.a_along) <= 0.78 + 1e-9
    at_bound = [s for s in segs if s.name == "random at the force bound"]
    assert len(at_bound) == 10 and all(math.hypot(s.a_lat, s.a_along) == pytest.approx(0.78) for s in at_bound)
    # 90 degrees at F: the turn's steps times F T is the quarter circle's change of velocity (arc V pi/2).
    turn = next(s for s in segs if s.name == "turn at v_max")
    assert turn.n_steps * 0.78 * 5.0 == pytest.approx(56.0 * math.pi / 2, rel=0.05)


def test_step_input_keeps_the_speed_band():
    v = np.array([0.0, 55.0])
    u = step_input(v, Segment("speed", 1, 0.0, 0.78), 5.0, 44.0, 56.0)
    assert np.hypot(*(v + 5.0 * u)) == pytest.approx(56.0)
    u = step_input(v, Segment("turn", 1, 0.78, 0.0), 5.0, 44.0, 56.0)
    assert np.hypot(*(v + 5.0 * u)) == pytest.approx(55.0) and (v + 5.0 * u)[0] > 0  # right turn, speed kept


def test_short_calibration_is_deterministic_per_seed_and_small_in_calm_air():
    prof = load_profile("c172p")
    kw = dict(T_s=5.0, max_steps=6, turbulence_severity=2, turbulence_windspeed_20ft_mps=5.0, settle_s=5.0)
    a = calibrate(prof, seed=1, **kw)
    b = calibrate(prof, seed=1, **kw)
    c = calibrate(prof, seed=2, **kw)
    assert a == b
    assert a["w_inf_series_mps2"] != c["w_inf_series_mps2"]
    calm = calibrate(prof, T_s=5.0, seed=0, max_steps=6, settle_s=5.0)
    assert calm["n_steps"] == 6 and calm["diverged"] is None
    assert list(calm["w_max_by_manoeuvre"]) == ["straight", "turn at cruise"]
    # Straight flight and a turn entry at F in calm air: well inside the profile's F_w.
    assert calm["w_inf"]["max"] < 0.5 * prof.f_w_mps2
    assert calm["envelope"]["max_alt_dev_m"] < 3.0


def test_bad_arguments_rejected():
    prof = load_profile("c172p")
    with pytest.raises(ValueError, match="mode"):
        calibrate(prof, mode="open-loop")
    with pytest.raises(ValueError, match="divide"):
        calibrate(prof, T_s=0.01)
    with pytest.raises(ValueError, match="v_min < v_max"):
        calibrate(prof, v_band_mps=(50.0, 40.0))
