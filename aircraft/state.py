"""Aircraft state and commands in SI, shared by the JSBSim wrapper, the autopilot and the link.

Local frame: ENU (x east, y north, z up) in metres about the scenario origin; NED velocities where
MAVLink wants them are converted at the link. Angles in radians; heading (yaw) clockwise from north.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class AircraftState:
    """A snapshot of one aircraft (truth, from the FDM).

    t_s: simulated time (s). lat_deg, lon_deg, alt_msl_m: geodetic position (WGS-84, m MSL).
    agl_m: height above the (flat) ground (m). pos_enu_m, vel_enu_mps: (3,) local ENU.
    roll_rad, pitch_rad, yaw_rad: Euler angles (yaw clockwise from north).
    p_radps, q_radps, r_radps: body rates. airspeed_mps: true airspeed. alpha_rad: angle of attack.
    throttle_norm 0..1, aileron_norm, elevator_norm, rudder_norm -1..1: the surface *positions*.
    """

    t_s: float
    lat_deg: float
    lon_deg: float
    alt_msl_m: float
    agl_m: float
    pos_enu_m: np.ndarray
    vel_enu_mps: np.ndarray
    roll_rad: float
    pitch_rad: float
    yaw_rad: float
    p_radps: float
    q_radps: float
    r_radps: float
    airspeed_mps: float
    alpha_rad: float
    throttle_norm: float
    aileron_norm: float
    elevator_norm: float
    rudder_norm: float

    @property
    def groundspeed_mps(self) -> float:
        return float(np.hypot(self.vel_enu_mps[0], self.vel_enu_mps[1]))


@dataclass(frozen=True)
class ControlCommands:
    """Normalised FCS commands: aileron/elevator/rudder -1..1 (JSBSim sign conventions), throttle 0..1."""

    aileron: float
    elevator: float
    rudder: float
    throttle: float


@dataclass(frozen=True)
class Reference:
    """What the autopilot tracks at one instant: position (m), velocity (m/s), acceleration (m/s^2),
    each (3,) in local ENU (z is the assigned altitude, its rates usually 0).

    acc_ahead_mps2: the plan's acceleration ``Autopilot.preview_s`` seconds later (3,), or None when the
    caller has no preview (the autopilot then feeds forward ``acc_mps2``). A planner's ZOH input jumps at
    every planner step and the airframe answers a bank or pitch change only after a lag; commanding the
    acceleration that lag ahead makes the flown acceleration switch with the plan instead of after it.
    """

    pos_m: np.ndarray
    vel_mps: np.ndarray
    acc_mps2: np.ndarray
    acc_ahead_mps2: np.ndarray | None = None
