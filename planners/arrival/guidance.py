"""Each vehicle's path upkeep: the shortest flyable route to its goal, a lengthened one when it would
arrive early even at v_min (or a shorter one when a lengthened path became too long), and the time model
along the path it flies.

Units: m, s, m/s, m/s^2; frame ENU (x east, y north). Pure: numpy only.
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from planners.arrival.agent import Agent, Envelope
from planners.arrival.lengthening import lengthen
from planners.arrival.path import EPS, Path, turns_long_way
from planners.arrival.routes import build_path, route_around
from planners.arrival.speed_profile import AlongProfile, TimeModel, ramp_distance, travel_time


@dataclass(frozen=True)
class Guidance:
    """Path decisions for every vehicle, from its own envelope and the shared geometry (threats).

    env: each vehicle's Envelope. threats: circles (centre (2,) m, radius m). threat_margin_m: extra
    clearance (m). goal_tolerance_m: G, the goal circle's radius (m). T_s: planner step (s). horizon:
    plan steps. dt_s: plan sample spacing (s). lengthening: 'auto' | 'loiter' | 'sturn' | 'none'.
    preferred_speed_mps: the speed a lengthened path is sized for (None: mid-band)."""

    env: Mapping[str, Envelope]
    threats: tuple[tuple[np.ndarray, float], ...]
    threat_margin_m: float
    goal_tolerance_m: float
    T_s: float
    horizon: int
    dt_s: float
    lengthening: str
    preferred_speed_mps: float | None

    @property
    def r_flyable(self) -> float:
        """The tightest radius every vehicle can fly at the slowest speed of its band (m)."""
        return max(e.band[0] ** 2 / e.a_geom for e in self.env.values())

    def circles(self) -> list[tuple[np.ndarray, float]]:
        """Threats inflated by the margin, and at least to the tightest radius the airframes can fly (at
        the slowest speed of the band, all vehicles): a detour hugging the circle is then flyable,
        slowing for it where needed (AlongProfile)."""
        m = self.threat_margin_m
        r_fly = self.r_flyable
        return [(c, max(r + m, r_fly)) for c, r in self.threats]

    def pref_speed(self, vid: str) -> float:
        lo, hi = self.env[vid].band
        if self.preferred_speed_mps is not None:
            return float(min(max(float(self.preferred_speed_mps), lo), hi))
        return 0.5 * (lo + hi)

    def remaining(self, ag: Agent) -> float:
        """Remaining path length to the goal's tolerance circle (m)."""
        assert ag.path is not None
        return max(ag.path.length_m - ag.s_m - self.goal_tolerance_m, 0.0)

    def time_model(self, ag: Agent, D: float, v_now: float) -> TimeModel:
        """The time model over the remaining D (m) from the current speed v_now (m/s), along a profile
        that reaches past the goal circle by the plan's horizon (the plan may run beyond arrival)."""
        assert ag.path is not None
        e = self.env[ag.vid]
        vmin, vmax = e.band
        a_up, a_dn = e.accel
        extend = (max(self.horizon, 2) + 1) * self.dt_s * vmax + self.goal_tolerance_m
        prof = AlongProfile.build(ag.path, ag.s_m, D, extend, v_now, a_up, a_dn, e.a_geom * 1.04, vmin)
        return TimeModel(prof, vmin, vmax)

    def route_R(self, vid: str, speed: float) -> float:
        """Turn radius for routes planned now (m): flyable up to 10 % above the current speed (clipped
        to the band), never more than the radius at v_max."""
        e = self.env[vid]
        vmin, vmax = e.band
        return min((1.1 * min(max(speed, vmin), vmax)) ** 2 / e.a_geom, e.turn_R)

    def route(self, ag: Agent, pos: np.ndarray, vel: np.ndarray) -> Path:
        """The shortest flyable route from the vehicle's pose to its goal. The turn radius is the
        comfortable one (route_R) unless the goal lies inside that turn circle: then a fixed-wing
        would have to go the long way round (a loop of several km, which moves the whole team's agreed
        time), so the tightest radius flyable at the current speed (the full lateral limit) is tried
        first."""
        assert ag.goal is not None
        sp = float(np.linalg.norm(vel))
        u = vel / sp if sp > 1e-3 else (ag.goal - pos) / max(float(np.linalg.norm(ag.goal - pos)), EPS)
        e = self.env[ag.vid]
        R = self.route_R(ag.vid, sp)
        circles = self.circles()
        first = route_around(pos, ag.goal, circles)[1]
        if turns_long_way(pos, u, R, first):
            v = min(max(sp, e.band[0]), e.band[1])
            for R_try in (v * v / e.a_geom, v * v / e.a_lat):
                if not turns_long_way(pos, u, R_try, first):
                    R = R_try
                    break
        return build_path(pos, u, ag.goal, R, circles)

    @staticmethod
    def set_path(ag: Agent, path: Path, t: float) -> None:
        """Make ``path`` the agent's path from now (t, s): flown from its start."""
        ag.path = path
        ag.stuck = False
        ag.s_m = 0.0
        ag.last_replan_s = t

    def new_path(self, ag: Agent, pos: np.ndarray, vel: np.ndarray, t: float) -> None:
        """Re-plan the shortest route (becomes the agent's path)."""
        self.set_path(ag, self.route(ag, pos, vel), t)

    def lengthened_path(self, ag: Agent, pos: np.ndarray, vel: np.ndarray, T: float, v_now: float, t: float,
                        want: str) -> None:
        """Re-plan with a path long enough to be flown in T (s) at the highest speed from the preferred
        one down to v_min for which the loiter/S-turn geometry exists; turns sized for that speed
        (R = v^2 / a_geom), since the vehicle flies them at it. want: 'longer' (too early) or
        'shorter' (a lengthened path became too long): the new path replaces the current one only if
        it moves the remaining length that way, so a re-plan can never make things worse."""
        assert ag.goal is not None
        e = self.env[ag.vid]
        G = self.goal_tolerance_m
        D_now = self.remaining(ag)
        base = self.route(ag, pos, vel)
        vmin, _ = e.band
        a_up, a_dn = e.accel
        D0 = max(base.length_m - G, 0.0)
        sp = float(np.linalg.norm(vel))
        u = vel / max(sp, EPS)
        mode = self.lengthening
        v_pref = self.pref_speed(ag.vid)
        circles = self.circles()
        chosen: Path | None = None
        # A first turn sized for the current speed with the same 20 % margin as every other turn: at
        # the full lateral limit the autopilot has nothing left to catch up with, and a 6-DOF f16
        # that rolls out of one turn into the other falls behind it for good. Only when nothing fits
        # so is the full limit tried.
        for a_first in (e.a_geom, e.a_lat):
            for v, phi_max in [(v, 2.0) for v in np.linspace(v_pref, vmin, 6)] + [(vmin, 3.0)]:
                extra = ramp_distance(v_now, float(v), T, a_up, a_dn) - D0
                if extra <= 1.0:
                    chosen = base  # the plain route at this speed is already long enough
                    break
                R_v = float(v) ** 2 / e.a_geom  # the profile keeps the vehicle at v in these turns
                # Until it has slowed to v (at the along-track limit, plus two steps of autopilot
                # lag) the vehicle flies faster than R_v allows: no weave before that.
                s_free = max(v_now * v_now - float(v) ** 2, 0.0) / (2 * a_dn) + 2 * v_now * self.T_s
                chosen = lengthen(base, pos, u, ag.goal, extra, R_v, mode, phi_max, circles,
                                  R_start=v_now * v_now / a_first, s_free_m=s_free)
                if chosen is not None:
                    break
            if chosen is not None:
                break
        if chosen is None:
            # Nothing fits: one orbit at v_min's radius if that leaves a smaller timing error than
            # flying on early at v_min (late makes the team's value wait for this vehicle).
            # The orbit starts now, so it is no tighter than the current speed allows.
            R_v = max(vmin**2, v_now * v_now) / e.a_geom
            early_by = T - travel_time(D0, v_now, vmin, a_up, a_dn)
            if mode in ("auto", "loiter") and early_by > 0.5 * 2 * math.pi * R_v / vmin:
                chosen = lengthen(base, pos, u, ag.goal, 2 * math.pi * R_v, R_v, "loiter", circles=circles)
        if chosen is None:
            return
        D_new = max(chosen.length_m - G, 0.0)
        # A new route can be a loop (the goal inside the turn circle from here): longer, but too long
        # to fly in T even at v_max, so it would make the vehicle, and then the team, late.
        reachable = D_new <= ramp_distance(v_now, e.band[1], T, a_up, a_dn)
        if (want == "longer" and D_now + 1.0 < D_new and reachable) or (want == "shorter" and D_new < D_now - 1.0):
            self.set_path(ag, chosen, t)
