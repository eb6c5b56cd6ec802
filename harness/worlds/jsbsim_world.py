"""JSBSimWorld: JSBSim 6-DOF aircraft, the inner autopilot and (by default) the MAVLink link.

One integer FDM tick clock. The world steps the FDM from event to event: autopilot ticks (the
autopilot reads the truth state, tracks the plan its aircraft decoded, and its commands are held until
the next autopilot tick; the link's vehicle and ground sides run on the same ticks), truth samples
(every truth tick, whatever the autopilot rate), and the loop's planner ticks. The planner sees the
ground station's decoded telemetry when the link is on, else the truth.
"""
from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from aircraft.state import AircraftState
from harness.sim.results import Track
from harness.worlds.protocol import Measurement, WorldOutput
from planners.contract import Plan, PlannerOutput, PlanSampler, VehicleState

# A decoded state older than this at a planner step counts as stale (GLOBAL_POSITION_INT comes at 5 Hz).
STALE_STATE_S = 1.0

_CHANNELS = ("airspeed_mps", "throttle_norm", "aileron_norm", "elevator_norm", "rudder_norm",
             "bank_cmd_rad", "alpha_rad", "agl_m")


def straight_plan(vid: str, t0: float, pos: np.ndarray, vel: np.ndarray, T_s: float) -> Plan:
    """Constant-velocity plan: what an aircraft flies before its first plan arrives."""
    return Plan(vid, t0, T_s, np.array([pos, pos + vel * T_s]), np.array([vel, vel]), np.zeros((1, 2)))


def gust_north_east(gusts: Sequence[Any], t_s: float) -> tuple[float, float]:
    """The air's velocity (north, east), m/s, of 1-cosine gusts (harness.scenario.model.Gust) at t_s (s):
    each rises as A/2 (1 - cos(pi tau / T)) to A over T and falls back over T again."""
    north = east = 0.0
    for g in gusts:
        tau = t_s - g.onset_s
        if 0.0 <= tau <= 2.0 * g.length_s:
            mag = 0.5 * g.amplitude_mps * (1.0 - math.cos(math.pi * tau / g.length_s))
            to = math.radians(g.from_deg + 180.0)  # it blows from from_deg, towards the opposite
            north += mag * math.cos(to)
            east += mag * math.sin(to)
    return north, east


class _TrackLog:
    """Growing per-aircraft truth log; turned into a Track at the end."""

    def __init__(self) -> None:
        self.rows: list[tuple] = []

    def add(self, t_s: float, s: AircraftState, bank_cmd: float, active: bool) -> None:
        # t_s from the integer tick clock: the FDM's own time accumulates rounding (10.000000000000073)
        self.rows.append((float(active), t_s, *s.pos_enu_m, *s.vel_enu_mps, s.roll_rad, s.pitch_rad, s.yaw_rad,
                          s.airspeed_mps, s.throttle_norm, s.aileron_norm, s.elevator_norm, s.rudder_norm,
                          bank_cmd, s.alpha_rad, s.agl_m))

    def track(self) -> Track:
        full = np.array(self.rows, dtype=float).reshape(-1, 19)
        act, a = full[:, 0] > 0.5, full[:, 1:]
        return Track(t_s=a[:, 0], pos_m=a[:, 1:4], vel_mps=a[:, 4:7], active=act, att_rad=a[:, 7:10],
                     channels={n: a[:, 10 + i] for i, n in enumerate(_CHANNELS)})


