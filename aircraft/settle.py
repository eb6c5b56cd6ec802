"""A settled start: the aircraft flies straight and level on its autopilot before the scenario's t = 0.

JSBSim's trim leaves the aircraft in equilibrium with its trim controls, but the autopilot's integrators,
filters and slew states start from guesses; handing over at t = 0 shows as a disturbance on the first
planner step (the take-over transient). :func:`settled_aircraft` builds the aircraft ``settle_s`` seconds
of straight flight *behind* its start point, flies that lead-in with the autopilot that will fly the
scenario, and resets JSBSim's clock to 0 on arrival: at t = 0 the aircraft is at the start point with the
start velocity, and its autopilot is in steady state.

Start velocity: ``velocity="air"`` (the default) reads the heading and speed as JSBSimAircraft does, the
air-relative heading and true airspeed, so the ground velocity is that plus the steady wind (what a planner
that bounds airspeed in the known wind expects). ``velocity="ground"`` reads them as the ground track and
ground speed, the way a planner without wind and the linear twin read them, so both worlds start the
planner from the same state; the trim is then flown at the air-relative heading and airspeed that give
that ground velocity. Units: m, s, m/s, degrees for headings.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from aircraft.autopilot import Autopilot
from aircraft.jsbsim_aircraft import AircraftInitError, JSBSimAircraft
from aircraft.profile import Profile
from aircraft.state import Reference


def air_relative(heading_deg: float, ground_speed_mps: float, wind_ned_mps: Sequence[float]) -> tuple[float, float]:
    """(heading_deg, airspeed_mps) that give the ground track ``heading_deg`` at ``ground_speed_mps`` in a
    steady horizontal wind (north, east, down; m/s, the direction the air moves towards)."""
    h = math.radians(heading_deg)
    vn, ve = ground_speed_mps * math.cos(h) - wind_ned_mps[0], ground_speed_mps * math.sin(h) - wind_ned_mps[1]
    return math.degrees(math.atan2(ve, vn)) % 360.0, math.hypot(vn, ve)


def settled_aircraft(profile: Profile, autopilot: Autopilot, *, settle_s: float, autopilot_ticks: int,
                     start_enu_m: Sequence[float], heading_deg: float, speed_mps: float, alt_msl_m: float,
                     ground_alt_m: float, wind_ned_mps: Sequence[float] = (0.0, 0.0, 0.0), velocity: str = "air",
                     **kwargs: Any) -> JSBSimAircraft:
    """A trimmed JSBSimAircraft that has flown ``settle_s`` (s) straight and level with ``autopilot``,
    commanded every ``autopilot_ticks`` FDM ticks, and is now at ``start_enu_m`` (x, y; m) with the start
    velocity (``heading_deg`` clockwise from north, ``speed_mps``; air-relative or ground, per
    ``velocity``: module docstring), its clock reset to 0.

    Other keyword arguments go to :class:`JSBSimAircraft` unchanged (origin, fdm_hz, seed, turbulence).
    With settle_s = 0 the aircraft is only trimmed at the air-relative heading and airspeed. Raises
    AircraftInitError when the aircraft diverges during the lead-in.
    """
    if not (settle_s >= 0 and math.isfinite(settle_s)):
        raise ValueError(f"settled_aircraft({profile.name}): settle_s must be >= 0, got {settle_s!r}")
    if int(autopilot_ticks) < 1:
        raise ValueError(f"settled_aircraft({profile.name}): autopilot_ticks must be >= 1, got {autopilot_ticks!r}")
    if velocity not in ("air", "ground"):
        raise ValueError(f"settled_aircraft({profile.name}): velocity must be 'air' or 'ground', got {velocity!r}")
    h = math.radians(heading_deg)
    v_start = np.array([speed_mps * math.sin(h), speed_mps * math.cos(h)])  # ENU
    if velocity == "ground":
        v_g = v_start
        air_heading, air_speed = air_relative(heading_deg, speed_mps, wind_ned_mps)
    else:
        v_g = v_start + np.array([float(wind_ned_mps[1]), float(wind_ned_mps[0])])
        air_heading, air_speed = float(heading_deg), float(speed_mps)
    start = np.asarray(start_enu_m, float)[:2]
    ac = JSBSimAircraft(profile, start_enu_m=tuple(start - v_g * settle_s), heading_deg=air_heading, speed_mps=air_speed,
                        alt_msl_m=alt_msl_m, ground_alt_m=ground_alt_m, wind_ned_mps=wind_ned_mps, **kwargs)
    n_ticks = int(round(settle_s / ac.dt_s))
    if n_ticks == 0:
        return ac
    z = float(alt_msl_m) - float(ground_alt_m)
    p0 = start - v_g * settle_s
    vel, acc = np.array([v_g[0], v_g[1], 0.0]), np.zeros(3)
    n_ap = int(autopilot_ticks)
    m = 0
    while m < n_ticks:
        s = ac.state()
        p = p0 + v_g * (m * ac.dt_s)
        ac.apply(autopilot.step(s, Reference(np.array([p[0], p[1], z]), vel, acc, acc)))
        step = min(n_ap, n_ticks - m)
        ac.advance(step)
        m += step
        why = ac.divergence()
        if why:
            raise AircraftInitError(f"profile {profile.name}: {why} while settling ({ac.divergence_detail})")
    ac.reset_clock()
    return ac
