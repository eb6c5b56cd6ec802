"""The worlds a planner flies in, behind one :class:`harness.worlds.protocol.World` protocol.

``linear``: the planner's own model (exact ZOH double integrator plus a bounded disturbance).
``jsbsim``: JSBSim 6-DOF aircraft, the inner autopilot and (by default) the MAVLink link.
"""
from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

# The one list of worlds, in the order reports, recordings and plots show them.
WORLDS: tuple[str, ...] = ("linear", "jsbsim")
# What a user may ask for on the command line and in campaign files.
WORLD_CHOICES: Mapping[str, tuple[str, ...]] = MappingProxyType({**{w: (w,) for w in WORLDS}, "both": WORLDS})


def worlds_for(choice: str) -> tuple[str, ...]:
    """The worlds a choice names ('linear', 'jsbsim' or 'both'); ValueError naming the allowed ones."""
    try:
        return WORLD_CHOICES[choice]
    except KeyError:
        raise ValueError(f"unknown world {choice!r}; allowed: {', '.join(WORLD_CHOICES)}") from None
