"""Airframes: profiles (YAML), the JSBSim 6-DOF wrapper, the inner autopilot and its settled start
(aircraft.settle), and the measurements behind a profile's numbers (aircraft.envelope: along-track
authority; aircraft.calibration: w of the planner's own manoeuvres; aircraft.recommend: band, F, F_w).

Never imports harness or planners. ``JSBSimAircraft`` and ``calibrate`` import jsbsim and load on first
use, so ``import aircraft`` stays light for code that only needs the shared state types or profiles.
"""
from __future__ import annotations

from typing import Any

from aircraft.autopilot import Autopilot
from aircraft.profile import Profile, ProfileError, available_profiles, load_profile
from aircraft.state import AircraftState, ControlCommands, Reference

__all__ = [
    "AircraftInitError", "AircraftState", "Autopilot", "ControlCommands", "JSBSimAircraft", "Profile",
    "ProfileError", "Reference", "available_profiles", "calibrate", "load_profile",
]


def __getattr__(name: str) -> Any:
    if name in ("JSBSimAircraft", "AircraftInitError"):
        from aircraft import jsbsim_aircraft

        return getattr(jsbsim_aircraft, name)
    if name == "calibrate":
        from aircraft.calibration import calibrate

        return calibrate
    raise AttributeError(f"module 'aircraft' has no attribute {name!r}")
