"""The first planning problem, checked before anything flies: the recursive guarantee begins only when it
is feasible.

:func:`check_start` builds the planner as the linear twin does (harness/sim/run_worlds.py: the same setup
and seed), gives it the twin's first input (the scenario's start states at t = 0, every aircraft whose
join time is 0), and reads its first output: a sub-problem with no feasible plan means there is no
feasible start. The planner's own diagnosis (PlannerOutput.info['start']: which vehicles, which constraint
binds, what would make it feasible; planners/dmpc/start_diagnosis.py) is the message. Only planners that
claim separation are checked (their guarantee is what needs a start). The check is deterministic, like
the run: the same scenario gives the same answer.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from harness.scenario.model import Scenario
from harness.sim.run_worlds import (
    derive_seeds,
    heading_velocity,
    initial_speed,
    load_profiles,
    planner_setup,
    timeline,
    vehicle_limits,
)
from planners.contract import PlannerInput, VehicleState, capabilities_of, resolve_planner


@dataclass(frozen=True)
class StartCheck:
    """feasible: the first problem has a robust feasible plan for every vehicle. vehicles: those without
    one. message: one paragraph (empty when feasible). info: the planner's diagnosis, if it gave one."""

    feasible: bool
    vehicles: tuple[str, ...] = ()
    message: str = ""
    info: dict | None = None


def first_input(scn: Scenario, profiles: dict) -> PlannerInput:
    """The linear twin's first planner input: start states, goals (with any change due at t = 0), routes."""
    tl = timeline(scn)
    goals = {v: np.asarray(g, float) for v, g in tl.goals.items()}
    for v, changes in tl.goal_changes.items():
        for t, g in changes:
            if t <= 1e-9:
                goals[v] = np.asarray(g, float)
    active = tuple(v for v in tl.ids if tl.membership.get(v, (0.0, None))[0] <= 1e-9)
    states = {}
    for a in scn.aircraft:
        if a.id in active:
            v = heading_velocity(a.heading_deg, initial_speed(a, profiles[a.id]))
            states[a.id] = VehicleState(np.array([a.start.x_m, a.start.y_m], float), v, 0.0)
    return PlannerInput(t_s=0.0, step=0, states=states, goals=goals, plans={}, active=active, routes=tl.routes)


def _planner_class(scn: Scenario, trusted: tuple[str, ...]):
    own = getattr(scn.planner, "planner_class", None)  # a scenario that resolves its planner itself
    return own() if callable(own) else resolve_planner(scn.planner.name, trusted or None)


def check_start(scn: Scenario, trusted: tuple[str, ...] = ()) -> StartCheck:
    """Whether the scenario's first planning problem (as the linear twin poses it) has a feasible start."""
    cls = _planner_class(scn, trusted)
    if not capabilities_of(cls).claims_separation:
        return StartCheck(True)
    profiles = load_profiles(scn)
    setup = planner_setup(scn, vehicle_limits(profiles), derive_seeds(scn.seed, len(scn.aircraft)).planner)
    inp = first_input(scn, profiles)
    if not inp.active:
        return StartCheck(True)
    out = cls(setup).step(inp)
    stuck = tuple(dict.fromkeys(s.vehicle for s in out.stats if s.infeasible))
    if not stuck:
        return StartCheck(True)
    info = out.info.get("start") if isinstance(out.info, dict) else None
    why = info.get("message") if isinstance(info, dict) else None
    msg = f"no feasible start at t = 0 for {', '.join(stuck)}: " + (why or "the planner gave no reason.")
    return StartCheck(False, stuck, msg, info)
