"""Convenience entry to the linear twin for tools and tests that fly a planner without a scenario file.

``run_linear_world`` builds a :class:`harness.worlds.linear_world.LinearWorld` and flies it through the one
loop (harness/sim/loop.py): there is no second loop here.
"""
from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np

from harness.analysis.separation import exact_min_separation, min_separation_exact  # noqa: F401 (re-exported)
from harness.sim.loop import Timeline, run_world
from harness.sim.results import WorldResult
from harness.worlds.linear_world import LinearWorld
from planners.contract import PlannerSetup


def run_linear_world(setup: PlannerSetup, planner, x0: Mapping[str, np.ndarray], goals: Mapping[str, np.ndarray], *,
                     altitudes_m: Mapping[str, float], goal_changes: Mapping[str, list] | None = None,
                     disturbance: str = "random", fraction: float = 1.0, rng: np.random.Generator | None = None,
                     duration_s: float, truth_hz: float = 10.0, progress: Callable[[float], None] | None = None,
                     membership: Mapping[str, tuple[float, float | None]] | None = None,
                     tick_hz: float | None = None) -> WorldResult:
    """Fly ``planner`` (constructed with ``setup``) in the linear world.

    x0: (x, y, vx, vy) per vehicle (m, m/s); goals: (2,) per vehicle (m); altitudes_m: z of each track (m);
    goal_changes: vehicle -> [(t_s, goal (2,))]; membership: vehicle -> (join_s, drop_out_s or None);
    disturbance: 'random' | 'worst_case' | 'none' with per-axis bound fraction * F_w (m/s^2).
    tick_hz: the tick clock; default the smallest multiple of truth_hz on which T_s is whole.
    """
    names = list(setup.vehicles)
    for v in names:
        for what, d in (("x0", x0), ("goals", goals), ("altitudes_m", altitudes_m)):
            if v not in d:
                raise ValueError(f"run_linear_world: {what} has no entry for vehicle {v!r}")
        if np.asarray(x0[v]).shape != (4,):
            raise ValueError(f"run_linear_world: x0[{v!r}] must have shape (4,) = (x, y, vx, vy)")
    if not (truth_hz > 0 and duration_s > 0):
        raise ValueError("truth_hz and duration_s must be > 0")
    if tick_hz is None:
        tick_hz = float(truth_hz)
        while abs(setup.T_s * tick_hz - round(setup.T_s * tick_hz)) > 1e-6 and tick_hz < 1e6:
            tick_hz += truth_hz
    plan_ticks = int(round(setup.T_s * tick_hz))
    truth_ticks = int(round(tick_hz / truth_hz))
    world = LinearWorld({v: np.asarray(x0[v], float) for v in names}, altitudes_m, setup.limits, disturbance, fraction,
                        rng if rng is not None else np.random.default_rng(0), tick_hz, truth_ticks)
    tl = Timeline(ids=tuple(names), plan_ticks=plan_ticks, end_tick=int(round(duration_s * tick_hz)),
                  goals={v: np.asarray(goals[v], float) for v in names},
                  goal_changes={v: list(g) for v, g in (goal_changes or {}).items()},
                  membership=dict(membership or {}))
    return run_world(world, planner, tl, progress)
