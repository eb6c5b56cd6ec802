"""What one vehicle's agent keeps, and the flight envelope it plans with.

The planner object runs every vehicle's agent, but an :class:`Agent` is read only by its own vehicle:
agents share nothing except the consensus messages.

Units: m, s, m/s, m/s^2.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planners.arrival.arrival_options import ArrivalOptions
from planners.arrival.consensus import ConsensusAgent
from planners.arrival.info_filter import InformationFilter
from planners.arrival.path import Path
from planners.contract import VehicleLimits

# Turns are sized for this fraction of the lateral limit: the rest is authority to correct tracking errors.
TURN_FRACTION = 0.8


@dataclass
class Agent:
    """Everything one vehicle keeps (nothing here is read by another vehicle's agent).

    path, s_m: the path it flies and its arc length along it (m). baseline_speed_mps: the speed it
    keeps with coordination off (its initial speed in the band). last_replan_s: when the path last
    changed (s). last_try_s: the last lengthening attempt that found no better path (s). stuck: that
    attempt wanted a longer path, so v_min bounds this vehicle's time until a new path. filt, own_filt:
    the information filter fusing every report on it, and one with its own reports only (for the
    diagnostics). prev_pos: where it was at the last step (m), to catch a pass through the goal circle
    between steps."""

    vid: str
    consensus: ConsensusAgent
    path: Path | None = None
    s_m: float = 0.0
    goal: np.ndarray | None = None
    baseline_speed_mps: float | None = None
    last_replan_s: float = -1e9
    last_try_s: float = -1e9
    stuck: bool = False
    filt: InformationFilter | None = None
    own_filt: InformationFilter | None = None
    joined_s: float = 0.0
    prev_pos: np.ndarray | None = None


@dataclass(frozen=True)
class Envelope:
    """One vehicle's planning envelope. band: speed band (v_min, v_max) (m/s). accel: along-track
    (a_up, a_dn), both > 0 (m/s^2). a_lat: lateral limit (m/s^2); a_geom: the part turns are sized for
    (m/s^2). turn_R: radius of routes (initial turn, threat detours), flyable at any speed in the band (m)."""

    band: tuple[float, float]
    accel: tuple[float, float]
    a_lat: float
    a_geom: float
    turn_R: float

    @classmethod
    def of(cls, vid: str, lim: VehicleLimits, o: ArrivalOptions) -> Envelope:
        """The vehicle's limits narrowed by the options; raises ValueError on an empty speed band."""
        lo = max(lim.v_min_mps, float(o.speed_min_mps)) if o.speed_min_mps is not None else lim.v_min_mps
        hi = min(lim.v_max_mps, float(o.speed_max_mps)) if o.speed_max_mps is not None else lim.v_max_mps
        if not (0 < hi and lo < hi):
            raise ValueError(f"arrival planner: vehicle {vid}: empty speed band [{lo:g}, {hi:g}] m/s")
        a_dn = -float(o.accel_min_mps2) if o.accel_min_mps2 is not None else lim.f_max_mps2
        a_up = float(o.accel_max_mps2) if o.accel_max_mps2 is not None else lim.f_max_mps2
        if a_up <= 0 or a_dn <= 0:
            raise ValueError(f"arrival planner: vehicle {vid}: need accel_min_mps2 < 0 < accel_max_mps2")
        a_lat = float(o.lateral_accel_mps2) if o.lateral_accel_mps2 is not None else lim.f_max_mps2
        if a_lat <= 0:
            raise ValueError(f"arrival planner: vehicle {vid}: lateral acceleration must be > 0")
        a_geom = TURN_FRACTION * a_lat
        return cls(band=(lo, hi), accel=(a_up, a_dn), a_lat=a_lat, a_geom=a_geom, turn_R=hi * hi / a_geom)
