"""Measured along-track authority of an airframe across speeds: what bounds the planner's F and speed band.

At each speed of a grid the aircraft is trimmed level at its default altitude, its autopilot holds height
and track with the elevator (speed_weight 0: the elevator does not trade height for speed here), and the
throttle is forced to full and to idle in two separate runs. The authority is the mean d(airspeed)/dt
over a window after the throttle step (the first second is the engine's spool-up or -down). A speed where
JSBSim cannot trim is skipped below the first one that trims and ends the grid above it, and so does a speed where full throttle gives less than a quarter of
its best acceleration: beyond that the airframe nears its level-flight maximum, where no band can lie.

Units: m/s, m/s^2, s.
"""
from __future__ import annotations

import contextlib
import dataclasses
import math
import os
import sys
from collections.abc import Mapping
from types import MappingProxyType
from typing import Any

import numpy as np

from aircraft.autopilot import Autopilot
from aircraft.jsbsim_aircraft import AircraftInitError, JSBSimAircraft
from aircraft.profile import G0_MPS2, Profile
from aircraft.state import ControlCommands, Reference

# Stall margin for the slowest planner speed: 1.3 x the stall speed at the bank limit's load factor (the
# usual approach-speed margin), since the planner's turns and the autopilot's corrections bank at speed.
STALL_MARGIN = 1.3


def _altitude_hold(profile: Profile) -> Profile:
    gains = dict(profile.gains)
    gains["speed_weight"] = 0.0
    return dataclasses.replace(profile, gains=MappingProxyType(gains))


@contextlib.contextmanager
def _quiet_stdout():
    """JSBSim's trim writes its failure notes to the C stdout, past its logger: hide them while probing
    speeds that may not trim (the failure itself is reported as AircraftInitError)."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), 1)
            yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)


def throttle_step(profile: Profile, speed_mps: float, throttle: float, *, fdm_hz: float = 120.0,
                  autopilot_hz: float = 40.0, window_s: tuple[float, float] = (1.0, 4.0)) -> float:
    """Mean airspeed rate (m/s^2) over ``window_s`` after forcing ``throttle`` (0..1) from a level trim at
    ``speed_mps``, height and track held. Raises AircraftInitError when the speed cannot be trimmed."""
    prof = _altitude_hold(profile)
    alt = prof.default_altitude_m
    n_ap = int(round(fdm_hz / autopilot_hz))
    with _quiet_stdout():
        ac = JSBSimAircraft(prof, origin_lat_deg=47.0, origin_lon_deg=8.0, ground_alt_m=0.0, start_enu_m=(0.0, 0.0),
                            alt_msl_m=alt, heading_deg=0.0, speed_mps=speed_mps, fdm_hz=fdm_hz, seed=0)
    ap = Autopilot(prof, 1.0 / autopilot_hz)
    v_at: dict[float, float] = {}
    while ac.t_s < window_s[1] + 1e-9:
        s = ac.state()
        for tw in window_s:
            if tw not in v_at and s.t_s >= tw - 1e-9:
                v_at[tw] = s.airspeed_mps
        ref = Reference(np.array([0.0, s.pos_enu_m[1], alt]), np.array([0.0, s.vel_enu_mps[1], 0.0]), np.zeros(3))
        c = ap.step(s, ref)
        ac.apply(ControlCommands(c.aileron, c.elevator, c.rudder, throttle))
        ac.advance(n_ap)
    return (v_at[window_s[1]] - v_at[window_s[0]]) / (window_s[1] - window_s[0])


def speed_grid(profile: Profile) -> np.ndarray:
    """Speeds to scan (m/s): from the stall margin to 1.6 x cruise in steps of cruise / 25, with the
    profile's v_min, cruise and v_max among them (so a band can end exactly on the profile's limits)."""
    lo = STALL_MARGIN * profile.stall_mps
    step = profile.cruise_mps / 25.0
    grid = np.round(np.arange(lo, 1.6 * profile.cruise_mps + 1e-9, step), 1)
    return np.unique(np.r_[grid, profile.v_min_mps, profile.cruise_mps, profile.v_max_mps])


def scan(profile: Profile, speeds: np.ndarray | None = None, **kw: Any) -> dict[str, Any]:
    """Full-throttle acceleration and idle deceleration (both m/s^2, deceleration as a positive number)
    per speed, up to the end of the grid (module docstring). Returns lists keyed speed_mps,
    full_throttle_mps2, idle_mps2, authority_mps2 (the smaller of the two)."""
    speeds = speed_grid(profile) if speeds is None else np.asarray(speeds, float)
    out: dict[str, list[float]] = {"speed_mps": [], "full_throttle_mps2": [], "idle_mps2": [], "authority_mps2": []}
    for v in speeds:
        try:
            up = throttle_step(profile, float(v), 1.0, **kw)
            down = -throttle_step(profile, float(v), 0.0, **kw)
        except AircraftInitError:
            if out["speed_mps"]:
                break  # past the level-flight maximum
            continue  # below the slowest speed the model trims at

        out["speed_mps"].append(float(v))
        out["full_throttle_mps2"].append(up)
        out["idle_mps2"].append(down)
        out["authority_mps2"].append(min(up, down))
        if up < 0.25 * max(out["full_throttle_mps2"]):
            break
    return out


def band_for(scan_result: Mapping[str, Any], profile: Profile, f_mps2: float, headroom: float) -> tuple[float, float] | None:
    """The widest contiguous speed band (v_min, v_max; m/s) around cruise, inside the profile's own band,
    where the along-track authority is at least f_mps2 / headroom (the rest is left to the autopilot's
    corrections) and the speed keeps the stall margin at the bank limit; None when cruise itself has too
    little authority. The profile's band bounds it because it carries limits a throttle scan cannot see
    (Mach, structure, the type's operating speeds): the scan can only narrow it."""
    v = np.asarray(scan_result["speed_mps"], float)
    auth = np.asarray(scan_result["authority_mps2"], float)
    if v.size == 0:
        return None
    v_floor = STALL_MARGIN * profile.stall_mps * math.sqrt(1.0 / math.cos(profile.max_bank_rad))
    ok = ((auth * headroom >= f_mps2) & (v >= v_floor - 1e-9) & (v >= profile.v_min_mps - 1e-9)
          & (v <= profile.v_max_mps + 1e-9))
    i = int(np.argmin(np.abs(v - profile.cruise_mps)))
    if not ok[i]:
        return None
    lo = hi = i
    while lo > 0 and ok[lo - 1]:
        lo -= 1
    while hi < v.size - 1 and ok[hi + 1]:
        hi += 1
    return float(v[lo]), float(v[hi])


def lateral_authority_mps2(profile: Profile) -> float:
    """Lateral acceleration a level coordinated turn at the bank limit gives (m/s^2)."""
    return G0_MPS2 * math.tan(profile.max_bank_rad)
