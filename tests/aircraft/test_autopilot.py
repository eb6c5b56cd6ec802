"""The inner autopilot flying real JSBSim aircraft: altitude hold in turns, speed and heading changes,
bounded errors in MIL-SPEC turbulence, determinism, and the features that make it fly the planner's
double integrator (preview, measured-acceleration loops, elevator on speed). Short simulated times."""
from __future__ import annotations

import dataclasses
import math
from types import MappingProxyType

import numpy as np
import pytest

from aircraft.autopilot import Autopilot
from aircraft.calibration import Segment, calibrate
from aircraft.jsbsim_aircraft import JSBSimAircraft
from aircraft.profile import load_profile
from aircraft.state import Reference

FDM_HZ, AP_HZ = 120, 40


def zoh_reference(r0, v0, accs, T):
    """A ZOH double-integrator plan (the planner's model) as a function t -> (r, v, a), 2-D."""
    accs = [np.asarray(a, float) for a in accs]
    rs, vs = [np.asarray(r0, float)], [np.asarray(v0, float)]
    for a in accs:
        rs.append(rs[-1] + vs[-1] * T + 0.5 * a * T * T)
        vs.append(vs[-1] + a * T)

    def ref(t):
        j = min(int(t // T), len(accs))
        tau = t - j * T
        a = accs[j] if j < len(accs) else np.zeros(2)
        return rs[j] + vs[j] * tau + 0.5 * a * tau * tau, vs[j] + a * tau, a

    return ref, vs


def turn_inputs(v0, a_lat, turn_deg, T):
    """ZOH inputs for a constant-speed turn (right if a_lat > 0) of turn_deg, then straight."""
    v = np.asarray(v0, float)
    speed = float(np.hypot(*v))
    step = 2 * math.asin(min(1.0, abs(a_lat) * T / (2 * speed)))  # chord |dv| = a T
    accs, left = [], math.radians(turn_deg)
    while left > 1e-9:
        d = min(step, left)
        s = -math.copysign(1.0, a_lat)  # right turn = clockwise in ENU
        c, sn = math.cos(s * d), math.sin(s * d)
        vn = np.array([c * v[0] - sn * v[1], sn * v[0] + c * v[1]])
        accs.append((vn - v) / T)
        v, left = vn, left - d
    return accs, v


def with_gains(name, **gains):
    """The packaged profile with some autopilot gains overridden."""
    prof = load_profile(name)
    return dataclasses.replace(prof, gains=MappingProxyType({**prof.gains, **gains}))


def fly(profile, ref, t_end, alt, **kw):
    """Fly ref for t_end seconds; return per-tick arrays and the aircraft."""
    args = dict(origin_lat_deg=47.0, origin_lon_deg=8.0, ground_alt_m=0.0, start_enu_m=(0.0, 0.0),
                alt_msl_m=alt, heading_deg=0.0, speed_mps=profile.cruise_mps, fdm_hz=FDM_HZ, seed=3)
    args.update(kw)
    ac = JSBSimAircraft(profile, **args)
    ap = Autopilot(profile, 1.0 / AP_HZ, wind_ned_mps=args.get("wind_ned_mps", (0.0, 0.0, 0.0)))
    rows = []
    while ac.t_s < t_end - 1e-9:
        s = ac.state()
        p, v, a = ref(s.t_s)
        cmd = ap.step(s, Reference(np.array([p[0], p[1], alt]), np.array([v[0], v[1], 0.0]), np.array([a[0], a[1], 0.0])))
        ac.apply(cmd)
        ac.advance(FDM_HZ // AP_HZ)
        assert ac.divergence() is None, ac.divergence_detail
        rows.append((s.t_s, s.alt_msl_m - alt, float(np.hypot(*(s.pos_enu_m[:2] - p))), s.airspeed_mps,
                     math.degrees(s.yaw_rad), math.degrees(s.roll_rad), float(np.hypot(*(s.vel_enu_mps[:2] - v)))))
    return np.array(rows), ac


@pytest.mark.parametrize("a_lat", [2.5, -2.5])
def test_c172p_holds_altitude_through_90_degree_turns(a_lat):
    prof = load_profile("c172p")
    T = 5.0
    v0 = np.array([0.0, prof.cruise_mps])
    accs, v_end = turn_inputs(v0, a_lat, 90.0, T)
    ref, _ = zoh_reference((0.0, 0.0), v0, [np.zeros(2)] + accs, T)
    t_end = (len(accs) + 3) * T
    rows, ac = fly(prof, ref, t_end, 1000.0)
    assert np.abs(rows[:, 1]).max() < 3.0, "altitude within a few metres"
    assert rows[:, 2].max() < 40.0, "position tracking"
    assert rows[-1, 2] < 10.0
    heading_target = 90.0 if a_lat > 0 else 270.0
    assert abs((rows[-1, 4] - heading_target + 180) % 360 - 180) < 3.0, "new heading reached"
    assert np.abs(rows[:, 5]).max() <= prof.max_bank_deg + 3.0, "bank limit"


def test_c172p_speed_step_is_tracked():
    prof = load_profile("c172p")
    T = 5.0
    v0 = np.array([0.0, prof.cruise_mps])
    a = prof.f_max_mps2
    n = int(round(5.0 / (a * T)))  # +5 m/s
    ref, vs = zoh_reference((0.0, 0.0), v0, [np.zeros(2)] + [np.array([0.0, a])] * n + [np.zeros(2)] * 4, T)
    rows, _ = fly(prof, ref, (n + 5) * T, 1000.0)
    target = prof.cruise_mps + n * a * T
    assert abs(rows[-1, 3] - target) < 1.0, "airspeed reached the new speed"
    assert rows[:, 2].max() < 5.0 and rows[-1, 2] < 2.0
    # The elevator flies the speed change and the throttle's energy loop gives the height back.
    assert np.abs(rows[:, 1]).max() < 10.0
    assert abs(rows[-1, 1]) < 2.0


def test_c172p_heading_change_from_an_offset_start_is_tracked():
    # The plan starts 60 m to the east of the aircraft heading east while the aircraft heads north:
    # feedback must turn it onto the plan.
    prof = load_profile("c172p")
    V = prof.cruise_mps
    ref, _ = zoh_reference((60.0, 0.0), (V * math.sin(math.radians(30)), V * math.cos(math.radians(30))), [], 5.0)
    rows, _ = fly(prof, ref, 60.0, 1000.0)
    assert rows[-1, 2] < 10.0, "converged onto the plan"
    assert abs((rows[-1, 4] - 30.0 + 180) % 360 - 180) < 3.0
    # A large offset asks more along-track acceleration than thrust sustains: the height traded for it is
    # bounded by the along-track command cap and the height guard.
    assert np.abs(rows[:, 1]).max() < 20.0


def test_bounded_errors_in_milspec_turbulence():
    prof = load_profile("c172p")
    T = 5.0
    v0 = np.array([0.0, prof.cruise_mps])
    accs, _ = turn_inputs(v0, 2.0, 90.0, T)
    ref, _ = zoh_reference((0.0, 0.0), v0, [np.zeros(2)] + accs + [np.zeros(2)] * 2, T)
    rows, _ = fly(prof, ref, (len(accs) + 3) * T, 1000.0, turbulence_severity=3,
                  turbulence_windspeed_20ft_mps=7.7, wind_ned_mps=(3.0, -4.0, 0.0))
    assert np.abs(rows[:, 1]).max() < 20.0
    assert rows[:, 2].max() < 60.0
    assert rows[:, 3].min() > prof.stall_mps * 1.3


def test_f16_holds_altitude_in_a_turn():
    prof = load_profile("f16")
    T = 5.0
    v0 = np.array([0.0, prof.cruise_mps])
    accs, _ = turn_inputs(v0, 5.0, 90.0, T)
    ref, _ = zoh_reference((0.0, 0.0), v0, [np.zeros(2)] + accs + [np.zeros(2)], T)
    rows, _ = fly(prof, ref, (len(accs) + 2) * T, prof.default_altitude_m)
    assert np.abs(rows[:, 1]).max() < 10.0
    assert rows[:, 2].max() < 60.0


def test_deterministic_and_reset_is_bumpless():
    prof = load_profile("c172p")
    V = prof.cruise_mps
    ref, _ = zoh_reference((0.0, 0.0), (0.0, V), [np.array([1.0, 0.0])] * 2, 5.0)
    a, _ = fly(prof, ref, 10.0, 1000.0, turbulence_severity=2, turbulence_windspeed_20ft_mps=5.0)
    b, _ = fly(prof, ref, 10.0, 1000.0, turbulence_severity=2, turbulence_windspeed_20ft_mps=5.0)
    assert np.array_equal(a, b)
    ac = JSBSimAircraft(prof, origin_lat_deg=47.0, origin_lon_deg=8.0, ground_alt_m=0.0, start_enu_m=(0.0, 0.0),
                        alt_msl_m=1000.0, heading_deg=0.0, speed_mps=V, fdm_hz=FDM_HZ, seed=1)
    ap = Autopilot(prof, 1.0 / AP_HZ)
    s = ac.state()
    hold = Reference(np.array([*s.pos_enu_m[:2], 1000.0]), np.array([*s.vel_enu_mps[:2], 0.0]), np.zeros(3))
    for _ in range(2):
        cmd = ap.step(s, hold)
        # On the trimmed aircraft with its own state as the reference, the commands are the trim.
        assert cmd.throttle == pytest.approx(s.throttle_norm, abs=0.02)
        assert cmd.aileron == pytest.approx(s.aileron_norm, abs=0.01)
        assert cmd.rudder == pytest.approx(s.rudder_norm, abs=0.01)
        assert abs(cmd.elevator) < 0.05  # the pitch trim sits in its own JSBSim channel
        assert set(ap.last_debug) >= {"bank_cmd_rad", "pitch_cmd_rad", "alt_err_m"}
        ap.reset()
        assert ap.last_debug == {}


def test_bad_dt_and_wind_rejected():
    with pytest.raises(ValueError, match="dt_s"):
        Autopilot(load_profile("c172p"), 0.0)
    with pytest.raises(ValueError, match="wind_ned_mps"):
        Autopilot(load_profile("c172p"), 0.025, wind_ned_mps=(1.0, float("nan"), 0.0))
    with pytest.raises(ValueError, match="wind_ned_mps"):
        Autopilot(load_profile("c172p"), 0.025, wind_ned_mps=(1.0, 2.0))


@pytest.mark.parametrize("name", ["c172p", "c182", "f16"])
def test_no_throttle_limit_cycle_in_steady_flight(name):
    # Regression: a throttle loop faster than the propeller/engine lag rang idle <-> full every ~6 s
    # with +-1 m/s of speed, even at constant speed on a straight line.
    prof = load_profile(name)
    V = prof.cruise_mps

    def ref(t):
        return np.array([0.0, V * t]), np.array([0.0, V]), np.zeros(2)

    rows, _ = fly(prof, ref, 60.0, prof.default_altitude_m, speed_mps=0.96 * V)
    late = rows[rows[:, 0] > 40.0]
    assert np.ptp(late[:, 3]) < 0.3, "airspeed settles"
    assert late[:, 2].max() < 2.0 and np.abs(late[:, 1]).max() < 2.0


def _w_max(prof, segs, **kw):
    res = calibrate(prof, T_s=5.0, seed=0, segments=segs, settle_s=10.0, **kw)
    assert res["diverged"] is None
    return res["w_inf"]["max"], res


REVERSALS = [Segment("straight", 1, 0.0, 0.0)] + [Segment("reversal", 1, s * 0.78, 0.0) for s in (1, -1, 1, -1, 1, -1)]
SPEED_STEPS = [Segment("straight", 1, 0.0, 0.0)] + [Segment("speed", 1, 0.0, a) for a in (0.78, 0.78, -0.78, -0.78, 0.78)]


def test_preview_removes_the_lag_at_the_planners_input_steps():
    # Lateral reversals at F every step, re-planned from the measured state: without preview the bank
    # lag at each step's start (where w weighs most) shows; with it the flown acceleration switches with
    # the plan.
    with_preview, _ = _w_max(load_profile("c172p"), REVERSALS)
    without, _ = _w_max(with_gains("c172p", preview_s=0.0), REVERSALS)
    assert with_preview < 0.02
    assert with_preview < 0.6 * without


def test_elevator_on_speed_flies_the_planners_speed_changes():
    # Along-track steps at F: with the elevator on speed w stays a fraction of F_w; on throttle alone
    # (speed_weight 0, a classic altitude hold) the engine's lag and limits show as w above F_w.
    prof = load_profile("c172p")
    on_elevator, res = _w_max(prof, SPEED_STEPS)
    on_throttle, _ = _w_max(with_gains("c172p", speed_weight=0.0), SPEED_STEPS)
    assert on_elevator < 0.5 * prof.f_w_mps2 < prof.f_w_mps2 < on_throttle
    assert res["envelope"]["max_alt_dev_m"] < 10.0


def test_measured_acceleration_loop_rejects_gusts():
    # Straight flight in MIL-SPEC severity 3: the lateral loop closed on the measured acceleration
    # answers the gusts within the step.
    straight = [Segment("straight", 12, 0.0, 0.0)]
    kw = dict(turbulence_severity=3, turbulence_windspeed_20ft_mps=7.7)
    closed, _ = _w_max(load_profile("c172p"), straight, **kw)
    opened, _ = _w_max(with_gains("c172p", lat_acc_k=0.0), straight, **kw)
    assert closed < opened


def test_known_wind_turns_with_the_air_track():
    # A 180-degree turn at F from east to west in a 9.4 m/s wind (towards north-west), planned at constant
    # airspeed as a planner that knows the wind plans it: the ground speed swings by twice the wind along the
    # turn, the airspeed stays put, and w stays below the profile's F_w.
    prof = load_profile("c172p")
    turn = [Segment("straight", 1, 0.0, 0.0), Segment("turn", 40, 0.78, 0.0)]
    w, res = _w_max(prof, turn, wind_ned_mps=(5.0, -8.0, 0.0))
    assert w < prof.f_w_mps2
    assert res["envelope"]["max_airspeed_mps"] - res["envelope"]["min_airspeed_mps"] < 4.0