class JSBSimWorld:
    """aircraft: id -> JSBSimAircraft (built, trimmed); autopilots: id -> Autopilot; altitude_z_m: ENU z of
    each aircraft's assigned altitude (m); link: a MavLinkNetwork or None; tick_hz: the FDM rate;
    autopilot_ticks, truth_ticks: ticks per autopilot period and per truth sample; T_s: planner step (s);
    wind_mps: the steady wind (east, north), m/s, reported with the result; gusts: id -> its discrete
    gusts (harness.scenario.model.Gust), flown at the autopilot rate."""

    name = "jsbsim"

    def __init__(self, aircraft: Mapping[str, Any], autopilots: Mapping[str, Any], altitude_z_m: Mapping[str, float],
                 link, tick_hz: float, autopilot_ticks: int, truth_ticks: int, T_s: float,
                 wind_mps: tuple[float, float] = (0.0, 0.0), gusts: Mapping[str, Sequence[Any]] | None = None) -> None:
        self.ids = tuple(aircraft)
        self._gusts = {v: tuple(g) for v, g in (gusts or {}).items() if g}
        self.tick_hz = float(tick_hz)
        self._ac = dict(aircraft)
        self._ap = dict(autopilots)
        self._z = dict(altitude_z_m)
        self._link = link
        self._n_ap, self._n_truth = int(autopilot_ticks), int(truth_ticks)
        self._alive = list(self.ids)
        self._logs = {v: _TrackLog() for v in self.ids}
        self._bank_cmd = {v: 0.0 for v in self.ids}
        self._states: dict[str, AircraftState] = {}
        self._own: dict[str, Plan] = {}
        self._samplers: dict[str, PlanSampler] = {}  # the plan each autopilot flies, sampled
        for v in self.ids:
            s0 = self._ac[v].state()
            self._own[v] = straight_plan(v, 0.0, s0.pos_enu_m[:2], s0.vel_enu_mps[:2], T_s)
        self._wind = (float(wind_mps[0]), float(wind_mps[1]))
        self._n = 0
        self._pre_done = False
        self._new_div: dict[str, str] = {}

    # ---- time -----------------------------------------------------------------------------------
    def _pre_tick(self, m: int, active: frozenset) -> None:
        """Everything at the start of tick m: read states, detect divergence, sample truth, run the link."""
        t = m / self.tick_hz
        states, acs = self._states, self._ac
        for v in list(self._alive):  # a copy: a diverged aircraft leaves it
            ac = acs[v]
            states[v] = ac.state()
            why = ac.divergence()
            if why:
                self._new_div[v] = f"{why} at t={t:.1f}s"
                self._alive.remove(v)
        if m % self._n_truth == 0:
            for v in self._alive:
                self._logs[v].add(t, self._states[v], self._bank_cmd[v], v in active)
        if self._link is not None and m % self._n_ap == 0:
            for v in self._alive:
                self._link.vehicle_tick(t, v, self._states[v])
            self._link.advance(t)

    def _autopilot(self, m: int) -> None:
        t = m / self.tick_hz
        if self._gusts:
            self._apply_gusts(t)
        link = self._link
        samplers = self._samplers
        for v in self._alive:
            plan = (link.vehicle_plan(v) if link is not None else None) or self._own[v]
            sp = samplers.get(v)
            if sp is None or sp.plan is not plan:
                sp = samplers[v] = plan.sampler()
            px, py, vx, vy, _, _ = sp.reference_xy(t)
            ap = self._ap[v]
            # the plan's acceleration one airframe lag ahead: the flown acceleration switches with the plan
            ax, ay = sp.accel_xy(t + ap.preview_s)
            self._ac[v].apply(ap.step_floats(self._states[v], px, py, self._z[v], vx, vy, 0.0, ax, ay))
            self._bank_cmd[v] = ap.bank_cmd_rad

    def _apply_gusts(self, t: float) -> None:
        """Each gusted aircraft's 1-cosine gusts at t (s), held over the autopilot period."""
        for v, gs in self._gusts.items():
            if v in self._alive:
                self._ac[v].set_gust_ned(*gust_north_east(gs, t), 0.0)

    def advance_to(self, n: int, active: Sequence[str]) -> None:
        act = frozenset(active)
        while True:
            m = self._n
            if not self._pre_done:
                self._pre_tick(m, act)
                self._pre_done = True
            if m >= n:
                return
            if m % self._n_ap == 0:
                self._autopilot(m)
            nxt = min((m // self._n_ap + 1) * self._n_ap, (m // self._n_truth + 1) * self._n_truth, n)
            for v in self._alive:
                self._ac[v].advance(nxt - m)
            self._n = nxt
            self._pre_done = False

    # ---- the planner's view -------------------------------------------------------------------------
    def diverged(self) -> dict[str, str]:
        out, self._new_div = self._new_div, {}
        return out

    def truth(self) -> dict[str, np.ndarray]:
        return {v: np.r_[self._states[v].pos_enu_m[:2], self._states[v].vel_enu_mps[:2]] for v in self._alive}

    def measure(self, t_s: float, active: Sequence[str]) -> Measurement:
        link = self._link
        if link is None:
            states = {v: VehicleState(self._states[v].pos_enu_m[:2].copy(), self._states[v].vel_enu_mps[:2].copy(), t_s)
                      for v in active}
            return Measurement(states=states, plans=dict(self._own))
        heard = link.ground_states(t_s)
        states = {v: heard[v] for v in active if v in heard}
        heard_plans = link.heard_plans()
        plans = {v: heard_plans.get(v, self._own[v]) for v in self.ids}
        # A plan older than the newest one sent means the planner works on its predicted continuation.
        predicted = tuple(v for v in active if plans[v].t0_s < self._own[v].t0_s - 1e-9)
        fix_t = link.ground_fix_times()
        stale = tuple(v for v in active if v in fix_t and t_s - fix_t[v] > STALE_STATE_S)
        link.note_planner_inputs(t_s, predicted, stale)
        return Measurement(states=states, plans=plans, stale=stale, predicted=predicted,
                           messages=tuple(link.take_coordination()))

    def command(self, t_s: float, out: PlannerOutput, active: Sequence[str]) -> None:
        self._own.update(out.plans)
        if self._link is not None:
            self._link.send_coordination(t_s, dict(out.broadcast))
            self._link.send_plans(t_s, out.plans)
            self._link.advance(t_s)  # a zero-latency link delivers the new plan on this tick

    def remove(self, vid: str) -> None:
        if vid in self._alive:
            self._alive.remove(vid)

    def finish(self) -> WorldOutput:
        link_stats = None
        if self._link is not None:
            self._link.close()  # first: in-flight and tlog counts are final only after close
            link_stats = self._link.stats()
        tracks = {v: self._logs[v].track() for v in self.ids if self._logs[v].rows}
        return WorldOutput(tracks=tracks, link=link_stats, info={"wind_mps": list(self._wind)})


def build_jsbsim_world(scn, profiles: Mapping[str, Any], turbulence_seeds: Sequence[int], link_rng: np.random.Generator,
                       run_dir: Path | None, mirror: str | None, realtime: bool) -> JSBSimWorld:
    """Construct (trim) every aircraft, its autopilot and the link of a scenario."""
    from aircraft.autopilot import Autopilot
    from aircraft.settle import settled_aircraft

    sim = scn.simulation
    fdm_hz = sim.fdm_hz
    n_ap = int(round(fdm_hz / sim.autopilot_hz))
    n_truth = int(round(fdm_hz / sim.truth_hz))
    wind_ned = (sim.wind.north_mps, sim.wind.east_mps, sim.wind.down_mps)
    aircraft, autopilots = {}, {}
    for i, a in enumerate(scn.aircraft):
        prof = profiles[a.id]
        autopilots[a.id] = Autopilot(prof, n_ap / fdm_hz, wind_ned_mps=wind_ned)  # the steady wind is known
        # with settle_s > 0 the aircraft flies a lead-in on this autopilot and arrives at its start at t = 0
        aircraft[a.id] = settled_aircraft(
            prof, autopilots[a.id], settle_s=sim.settle_s, autopilot_ticks=n_ap,
            origin_lat_deg=scn.origin.lat_deg, origin_lon_deg=scn.origin.lon_deg, ground_alt_m=scn.origin.alt_m,
            start_enu_m=(a.start.x_m, a.start.y_m), alt_msl_m=a.altitude_m, heading_deg=a.heading_deg,
            speed_mps=float(a.speed_mps if a.speed_mps is not None else prof.cruise_mps), fdm_hz=fdm_hz,
            seed=turbulence_seeds[i], wind_ned_mps=wind_ned, turbulence_severity=sim.turbulence.severity,
            turbulence_windspeed_20ft_mps=sim.turbulence.windspeed_20ft_mps,
        )
    link = None
    if scn.link.enabled:
        from harness.link import MavLinkNetwork
        from harness.link.gcs_params import Airframe

        tlog = (run_dir / "link.tlog") if (run_dir is not None and scn.outputs.tlog) else None
        mirror = mirror or scn.link.mirror
        # With a mirror (--mavlink, link.mirror or link.watcher.ports), what a watching ground station
        # sends reaches the aircraft's watcher ports (their answers never change the flight); the airframes
        # fill their parameter sets and missions.
        airframes = {a.id: Airframe(profiles[a.id], autopilots[a.id].gains, a.altitude_m) for a in scn.aircraft}
        link = MavLinkNetwork(scn.link, scn.ordered_ids(), scn.origin, link_rng, tlog, mirror=mirror,
                              realtime=realtime or scn.link.realtime, route_watcher=True,
                              airframes=airframes)
    altitude = {a.id: a.altitude_m - scn.origin.alt_m for a in scn.aircraft}
    gusts: dict[str, list] = {}
    for g in sim.turbulence.gusts:
        gusts.setdefault(g.aircraft, []).append(g)
    return JSBSimWorld(aircraft, autopilots, altitude, link, fdm_hz, n_ap, n_truth, scn.planner.T_s,
                       wind_mps=(sim.wind.east_mps, sim.wind.north_mps), gusts=gusts)
