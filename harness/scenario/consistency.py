"""Physics and consistency of a scenario against its airframes, checked before anything flies.

The schema bounds each number alone; these checks relate them: two aircraft that start inside each other's
separation box, a goal the aircraft starts on, events after the run's end, a planner step longer than the
run, altitudes under the ground or over the type's ceiling, a steady wind the airframe cannot fly against,
telemetry the planner needs turned off. Each is a one-line message naming the key path and what would be
allowed; :func:`consistency_problems` returns them all, the caller raises the first.

Units: m, s, m/s; horizontal distances in the planner's metric (inf-norm), as separation is judged.
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from itertools import combinations
from typing import Any

from harness.scenario.model import Scenario

# Lowest start height above the ground (origin.alt_m, the terrain under the scenario) that is still flight (m)
MIN_START_AGL_M = 50.0


def consistency_problems(scn: Scenario, profiles: Mapping[str, Any]) -> list[str]:
    """Every inconsistency found, each '<key path>: <what is wrong>; <what is allowed>'."""
    return [*_times(scn), *_starts_apart(scn), *_goals(scn), *_heights(scn, profiles), *_wind(scn, profiles),
            *_telemetry(scn)]


def _times(scn: Scenario) -> list[str]:
    end = scn.simulation.duration_s
    out = []
    if scn.planner.T_s >= end:
        out.append(f"planner.T_s={scn.planner.T_s:g}: not shorter than simulation.duration_s={end:g}; the planner "
                   "would never step")
    for i, a in enumerate(scn.aircraft):
        if a.join_s >= end:
            out.append(f"aircraft.{i}.join_s={a.join_s:g}: at or after simulation.duration_s={end:g}")
        if a.drop_out_s is not None and a.drop_out_s > end:
            out.append(f"aircraft.{i}.drop_out_s={a.drop_out_s:g}: after simulation.duration_s={end:g}")
        for j, g in enumerate(a.goal_changes):
            if g.t_s >= end:
                out.append(f"aircraft.{i}.goal_changes.{j}.t_s={g.t_s:g}: at or after simulation.duration_s={end:g}")
    return out


def _starts_apart(scn: Scenario) -> list[str]:
    """Aircraft in the problem from t = 0 must start separated: horizontally L apart or vertically H."""
    L, H = scn.planner.separation_L_m, scn.analysis.vertical_separation_m
    out = []
    first = [(i, a) for i, a in enumerate(scn.aircraft) if a.join_s == 0.0]
    for (i, a), (_, b) in combinations(first, 2):
        d = max(abs(a.start.x_m - b.start.x_m), abs(a.start.y_m - b.start.y_m))
        dz = abs(a.altitude_m - b.altitude_m)
        if d < L and dz < H:
            out.append(f"aircraft.{i}.start: {d:.0f} m from {b.id} (inf-norm) and {dz:.0f} m apart in height; "
                       f"separation (planner.separation_L_m={L:g} or analysis.vertical_separation_m={H:g}) is "
                       "lost before the first step: start them at least L apart")
    return out


def _goals(scn: Scenario) -> list[str]:
    G = scn.planner.goal_tolerance_m
    out = []
    for i, a in enumerate(scn.aircraft):
        if a.goal is None:
            continue
        d = max(abs(a.goal.x_m - a.start.x_m), abs(a.goal.y_m - a.start.y_m))
        if d <= G:
            out.append(f"aircraft.{i}.goal: {d:.0f} m from its start, within planner.goal_tolerance_m={G:g}: it "
                       "would arrive at t = 0")
    return out


def _heights(scn: Scenario, profiles: Mapping[str, Any]) -> list[str]:
    ground = scn.origin.alt_m
    out = []
    for i, a in enumerate(scn.aircraft):
        p = profiles[a.id]
        if a.altitude_m - ground < MIN_START_AGL_M:
            out.append(f"aircraft.{i}.altitude_m={a.altitude_m:g}: {a.altitude_m - ground:.0f} m above the ground "
                       f"(origin.alt_m={ground:g}); at least {MIN_START_AGL_M:g} m")
        if a.altitude_m > p.service_ceiling_m:
            out.append(f"aircraft.{i}.altitude_m={a.altitude_m:g}: above the {p.name}'s service ceiling "
                       f"({p.service_ceiling_m:g} m MSL)")
    return out


def _wind(scn: Scenario, profiles: Mapping[str, Any]) -> list[str]:
    w = scn.simulation.wind
    speed = math.hypot(w.north_mps, w.east_mps)
    slowest = min(((profiles[a.id].v_min_mps, profiles[a.id].name) for a in scn.aircraft), default=None)
    if slowest is None or speed < slowest[0]:
        return []
    return [f"simulation.wind: {speed:.1f} m/s steady wind, not below the {slowest[1]}'s slowest planned speed "
            f"({slowest[0]:g} m/s): it could not make way against it"]


def _telemetry(scn: Scenario) -> list[str]:
    if scn.link.enabled and scn.link.rates.global_position_int_hz <= 0:
        return ["link.rates.global_position_int_hz=0: the ground station's states come from GLOBAL_POSITION_INT; "
                "give it a rate > 0 (or link.enabled: false)"]
    return []
