"""MAVLink encoding of what ground stations ask a fixed-wing autopilot for, beyond the main telemetry.

Each function returns a pymavlink message for one aircraft's watcher port (:mod:`.watcher_port`):
identification (AUTOPILOT_VERSION), where it is (GPS_RAW_INT, HOME_POSITION, GPS_GLOBAL_ORIGIN),
its clock (SYSTEM_TIME), its state (EXTENDED_SYS_STATE) and what it is tracking
(POSITION_TARGET_GLOBAL_INT, NAV_CONTROLLER_OUTPUT, MISSION_CURRENT). Units are converted here as in
:mod:`.codec`: the harness is SI and local ENU, MAVLink scaled integers and NED.

Home and the EKF origin are the scenario origin, the origin of LOCAL_POSITION_NED: these aircraft start
airborne, so there is no take-off point, and the origin is the one point every frame of the run shares.
"""
from __future__ import annotations

import math
import re

import pymap3d

from harness.link import codec
from harness.link import mavlink_dialect as mav2
from planners.contract import Plan

G = 9.80665  # m/s^2
UINT16_MAX = 0xFFFF
UINT8_MAX = 0xFF
# What the aircraft can do, as AUTOPILOT_VERSION tells a ground station: MAVLink 2, missions as
# MISSION_ITEM_INT, parameters as floats cast from their C type (ArduPilot's encoding, which MAVSDK and
# QGroundControl expect of an ArduPilot autopilot), and local-NED position targets (the plan's setpoint).
CAPABILITIES = (mav2.MAV_PROTOCOL_CAPABILITY_MAVLINK2 | mav2.MAV_PROTOCOL_CAPABILITY_MISSION_INT
                | mav2.MAV_PROTOCOL_CAPABILITY_PARAM_FLOAT | mav2.MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_C_CAST
                | mav2.MAV_PROTOCOL_CAPABILITY_SET_POSITION_TARGET_LOCAL_NED)
# The setpoint's mask with the altitude given: the autopilot holds the assigned altitude (its rates and
# yaw are still not part of the target).
_TARGET_MASK = codec.SETPOINT_TYPE_MASK & ~mav2.POSITION_TARGET_TYPEMASK_Z_IGNORE


def flight_sw_version(version: str) -> int:
    """AUTOPILOT_VERSION.flight_sw_version of a version string: major, minor, patch bytes and the
    release type (FIRMWARE_VERSION_TYPE: 255 official, 0 dev), as ArduPilot and PX4 pack it."""
    m = re.match(r"(\d+)\.(\d+)(?:\.(\d+))?(.*)", version)
    if m is None:
        return 0
    major, minor, patch = (int(x or 0) & 0xFF for x in m.groups()[:3])
    kind = mav2.FIRMWARE_VERSION_TYPE_DEV if m.group(4) else mav2.FIRMWARE_VERSION_TYPE_OFFICIAL
    return major << 24 | minor << 16 | patch << 8 | kind


def autopilot_version(mav: mav2.MAVLink, sysid: int, version: str) -> mav2.MAVLink_message:
    """The aircraft's identity: the project's version; uid = its system id (unique in a run)."""
    uid2 = list(f"harness{sysid:03d}".encode()) + [0] * 8
    return mav.autopilot_version_encode(CAPABILITIES, flight_sw_version(version), 0, 0, 0, [0] * 8, [0] * 8,
                                        [0] * 8, 0, 0, sysid, uid2[:18])


def gps_raw_int(mav: mav2.MAVLink, t_s: float, s) -> mav2.MAVLink_message:
    """A 3-D fix at the aircraft's true position (the simulated receiver has no error model, so the
    accuracies and satellite count are sent as unknown)."""
    ve, vn, _ = s.vel_enu_mps.tolist()
    speed = math.hypot(ve, vn)
    cog = int(round(math.degrees(math.atan2(ve, vn)) % 360.0 * 100.0)) % 36000 if speed > 0.1 else UINT16_MAX
    return mav.gps_raw_int_encode(int(round(t_s * 1e6)), mav2.GPS_FIX_TYPE_3D_FIX, int(round(s.lat_deg * 1e7)),
                                  int(round(s.lon_deg * 1e7)), int(round(s.alt_msl_m * 1000.0)), UINT16_MAX,
                                  UINT16_MAX, min(int(round(speed * 100.0)), UINT16_MAX - 1), cog, UINT8_MAX)


def system_time(mav: mav2.MAVLink, t_s: float) -> mav2.MAVLink_message:
    """Simulated time on the fixed epoch of the tlog (codec.SIM_EPOCH_UNIX_S)."""
    return mav.system_time_encode(codec.tlog_usec(t_s), codec.time_boot_ms(t_s))


