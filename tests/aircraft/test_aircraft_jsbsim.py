"""The JSBSim wrapper on real JSBSim: initial conditions, trim, frames, quietness, seeds, divergence."""
from __future__ import annotations

import math

import numpy as np
import pymap3d
import pytest

from aircraft.jsbsim_aircraft import AircraftInitError, JSBSimAircraft, turbulence_seed
from aircraft.profile import load_profile
from aircraft.state import ControlCommands

ORIGIN = dict(origin_lat_deg=47.0, origin_lon_deg=8.0)


def make(profile="c172p", **kw):
    prof = load_profile(profile) if isinstance(profile, str) else profile
    args = dict(ORIGIN, ground_alt_m=300.0, start_enu_m=(3000.0, -2000.0), alt_msl_m=1000.0, heading_deg=45.0,
                speed_mps=50.0, fdm_hz=120.0, seed=1)
    args.update(kw)
    return JSBSimAircraft(prof, **args)


def test_starts_at_requested_point_heading_speed_altitude_and_is_trimmed():
    ac = make()
    s = ac.state()
    assert s.t_s == pytest.approx(0.0, abs=1e-9)
    assert np.allclose(s.pos_enu_m[:2], (3000.0, -2000.0), atol=0.05)
    assert s.alt_msl_m == pytest.approx(1000.0, abs=0.01)
    assert s.agl_m == pytest.approx(700.0, abs=0.1)
    assert s.pos_enu_m[2] == pytest.approx(700.0, abs=1.5)  # ENU z: 700 m less the curvature drop at 3.6 km
    assert math.degrees(s.yaw_rad) == pytest.approx(45.0, abs=0.1)
    assert s.airspeed_mps == pytest.approx(50.0, abs=0.05)
    # Ground track north-east, level, at the airspeed (calm air); the horizontal ENU speed matches.
    assert math.degrees(math.atan2(s.vel_enu_mps[0], s.vel_enu_mps[1])) == pytest.approx(45.0, abs=0.2)
    assert s.groundspeed_mps == pytest.approx(50.0, abs=0.1)
    assert abs(s.vel_enu_mps[2]) < 0.1
    assert 0.2 < s.throttle_norm < 1.0, "engine running, trim throttle set"
    # Trimmed: 5 s hands-off (the trim's commands held) stays level at speed.
    ac.advance(600)
    s2 = ac.state()
    assert ac.t_s == pytest.approx(5.0, abs=1e-6)
    assert abs(s2.alt_msl_m - 1000.0) < 1.0 and abs(s2.airspeed_mps - 50.0) < 0.3
    assert abs(math.degrees(s2.roll_rad)) < 2.0
    assert ac.divergence() is None


def test_geodesy_matches_pymap3d():
    ac = make()
    ac.advance(240)
    s = ac.state()
    # ENU from the wrapper's affine map against pymap3d's own conversion of the geodetic state (frame
    # origin: origin lat/lon at the ground elevation, as the link decodes telemetry).
    e, n, u = pymap3d.geodetic2enu(s.lat_deg, s.lon_deg, s.alt_msl_m, 47.0, 8.0, 300.0)
    assert np.allclose(s.pos_enu_m, (e, n, u), atol=0.02)
    lat, lon, _ = pymap3d.enu2geodetic(3000.0, -2000.0, 700.0, 47.0, 8.0, 300.0)
    assert s.lat_deg == pytest.approx(lat, abs=1e-3) and s.lon_deg == pytest.approx(lon, abs=1e-3)


def test_wind_moves_the_ground_track():
    # Wind towards east at 10 m/s, heading north: ground velocity gains +10 m/s east.
    ac = make(heading_deg=0.0, wind_ned_mps=(0.0, 10.0, 0.0))
    s = ac.state()
    assert s.airspeed_mps == pytest.approx(50.0, abs=0.1)
    assert s.vel_enu_mps[0] == pytest.approx(10.0, abs=0.2)
    assert s.vel_enu_mps[1] == pytest.approx(50.0, abs=0.3)


