"""The plan an aircraft is flying, as the mission a ground station downloads (mission protocol).

Item 0 is home (ArduPilot's convention: the scenario origin, see :mod:`.gcs_messages`); items 1..N+1
are the plan's samples as MAV_CMD_NAV_WAYPOINT in MAV_FRAME_GLOBAL (latitude and longitude in 1e-7
deg, altitude m MSL), at the aircraft's assigned altitude (the altitude its autopilot holds; the
origin's when it is not known). The item being flown towards is ``current``. The sample times (the
plan's t0 and step) have no field in a mission item: the samples are T_s apart from the plan's start.

A download works on the mission as it was when the list was requested, so a plan that changes during
a download does not mix two plans; the next MISSION_CURRENT announces the new one.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pymap3d

from harness.link import mavlink_dialect as mav2
from planners.contract import Plan


@dataclass(frozen=True)
class MissionItem:
    """One mission item's fields (MISSION_ITEM_INT): lat, lon in 1e-7 deg, alt_m MSL."""

    seq: int
    lat_e7: int
    lon_e7: int
    alt_m: float
    current: bool


def plan_items(plan: Plan | None, origin: tuple[float, float, float], alt_msl_m: float | None,
               current_seq: int) -> list[MissionItem]:
    """Home, then the plan's samples (none before the first plan)."""
    lat0, lon0, h0 = origin
    items = [MissionItem(0, int(round(lat0 * 1e7)), int(round(lon0 * 1e7)), float(h0), current_seq == 0)]
    if plan is None:
        return items
    alt = h0 if alt_msl_m is None else float(alt_msl_m)
    pos = np.asarray(plan.positions_m, dtype=float)
    lat, lon, _ = pymap3d.enu2geodetic(pos[:, 0], pos[:, 1], np.full(len(pos), alt - h0), lat0, lon0, h0)
    for k, (la, lo) in enumerate(zip(np.atleast_1d(lat).tolist(), np.atleast_1d(lon).tolist())):
        items.append(MissionItem(k + 1, int(round(la * 1e7)), int(round(lo * 1e7)), alt, current_seq == k + 1))
    return items


def item_message(mav: mav2.MAVLink, item: MissionItem, target_system: int, target_component: int,
                 mission_type: int = mav2.MAV_MISSION_TYPE_MISSION) -> mav2.MAVLink_message:
    return mav.mission_item_int_encode(
        target_system, target_component, item.seq, mav2.MAV_FRAME_GLOBAL, mav2.MAV_CMD_NAV_WAYPOINT,
        int(item.current), 1, 0.0, 0.0, 0.0, 0.0, item.lat_e7, item.lon_e7, item.alt_m, mission_type)
