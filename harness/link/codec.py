"""MAVLink encoding of aircraft telemetry and plans, and their decoding on the other side.

Units are converted here and nowhere else: the harness is SI and local ENU (x east, y north, z up);
MAVLink carries scaled integers (1e-7 deg, mm, cm/s, cdeg) and NED. Geodesy uses pymap3d (WGS-84).
The vehicle's clock ("time since boot") is the simulation clock: the aircraft boots at sim time 0.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
import pymap3d

from harness.link import mavlink_dialect as mav2
from planners.contract import Plan

# Samples per HARNESS_PLAN_CHUNK (the dialect's array length).
CHUNK_SAMPLES = 4
NO_ARRIVAL = 255
MAX_PLAN_SAMPLES = 254  # n_samples is a uint8 and 255 is reserved

# Fixed epoch for simulated time 0 (2025-01-01T00:00:00Z): tlog stamps and signing timestamps are
# derived from it, so two runs of one scenario write identical bytes.
SIM_EPOCH_UNIX_S = 1_735_689_600
_SIGNING_EPOCH_UNIX_S = 1_420_070_400  # MAVLink signing counts 10 us units from 2015-01-01T00:00:00Z

# ArduPlane's mode numbers. HEARTBEAT says MAV_AUTOPILOT_ARDUPILOTMEGA: ground stations name a custom
# mode only for an autopilot type they know (MAVSDK reports UNKNOWN for MAV_AUTOPILOT_GENERIC), and
# these aircraft answer as ArduPlane does wherever they answer at all (.watcher_port).
MODE_NUMBERS = MappingProxyType({"MANUAL": 0, "CRUISE": 7, "AUTO": 10, "RTL": 11, "LOITER": 12, "GUIDED": 15})

_SENSORS = (
    mav2.MAV_SYS_STATUS_SENSOR_3D_GYRO | mav2.MAV_SYS_STATUS_SENSOR_3D_ACCEL
    | mav2.MAV_SYS_STATUS_SENSOR_3D_MAG | mav2.MAV_SYS_STATUS_SENSOR_ABSOLUTE_PRESSURE
    | mav2.MAV_SYS_STATUS_SENSOR_DIFFERENTIAL_PRESSURE | mav2.MAV_SYS_STATUS_SENSOR_GPS
    | mav2.MAV_SYS_STATUS_SENSOR_ANGULAR_RATE_CONTROL | mav2.MAV_SYS_STATUS_SENSOR_ATTITUDE_STABILIZATION
    | mav2.MAV_SYS_STATUS_SENSOR_YAW_POSITION | mav2.MAV_SYS_STATUS_SENSOR_Z_ALTITUDE_CONTROL
    | mav2.MAV_SYS_STATUS_SENSOR_XY_POSITION_CONTROL | mav2.MAV_SYS_STATUS_SENSOR_MOTOR_OUTPUTS
    | mav2.MAV_SYS_STATUS_PREARM_CHECK  # healthy: pre-arm checks pass (MAVSDK's is_armable, as ArduPilot sets it)
)
# The setpoint is horizontal: the autopilot holds the assigned altitude, so z and yaw are ignored.
SETPOINT_TYPE_MASK = (
    mav2.POSITION_TARGET_TYPEMASK_Z_IGNORE | mav2.POSITION_TARGET_TYPEMASK_VZ_IGNORE
    | mav2.POSITION_TARGET_TYPEMASK_AZ_IGNORE | mav2.POSITION_TARGET_TYPEMASK_YAW_IGNORE
    | mav2.POSITION_TARGET_TYPEMASK_YAW_RATE_IGNORE
)
_TWO_PI = 2.0 * math.pi


def signing_timestamp(t_s: float) -> int:
    """MAVLink 2 signing timestamp (10 us units since 2015-01-01) for simulated time t_s (s)."""
    return (SIM_EPOCH_UNIX_S - _SIGNING_EPOCH_UNIX_S) * 100_000 + int(round(t_s * 100_000))


def tlog_usec(t_s: float) -> int:
    """tlog stamp (us since the Unix epoch) for simulated time t_s (s)."""
    return SIM_EPOCH_UNIX_S * 1_000_000 + int(round(t_s * 1e6))


def time_boot_ms(t_s: float) -> int:
    return int(round(t_s * 1000.0)) & 0xFFFFFFFF


def _i16(v: float) -> int:
    i = int(round(v))
    return i if -32768 <= i <= 32767 else (32767 if i > 0 else -32768)


def _wrap_pi(a: float) -> float:
    return (a + math.pi) % _TWO_PI - math.pi


def _deg360(a_rad: float) -> float:
    return math.degrees(float(a_rad)) % 360.0


def text_field(value) -> str:
    """A MAVLink char[] field as text (pymavlink gives str or bytes, NUL-padded)."""
    if isinstance(value, (bytes, bytearray)):
        value = value.decode("ascii", "replace")
    return value.rstrip("\x00")


def pack(mav: mav2.MAVLink, msg: mav2.MAVLink_message) -> bytes:
    """Real MAVLink 2 bytes of ``msg`` from ``mav`` (its system id, sequence and signing)."""
    buf = msg.pack(mav)
    mav.seq = (mav.seq + 1) % 256
    mav.total_packets_sent += 1
    mav.total_bytes_sent += len(buf)
    return bytes(buf)


# ---- telemetry (vehicle side) ---------------------------------------------------------------------

def heartbeat(mav: mav2.MAVLink, armed: bool, mode: str) -> mav2.MAVLink_message:
    """base_mode as ArduPlane computes it (GCS_MAVLINK_Plane::base_mode): MANUAL manual input, CRUISE
    stabilised, the navigating modes guided and stabilised; custom mode always on."""
    base = mav2.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
    if mode == "MANUAL":
        base |= mav2.MAV_MODE_FLAG_MANUAL_INPUT_ENABLED
    elif mode == "CRUISE":
        base |= mav2.MAV_MODE_FLAG_STABILIZE_ENABLED
    else:
        base |= mav2.MAV_MODE_FLAG_GUIDED_ENABLED | mav2.MAV_MODE_FLAG_STABILIZE_ENABLED
    if armed:
        base |= mav2.MAV_MODE_FLAG_SAFETY_ARMED
    return mav.heartbeat_encode(
        mav2.MAV_TYPE_FIXED_WING, mav2.MAV_AUTOPILOT_ARDUPILOTMEGA, base, MODE_NUMBERS[mode],
        mav2.MAV_STATE_ACTIVE if armed else mav2.MAV_STATE_STANDBY,
    )


def sys_status(mav: mav2.MAVLink, drop_rate_comm: int, errors_comm: int) -> mav2.MAVLink_message:
    """drop_rate_comm: uplink packets lost as the vehicle infers them (per 10 000); errors_comm: CRC
    and signature failures. The airframes have no battery model: voltage, current and charge "not sent"
    (UINT16_MAX, -1, -1), as common.xml says, and no battery sensor (MAVSDK 4.1 reads the UINT16_MAX as
    65.535 V)."""
    return mav.sys_status_encode(
        _SENSORS, _SENSORS, _SENSORS, 0, 0xFFFF, -1, -1, min(drop_rate_comm, 10000),
        min(errors_comm, 0xFFFF), 0, 0, 0, 0,
    )


def global_position_int(mav: mav2.MAVLink, t_s: float, s) -> mav2.MAVLink_message:
    ve, vn, vu = s.vel_enu_mps.tolist()  # Python floats: numpy scalar arithmetic is several times slower
    return mav.global_position_int_encode(
        time_boot_ms(t_s), int(round(s.lat_deg * 1e7)), int(round(s.lon_deg * 1e7)),
        int(round(s.alt_msl_m * 1000.0)), int(round(s.agl_m * 1000.0)),
        _i16(vn * 100.0), _i16(ve * 100.0), _i16(-vu * 100.0),
        int(round(_deg360(s.yaw_rad) * 100.0)) % 36000,
    )


def local_position_ned(mav: mav2.MAVLink, t_s: float, s) -> mav2.MAVLink_message:
    e, n, u = s.pos_enu_m.tolist()
    ve, vn, vu = s.vel_enu_mps.tolist()
    return mav.local_position_ned_encode(time_boot_ms(t_s), n, e, -u, vn, ve, -vu)


def attitude(mav: mav2.MAVLink, t_s: float, s) -> mav2.MAVLink_message:
    return mav.attitude_encode(
        time_boot_ms(t_s), float(s.roll_rad), float(s.pitch_rad), _wrap_pi(float(s.yaw_rad)),
        float(s.p_radps), float(s.q_radps), float(s.r_radps),
    )


def vfr_hud(mav: mav2.MAVLink, s) -> mav2.MAVLink_message:
    ve, vn, vu = s.vel_enu_mps.tolist()
    return mav.vfr_hud_encode(
        float(s.airspeed_mps), math.hypot(ve, vn), int(_deg360(s.yaw_rad)) % 360,
        max(0, min(100, int(round(s.throttle_norm * 100.0)))), float(s.alt_msl_m), vu,
    )


# ---- telemetry (ground side) ----------------------------------------------------------------------

@dataclass(frozen=True, slots=True)
class Fix:
    """A decoded position fix: time of validity (s), ENU position and velocity (2,), altitude m MSL."""

    t_s: float
    pos_m: np.ndarray
    vel_mps: np.ndarray
    alt_msl_m: float


def decode_global_position_int(m, lat0_deg: float, lon0_deg: float, h0_m: float) -> Fix:
    lat, lon, alt = m.lat * 1e-7, m.lon * 1e-7, m.alt * 1e-3
    e, n, _u = pymap3d.geodetic2enu(lat, lon, alt, lat0_deg, lon0_deg, h0_m)
    return Fix(m.time_boot_ms * 1e-3, np.array([e, n]), np.array([m.vy * 0.01, m.vx * 0.01]), alt)


# ---- setpoints and plans --------------------------------------------------------------------------

def setpoint(mav: mav2.MAVLink, t_s: float, target_system: int, plan: Plan) -> mav2.MAVLink_message:
    """SET_POSITION_TARGET_LOCAL_NED: the plan's reference at t_s (position, velocity, acceleration)."""
    p, v, a = plan.reference(t_s)
    return mav.set_position_target_local_ned_encode(
        time_boot_ms(t_s), target_system, mav2.MAV_COMP_ID_AUTOPILOT1, mav2.MAV_FRAME_LOCAL_NED,
        SETPOINT_TYPE_MASK, float(p[1]), float(p[0]), 0.0, float(v[1]), float(v[0]), 0.0,
        float(a[1]), float(a[0]), 0.0, 0.0, 0.0,
    )