def test_quiet(capfd):
    make()
    out, err = capfd.readouterr()
    assert out == "" and err == ""


def test_turbulence_seeds_differ_per_aircraft_and_repeat():
    assert turbulence_seed(0) >= 2 and turbulence_seed(1) >= 2 and turbulence_seed(0) != turbulence_seed(1)

    def fly(seed):
        ac = make(seed=seed, turbulence_severity=3, turbulence_windspeed_20ft_mps=7.7)
        ac.advance(360)
        return ac.state()

    a, b, c = fly(5), fly(5), fly(6)
    assert np.array_equal(a.pos_enu_m, b.pos_enu_m) and a.roll_rad == b.roll_rad
    assert not np.allclose(a.pos_enu_m, c.pos_enu_m, atol=1e-3)


def test_trim_failure_is_a_clear_error():
    with pytest.raises(AircraftInitError, match=r"c172p.*150 m/s"):
        make(speed_mps=150.0)


def test_bad_arguments_rejected():
    with pytest.raises(ValueError, match="start_enu_m"):
        make(start_enu_m=(0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="above the ground"):
        make(alt_msl_m=250.0)
    with pytest.raises(ValueError, match="turbulence_severity"):
        make(turbulence_severity=9)
    ac = make()
    with pytest.raises(ValueError, match="non-finite"):
        ac.apply(ControlCommands(aileron=float("nan"), elevator=0.0, rudder=0.0, throttle=0.5))


def test_commands_reach_the_surfaces():
    ac = make()
    ac.apply(ControlCommands(aileron=0.5, elevator=0.0, rudder=0.0, throttle=1.0))
    ac.advance(60)
    s = ac.state()
    assert s.aileron_norm > 0.3 and s.throttle_norm == pytest.approx(1.0)
    assert s.roll_rad > 0.05, "positive aileron rolls right"


def test_stall_is_detected():
    ac = make()
    assert ac.divergence() is None
    ac.apply(ControlCommands(aileron=0.0, elevator=-1.0, rudder=0.0, throttle=0.0))
    names = set()
    for _ in range(30 * 4):  # up to 30 s
        ac.advance(30)
        d = ac.divergence()
        if d:
            names.add(d)
            break
    assert names == {"stall"}
    assert "alpha" in ac.divergence_detail


def test_ground_contact_is_detected():
    ac = make(alt_msl_m=360.0)  # 60 m above the ground
    ac.apply(ControlCommands(aileron=0.0, elevator=0.12, rudder=0.0, throttle=0.0))  # a shallow dive
    d = None
    for _ in range(40 * 4):
        ac.advance(30)
        d = ac.divergence()
        if d:
            break
    assert d == "ground contact"


def test_non_finite_state_is_detected():
    ac = make()
    ac.fdm["position/h-sl-ft"] = float("nan")
    assert ac.divergence() == "non-finite state"


def test_f16_trims_fast_and_high():
    ac = make("f16", alt_msl_m=6000.0, speed_mps=200.0, ground_alt_m=0.0)
    s = ac.state()
    assert s.airspeed_mps == pytest.approx(200.0, abs=0.2) and s.alt_msl_m == pytest.approx(6000.0, abs=0.1)
    ac.advance(240)
    assert abs(ac.state().alt_msl_m - 6000.0) < 2.0 and ac.divergence() is None


def test_state_is_a_proper_aircraft_state():
    import dataclasses

    from aircraft.state import AircraftState

    s = make().state()
    assert type(s) is AircraftState
    rebuilt = AircraftState(**{f.name: getattr(s, f.name) for f in dataclasses.fields(AircraftState)})
    for f in dataclasses.fields(AircraftState):
        assert np.array_equal(getattr(s, f.name), getattr(rebuilt, f.name)), f.name
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.t_s = 1.0  # type: ignore[misc]
    assert isinstance(s.pos_enu_m, np.ndarray) and s.pos_enu_m.shape == (3,) and s.vel_enu_mps.shape == (3,)