def home_position(mav: mav2.MAVLink, t_s: float, origin: tuple[float, float, float]) -> mav2.MAVLink_message:
    lat, lon, alt = origin
    return mav.home_position_encode(int(round(lat * 1e7)), int(round(lon * 1e7)), int(round(alt * 1000.0)),
                                    0.0, 0.0, 0.0, [1.0, 0.0, 0.0, 0.0], 0.0, 0.0, 0.0, int(round(t_s * 1e6)))


def gps_global_origin(mav: mav2.MAVLink, t_s: float, origin: tuple[float, float, float]) -> mav2.MAVLink_message:
    lat, lon, alt = origin
    return mav.gps_global_origin_encode(int(round(lat * 1e7)), int(round(lon * 1e7)), int(round(alt * 1000.0)),
                                        int(round(t_s * 1e6)))


def extended_sys_state(mav: mav2.MAVLink) -> mav2.MAVLink_message:
    """In the air from start to end (no take-off or landing is simulated); not a VTOL."""
    return mav.extended_sys_state_encode(mav2.MAV_VTOL_STATE_UNDEFINED, mav2.MAV_LANDED_STATE_IN_AIR)


def next_sample(plan: Plan, t_s: float) -> int:
    """Index of the plan sample the aircraft is flying towards at t_s (s)."""
    return min(plan.positions_m.shape[0] - 1, max(0, int(math.floor((t_s - plan.t0_s) / plan.dt_s)) + 1))


def position_target_global_int(mav: mav2.MAVLink, t_s: float, plan: Plan, origin: tuple[float, float, float],
                               alt_msl_m: float | None) -> mav2.MAVLink_message:
    """The setpoint being tracked: the plan's reference at t_s, at the assigned altitude (m MSL; None
    when not known, then the altitude is marked ignored)."""
    p, v, a = plan.reference(t_s)
    lat0, lon0, h0 = origin
    alt = h0 if alt_msl_m is None else alt_msl_m
    lat, lon, _ = pymap3d.enu2geodetic(float(p[0]), float(p[1]), alt - h0, lat0, lon0, h0)
    mask = _TARGET_MASK if alt_msl_m is not None else codec.SETPOINT_TYPE_MASK
    return mav.position_target_global_int_encode(
        codec.time_boot_ms(t_s), mav2.MAV_FRAME_GLOBAL_INT, mask, int(round(lat * 1e7)), int(round(lon * 1e7)),
        float(alt), float(v[1]), float(v[0]), 0.0, float(a[1]), float(a[0]), 0.0, 0.0, 0.0)


def nav_controller_output(mav: mav2.MAVLink, t_s: float, plan: Plan, s, alt_msl_m: float | None) -> mav2.MAVLink_message:
    """Where the plan leads: nav_roll the coordinated-turn bank of the plan's lateral acceleration
    (deg), nav_pitch the measured pitch (deg; the link does not see the autopilot's internal
    commands), nav_bearing the reference track (deg), target_bearing and wp_dist to the next plan
    sample (deg, m), alt_error (m), xtrack_error the distance to the reference position (m)."""
    p, v, a = plan.reference(t_s)
    ve, vn = float(v[0]), float(v[1])
    speed = math.hypot(ve, vn)
    a_lat = (ve * float(a[1]) - vn * float(a[0])) / speed if speed > 0.0 else 0.0  # left positive
    nav_roll = -math.degrees(math.atan2(a_lat, G))  # right bank positive
    k = next_sample(plan, t_s)
    e, n = s.pos_enu_m[0], s.pos_enu_m[1]
    de, dn = float(plan.positions_m[k, 0] - e), float(plan.positions_m[k, 1] - n)
    alt_err = 0.0 if alt_msl_m is None else alt_msl_m - float(s.alt_msl_m)
    return mav.nav_controller_output_encode(
        nav_roll, math.degrees(float(s.pitch_rad)), int(round(math.degrees(math.atan2(ve, vn)))) % 360,
        int(round(math.degrees(math.atan2(de, dn)))) % 360, min(int(round(math.hypot(de, dn))), UINT16_MAX),
        alt_err, 0.0, math.hypot(float(p[0]) - e, float(p[1]) - n))


def mission_current(mav: mav2.MAVLink, seq: int, total: int) -> mav2.MAVLink_message:
    state = mav2.MISSION_STATE_ACTIVE if total > 1 else mav2.MISSION_STATE_NO_MISSION
    return mav.mission_current_encode(seq, total, state, 0)
