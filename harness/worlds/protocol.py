"""The World protocol: what the one loop (harness/sim/loop.py) needs of a simulated world.

A world owns its plant and its truth log; the loop owns time, the planner, goals, membership and
events. Time is an integer tick count on the world's own clock (``tick_hz``); the loop only ever asks a
world to advance to a tick, so every rate the scenario accepts lands on an exact tick.

Per planner step the loop calls, in this order: ``advance_to(n)`` (simulate up to and including tick n,
sampling truth), ``diverged()`` (aircraft whose state can no longer be trusted), ``truth()`` (exact truth
states for the analysis channel), ``measure(t, active)`` (what the planner sees: measured states, plans
heard, and the notes of what was stale), then ``command(t, out, active)`` with the planner's output.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from harness.sim.results import Track
from planners.contract import Plan, PlannerOutput, VehicleState


@dataclass
class Measurement:
    """What the planner sees at one step.

    states: measured states of the active aircraft that could be measured (an aircraft never heard is
    absent). plans: the plans the planner believes each aircraft flies. stale: aircraft whose newest
    state is older than the staleness limit (dead-reckoned). predicted: aircraft whose plan the planner
    had to take from an older message. messages: coordination messages delivered since the last step,
    (t_sent_s, sender, receiver, value).
    """

    states: dict[str, VehicleState]
    plans: dict[str, Plan]
    stale: tuple[str, ...] = ()
    predicted: tuple[str, ...] = ()
    messages: tuple[tuple[float, str, str, float], ...] = ()


@dataclass
class WorldOutput:
    """What a world hands back when the run ends: dense truth tracks, link statistics (None without a
    link), ZOH segments (linear world: per aircraft rows t0_s, t1_s, x, y, vx, vy, ax, ay, active, for the
    exact continuous-time separation) and world-specific notes."""

    tracks: dict[str, Track]
    link: dict[str, Any] | None = None
    segments: dict[str, np.ndarray] = field(default_factory=dict)
    info: dict[str, Any] = field(default_factory=dict)


class World(Protocol):
    """A simulated world driven by harness.sim.loop.run_world."""

    name: str
    tick_hz: float

    def advance_to(self, n: int, active: Sequence[str]) -> None:
        """Simulate up to tick n inclusive; ``active``: aircraft in the problem (truth samples say so)."""

    def diverged(self) -> dict[str, str]:
        """Aircraft (still simulated) whose state can no longer be trusted -> reason. They stop being
        simulated; the loop removes them from the problem."""

    def truth(self) -> dict[str, np.ndarray]:
        """Exact truth state (x, y, vx, vy) in m, m/s of every simulated aircraft now."""

    def measure(self, t_s: float, active: Sequence[str]) -> Measurement:
        """What the planner sees now."""

    def command(self, t_s: float, out: PlannerOutput, active: Sequence[str]) -> None:
        """Hand the planner's output to the aircraft (plans, broadcasts)."""

    def remove(self, vid: str) -> None:
        """The aircraft left the sector (arrived, dropped out, diverged): no longer simulated."""

    def finish(self) -> WorldOutput:
        """End of run: close the link, build the tracks."""
