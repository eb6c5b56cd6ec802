"""What a run returns: the result object that reports, recordings and plots consume.

Frame: local ENU (x east, y north, z up) in metres; times in seconds of simulated time from 0.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal, get_args

import numpy as np

from planners.contract import Plan, SolveStats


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
    """One planner step.

    states: the measured states the planner used (x = (r, v), (4,), m and m/s); plans: the plans it
    returned; stats: one per sub-problem. truth: the exact truth state (4,) of every simulated aircraft
    at t_s (the analysis channel: the disturbance audit reads it). skipped: the step was skipped (an
    active aircraft had never been heard); active: the aircraft in the problem at this step; stale /
    predicted: aircraft whose state was stale / whose plan was an older one's continuation; arrived:
    aircraft the planner reported arrived (they leave the problem after this step). final: the run's
    last tick, where the planner is not called (only the truth is recorded, to audit the step before).
    """

    k: int
    t_s: float
    states: dict[str, np.ndarray]
    plans: dict[str, Plan]
    stats: list[SolveStats]
    info: dict[str, Any] = field(default_factory=dict)
    truth: dict[str, np.ndarray] = field(default_factory=dict)
    skipped: bool = False
    active: tuple[str, ...] = ()
    stale: tuple[str, ...] = ()
    predicted: tuple[str, ...] = ()
    arrived: tuple[str, ...] = ()
    final: bool = False


EventKind = Literal[
    # the loop's
    "goal_change", "join", "drop_out", "arrival", "divergence", "timeout", "fallback", "infeasible",
    "candidate_infeasible", "no_plan", "stale_state", "predicted_plan", "step_skipped",
    # a world's link
    "link_loss",
    # the analysis's
    "separation_lost", "separation_regained",
]
EVENT_KINDS: frozenset[str] = frozenset(get_args(EventKind))


@dataclass
class Event:
    """Something that happened at t_s (s) to ``vehicle`` (None: to the run), described in ``text``."""

    t_s: float
    kind: EventKind
    vehicle: str | None
    text: str

    def __post_init__(self) -> None:
        if self.kind not in EVENT_KINDS:
            raise ValueError(f"event kind {self.kind!r}; allowed: {', '.join(sorted(EVENT_KINDS))}")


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
    # Linear world: per aircraft the ZOH segments flown, rows (t0_s, t1_s, x, y, vx, vy, ax, ay, active),
    # from which the exact continuous-time separation follows (harness/analysis/separation.py).
    segments: dict[str, np.ndarray] = field(default_factory=dict)
    info: dict[str, Any] = field(default_factory=dict)
    wall_time_s: float = float("nan")  # a measurement: reported under timing only


@dataclass
class RunResult:
    scenario: Any  # harness.scenario.model.Scenario
    worlds: dict[str, WorldResult]
    report: dict[str, Any] = field(default_factory=dict)
    run_dir: str | None = None
    # The same worlds flown by a reference variant of the planner (for 'arrival': coordination off).
    baselines: dict[str, WorldResult] = field(default_factory=dict)