@dataclass(frozen=True, slots=True)
class Setpoint:
    """A decoded setpoint: time (s), ENU position (m), velocity (m/s), acceleration (m/s^2), each (2,)."""

    t_s: float
    pos_m: np.ndarray
    vel_mps: np.ndarray
    acc_mps2: np.ndarray


def decode_setpoint(m) -> Setpoint:
    return Setpoint(m.time_boot_ms * 1e-3, np.array([m.y, m.x]), np.array([m.vy, m.vx]),
                    np.array([m.afy, m.afx]))


def plan_chunks(mav: mav2.MAVLink, plan: Plan, plan_id: int, plan_system: int,
                target_system: int) -> list[mav2.MAVLink_message]:
    """The plan as HARNESS_PLAN_CHUNK messages, CHUNK_SAMPLES samples each."""
    n = plan.positions_m.shape[0]
    if n > MAX_PLAN_SAMPLES:
        raise ValueError(f"plan for {plan.vehicle!r} has {n} samples; the link carries at most {MAX_PLAN_SAMPLES}")
    if plan.accels_mps2.shape[0] != n - 1 or plan.velocities_mps.shape[0] != n:
        raise ValueError(f"plan for {plan.vehicle!r}: positions, velocities must be (N+1, 2) and accels (N, 2)")
    if not (np.isfinite(plan.positions_m).all() and np.isfinite(plan.velocities_mps).all()
            and np.isfinite(plan.accels_mps2).all()):
        raise ValueError(f"plan for {plan.vehicle!r} has non-finite values: not sent")
    if not 0.0 < plan.dt_s < 4294.0:
        raise ValueError(f"plan for {plan.vehicle!r}: dt_s={plan.dt_s} outside (0, 4294) s (uint32 microseconds)")
    pos = plan.positions_m.tolist()
    vel = plan.velocities_mps.tolist()
    acc = plan.accels_mps2.tolist() + [[0.0, 0.0]]
    t0_us = max(0, int(round(plan.t0_s * 1e6)))
    dt_us = int(round(plan.dt_s * 1e6))
    arrival = NO_ARRIVAL if plan.arrival_step is None else int(plan.arrival_step)
    if not 0 <= arrival <= NO_ARRIVAL:
        raise ValueError(f"plan for {plan.vehicle!r}: arrival_step {plan.arrival_step} out of range 0..{n - 1}")
    tgt_comp = mav2.MAV_COMP_ID_AUTOPILOT1 if target_system else 0
    out = []
    pad = [0.0] * CHUNK_SAMPLES
    for first in range(0, n, CHUNK_SAMPLES):
        k = min(CHUNK_SAMPLES, n - first)
        sl = slice(first, first + k)
        cols = [[r[0] for r in pos[sl]], [r[1] for r in pos[sl]], [r[0] for r in vel[sl]],
                [r[1] for r in vel[sl]], [r[0] for r in acc[sl]], [r[1] for r in acc[sl]]]
        cols = [c + pad[: CHUNK_SAMPLES - k] for c in cols]
        out.append(mav.harness_plan_chunk_encode(
            t0_us, dt_us, plan_id & 0xFFFF, target_system, tgt_comp, plan_system, n, first, k, arrival, *cols
        ))
    return out


