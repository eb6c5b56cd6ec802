"""What a run returns: the result object that reports, recordings and plots consume.

Frame: local ENU (x east, y north, z up) in metres; times in seconds of simulated time from 0.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from planners.base import Plan, SolveStats


@dataclass
class Track:
    """Dense truth of one aircraft in one world, sampled at the truth rate.

    t_s: (n,). pos_m, vel_mps: (n, 3) ENU. active: (n,) bool, False once the aircraft has left the
    problem (arrived, dropped out, diverged): separation is only analysed while both are active.
    att_rad: (n, 3) roll, pitch, heading (heading clockwise from north), or None.
    channels: other per-sample series by name with units in the name (airspeed_mps, throttle_norm,
    aileron_norm, elevator_norm, rudder_norm, ...).
    """

    t_s: np.ndarray
    pos_m: np.ndarray
    vel_mps: np.ndarray
    active: np.ndarray
    att_rad: np.ndarray | None = None
    channels: dict[str, np.ndarray] = field(default_factory=dict)


@dataclass
class PlannerStep:
    """One planner step: the measured states it used (x = (r, v), (4,)), the plans it returned, stats."""

    k: int
    t_s: float
    states: dict[str, np.ndarray]
    plans: dict[str, Plan]
    stats: list[SolveStats]
    info: dict[str, Any] = field(default_factory=dict)


@dataclass
class Event:
    t_s: float
    kind: str  # separation_lost, separation_regained, timeout, fallback, goal_change, link_loss, divergence, arrival
    vehicle: str | None
    text: str


@dataclass
class WorldResult:
    """One world's run: 'linear' (the planner's own model) or 'jsbsim' (6-DOF)."""

    world: str
    tracks: dict[str, Track]
    steps: list[PlannerStep]
    events: list[Event] = field(default_factory=list)
    arrivals_s: dict[str, float | None] = field(default_factory=dict)
    diverged: dict[str, str] = field(default_factory=dict)  # aircraft -> reason (NaN, stall, ground)
    link: dict[str, Any] | None = None  # link counters when the MAVLink link was in the loop
    info: dict[str, Any] = field(default_factory=dict)
    wall_time_s: float = float("nan")


@dataclass
class RunResult:
    scenario: Any  # harness.scenario.Scenario
    worlds: dict[str, WorldResult]
    report: dict[str, Any] = field(default_factory=dict)
    run_dir: str | None = None
    # The same worlds flown by a reference variant of the planner (for 'arrival': coordination off).
    baselines: dict[str, WorldResult] = field(default_factory=dict)


def update_membership(t_s: float, member: dict[str, tuple[float, float | None]], waiting: list[str],
                      active: list[str]) -> list[Event]:
    """Move vehicles whose join time (s) has come from ``waiting`` to ``active`` and drop those whose
    drop-out time has come, in place; returns the join/drop_out events. Both worlds call this at each
    planner step so that membership changes on the same steps in each."""
    events = []
    for v, (join_s, drop_s) in member.items():
        if v in waiting and t_s >= join_s - 1e-9:
            waiting.remove(v)
            active.append(v)
            events.append(Event(t_s, "join", v, f"{v} joined the problem"))
        if v in active and drop_s is not None and t_s >= drop_s - 1e-9:
            active.remove(v)
            events.append(Event(t_s, "drop_out", v, f"{v} dropped out of the problem"))
    return events
