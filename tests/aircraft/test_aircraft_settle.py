"""The settled start on real JSBSim: at t = 0 the aircraft is at its start with the ground velocity the
planner assumes, its autopilot in steady state, whatever the wind."""
from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aircraft.autopilot import Autopilot
from aircraft.calibration import equivalent_disturbance
from aircraft.jsbsim_aircraft import AircraftInitError
from aircraft.profile import load_profile
from aircraft.settle import air_relative, settled_aircraft
from aircraft.state import Reference

COMMON = dict(origin_lat_deg=38.0, origin_lon_deg=-98.0, ground_alt_m=0.0, alt_msl_m=1000.0, fdm_hz=120.0, seed=5)


@settings(max_examples=50, deadline=None)
@given(h=st.floats(0, 360), v=st.floats(30, 250), wn=st.floats(-20, 20), we=st.floats(-20, 20))
def test_air_relative_plus_wind_is_the_ground_velocity(h, v, wn, we):
    ah, av = air_relative(h, v, (wn, we, 0.0))
    north = av * math.cos(math.radians(ah)) + wn
    east = av * math.sin(math.radians(ah)) + we
    assert north == pytest.approx(v * math.cos(math.radians(h)), abs=1e-9)
    assert east == pytest.approx(v * math.sin(math.radians(h)), abs=1e-9)


def _settle(settle_s, wind=(0.0, 3.0, 0.0), velocity="ground", **kw):
    prof = load_profile("c172p")
    ap = Autopilot(prof, 1.0 / 40.0, wind_ned_mps=wind)
    ac = settled_aircraft(prof, ap, settle_s=settle_s, autopilot_ticks=3, start_enu_m=(100.0, 200.0), heading_deg=36.0,
                          speed_mps=50.0, wind_ned_mps=wind, velocity=velocity, **COMMON, **kw)
    return prof, ap, ac


def _first_step_w(ap, ac, T=5.0):
    """w of one straight, constant-velocity planner step flown from the state at t = 0."""
    s0 = ac.state()
    r0, v0 = s0.pos_enu_m[:2].copy(), s0.vel_enu_mps[:2].copy()
    while ac.t_s < T - 1e-9:
        s = ac.state()
        p = r0 + v0 * s.t_s
        ref = Reference(np.array([p[0], p[1], 1000.0]), np.array([v0[0], v0[1], 0.0]), np.zeros(3), np.zeros(3))
        ac.apply(ap.step(s, ref))
        ac.advance(3)
    s1 = ac.state()
    X = np.array([np.r_[r0, v0], np.r_[s1.pos_enu_m[:2], s1.vel_enu_mps[:2]]])
    return float(np.abs(equivalent_disturbance(X, np.zeros((1, 2)), T)).max())


def test_settled_start_is_at_the_start_with_the_planners_ground_velocity_in_wind():
    prof, ap, ac = _settle(10.0)
    s = ac.state()
    assert s.t_s == pytest.approx(0.0, abs=1e-9)
    assert np.allclose(s.pos_enu_m[:2], (100.0, 200.0), atol=0.5)
    # ground track 36 deg at 50 m/s (the heading and speed as the linear twin reads them), not the air's
    assert math.degrees(math.atan2(s.vel_enu_mps[0], s.vel_enu_mps[1])) == pytest.approx(36.0, abs=0.2)
    assert s.groundspeed_mps == pytest.approx(50.0, abs=0.1)
    assert abs(s.agl_m - 1000.0) < 1.0
    assert _first_step_w(ap, ac) < 0.2 * prof.f_w_mps2


def test_air_relative_start_adds_the_wind():
    # velocity="air": heading and speed are the trim's, as JSBSimAircraft reads them; the ground velocity is
    # the air velocity plus the wind (3 m/s towards east).
    _, _, ac = _settle(10.0, velocity="air")
    s = ac.state()
    assert np.allclose(s.pos_enu_m[:2], (100.0, 200.0), atol=0.5)
    want = np.array([50.0 * math.sin(math.radians(36.0)) + 3.0, 50.0 * math.cos(math.radians(36.0))])
    assert np.allclose(s.vel_enu_mps[:2], want, atol=0.15)
    assert s.airspeed_mps == pytest.approx(50.0, abs=0.3)


def test_without_lead_in_the_take_over_shows_on_the_first_step():
    # The same start handed over straight from the trim: the autopilot's integrators and filters start
    # from guesses and the first planner step carries the transient the lead-in removes.
    prof, ap, ac = _settle(0.0)
    assert ac.t_s == pytest.approx(0.0, abs=1e-9)
    w_cold = _first_step_w(ap, ac)
    _, ap2, ac2 = _settle(10.0)
    assert _first_step_w(ap2, ac2) < w_cold


def test_bad_settle_arguments():
    prof = load_profile("c172p")
    ap = Autopilot(prof, 0.025)
    with pytest.raises(ValueError, match="settle_s"):
        settled_aircraft(prof, ap, settle_s=-1.0, autopilot_ticks=3, start_enu_m=(0.0, 0.0), heading_deg=0.0,
                         speed_mps=50.0, **COMMON)
    with pytest.raises(ValueError, match="velocity"):
        settled_aircraft(prof, ap, settle_s=1.0, autopilot_ticks=3, start_enu_m=(0.0, 0.0), heading_deg=0.0,
                         speed_mps=50.0, velocity="true", **COMMON)
    with pytest.raises(ValueError, match="autopilot_ticks"):
        settled_aircraft(prof, ap, settle_s=1.0, autopilot_ticks=0, start_enu_m=(0.0, 0.0), heading_deg=0.0,
                         speed_mps=50.0, **COMMON)
    # A profile whose stall speed sits above the calibrated airspeed at 50 m/s true (47.6 at 1000 m): the
    # wrapper's divergence check fires during the lead-in, and the lead-in says so.
    slow = dataclasses.replace(prof, stall_mps=49.0)
    with pytest.raises(AircraftInitError, match="stall while settling"):
        settled_aircraft(slow, Autopilot(slow, 0.025), settle_s=5.0, autopilot_ticks=3, start_enu_m=(0.0, 0.0),
                         heading_deg=0.0, speed_mps=50.0, **COMMON)


def test_scenario_settle_option_flies_the_lead_in_in_the_jsbsim_world():
    # simulation.settle_s reaches the JSBSim world: every aircraft is at its start at t = 0 in both cases,
    # but only with the lead-in has its autopilot already flown it (last_debug is filled by a step).
    from harness.scenario import model as S
    from harness.sim.run_worlds import derive_seeds, load_profiles
    from harness.worlds.jsbsim_world import build_jsbsim_world

    root = Path(__file__).resolve().parents[2]
    flown = {}
    for settle in (0.0, 4.0):
        scn = S.load(root / "scenarios" / "headon2.yaml", [f"simulation.settle_s={settle}", "link.enabled=false"])
        seeds = derive_seeds(scn.seed, len(scn.aircraft))
        w = build_jsbsim_world(scn, load_profiles(scn), seeds.turbulence, seeds.link, None, None, False)
        for a in scn.aircraft:
            s = w._ac[a.id].state()
            assert s.t_s == pytest.approx(0.0, abs=1e-9)
            assert np.allclose(s.pos_enu_m[:2], (a.start.x_m, a.start.y_m), atol=0.5)
        flown[settle] = [bool(w._ap[a.id].last_debug) for a in scn.aircraft]
    assert flown == {0.0: [False, False], 4.0: [True, True]}