def plan_id_newer(a: int, b: int | None) -> bool:
    """Serial-number comparison of 16-bit plan ids: is a newer than b?"""
    if b is None:
        return True
    d = (a - b) & 0xFFFF
    return 0 < d < 0x8000


class PlanAssembler:
    """Reassembles plans from chunks that may arrive late, out of order, twice or not at all.

    Keeps at most ``keep`` partial plans (the newest ids). Returns the plan when its last chunk arrives.
    """

    def __init__(self, vehicle: str, keep: int = 4) -> None:
        self.vehicle = vehicle
        self.keep = keep
        self._partial: dict[int, dict] = {}

    def add(self, m) -> tuple[int, Plan] | None:
        pid = m.plan_id
        n = m.n_samples
        if n < 1 or m.first_sample + m.n_valid > n or not 1 <= m.n_valid <= CHUNK_SAMPLES:
            return None  # malformed: ignored (its CRC was fine, so it is a sender bug, not a link error)
        part = self._partial.get(pid)
        if part is None or part["n"] != n or part["t0"] != m.t0_usec:
            part = {"n": n, "t0": m.t0_usec, "dt": m.dt_usec, "arr": m.arrival_step,
                    "data": np.zeros((n, 6)), "have": np.zeros(n, dtype=bool)}
            self._partial[pid] = part
            while len(self._partial) > self.keep:
                del self._partial[next(iter(self._partial))]
        k, f = m.n_valid, m.first_sample
        part["data"][f:f + k] = np.array([m.x[:k], m.y[:k], m.vx[:k], m.vy[:k], m.ax[:k], m.ay[:k]]).T
        part["have"][f:f + k] = True
        if not part["have"].all():
            return None
        del self._partial[pid]
        d = part["data"]
        plan = Plan(
            vehicle=self.vehicle, t0_s=part["t0"] * 1e-6, dt_s=part["dt"] * 1e-6,
            positions_m=d[:, 0:2].copy(), velocities_mps=d[:, 2:4].copy(), accels_mps2=d[:-1, 4:6].copy(),
            arrival_step=None if part["arr"] == NO_ARRIVAL else int(part["arr"]),
        )
        return pid, plan
