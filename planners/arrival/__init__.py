"""Simultaneous arrival by consensus: the 'arrival' planner.

Each vehicle i flies a planned path to its goal. Its coordination variable is its arrival time: the
vehicle's own ETA (remaining path length / speed) seeds it, and the vehicles agree on it by projected
consensus over a directed, possibly time-varying graph with delays (planners/arrival/consensus.py: time-stamped
values, so a delay does not bias the agreed time, and projection onto the times each vehicle can meet).
Each vehicle then commands the cruise speed that makes its remaining path take the agreed time, inside
[v_min, v_max] and reached through the along-track acceleration limits; when even v_min would be early
it lengthens its path (a loiter orbit when the extra length is at least one orbit, an S-turn or dogleg
otherwise) so that it flies at a preferred speed with margin both ways: a vehicle at its speed limit has
nothing left to absorb the next disturbance or change of the agreed time. Vehicles join and drop out as
``PlannerInput.active`` changes; the rest keep their values and re-agree through the repaired graph;
there is no central node. Each vehicle plans from the speed its current plan gives for now while its
measured speed is within ``plan_speed_tol_mps`` of it: a report is as old as its fix, and re-planning
every step from a speed 0.2-0.4 s old would restart every ramp from it and slow the aircraft less than
planned. With report noise set, each vehicle's state comes from a decentralized
information filter (planners/arrival/info_filter.py) fusing its own noisy report with its in-neighbours' reports
of it. Threat circles force a detour (visibility graph around circumscribed polygons, corners filleted
to the turn radius).

Arrival is reaching the goal's tolerance circle (``goal_tolerance_m``): the ETA is to that circle, so
the agreed time is the time the harness sees the vehicle arrive.

Modules, one concern each:

* :mod:`.path`: the Path polyline and the turn arcs; :mod:`.routes`: shortest routes around threats,
  fillets; :mod:`.lengthening`: loiter, S-turns, dogleg.
* :mod:`.profile`: ramps, travel time, the along-path speed profile and the time model built on it;
  :mod:`.tracking`: the plan as a ZOH double integrator onto that profile.
* :mod:`.options`: the typed options (:class:`ArrivalOptions`).
* :mod:`.agent`: one vehicle's state and envelope; :mod:`.guidance`: its path upkeep;
  :mod:`.estimation`: the information filter in the loop; :mod:`.planner`: :class:`ArrivalPlanner`.

Units: m, s, m/s, m/s^2; frame ENU (x east, y north). Pure: numpy and pydantic only.
"""
from __future__ import annotations

from planners.arrival.arrival_options import ArrivalOptions, Threat, TopologyChange, parse_options
from planners.arrival.arrival_planner import ArrivalPlanner, effective_exchange
from planners.arrival.lengthening import dogleg, lengthen, weave
from planners.arrival.path import Path, turn_to, turns_long_way
from planners.arrival.routes import build_path, fillet, route_around
from planners.arrival.speed_profile import AlongProfile, TimeModel, ramp_distance, travel_time
from planners.arrival.tracking import zoh_track

__all__ = [
    "AlongProfile",
    "ArrivalOptions",
    "ArrivalPlanner",
    "Path",
    "Threat",
    "TimeModel",
    "TopologyChange",
    "build_path",
    "dogleg",
    "effective_exchange",
    "fillet",
    "lengthen",
    "parse_options",
    "ramp_distance",
    "route_around",
    "travel_time",
    "turn_to",
    "turns_long_way",
    "weave",
    "zoh_track",
]
