"""The arrival planner: every vehicle's agent agrees on one arrival time and flies its path to meet it.

Per planner step and vehicle: keep its path (new goal, off the path, or past its end: a new route),
build its time model along the path, run one projected consensus update on the agreed arrival time
(bounded by the earliest time it can make at v_max and, once it can no longer lengthen its path, the
latest at v_min), lengthen or shorten its path when the agreed time needs it, send its value to the
vehicles that listen to it, and return the plan that flies the along-path speed profile at the cruise
speed meeting the agreed time.

Messages travel through the planner's own delay channel (``exchange: internal``; their content is in
``info['messages']``) or over the world's link (``exchange: link``: each agent's value leaves in
``PlannerOutput.broadcast`` and the link's deliveries come back in ``PlannerInput.messages``).

Units: m, s, m/s, m/s^2; frame ENU (x east, y north). Pure: numpy and pydantic only.
"""
from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from planners.arrival.agent import Agent, Envelope
from planners.arrival.arrival_options import ArrivalOptions, edge_map, parse_options
from planners.arrival.consensus import ConsensusAgent, DelayChannel, Message, TimedTopology, parse_topology
from planners.arrival.estimation import ReportNoise
from planners.arrival.guidance import Guidance
from planners.arrival.path import segment_point_dist
from planners.arrival.speed_profile import AlongProfile, TimeModel
from planners.arrival.tracking import zoh_track
from planners.contract import Capabilities, Plan, PlannerInput, PlannerOutput, PlannerSetup, SolveStats


def effective_exchange(exchange: str, link_available: bool) -> str:
    """'link' or 'internal': how the values travel in this world. 'auto' takes the link when there is
    one. 'link' without a link falls back to the delay channel rather than failing: both apply the same
    delay_s, jitter and loss, so a scenario's consensus means the same in a world without a link (the
    linear twin) and can be flown in both."""
    if exchange == "auto":
        return "link" if link_available else "internal"
    if exchange == "link" and not link_available:
        return "internal"
    return exchange


class ArrivalPlanner:
    """Consensus simultaneous-arrival planner (see the package docstring; options in ArrivalOptions)."""

    capabilities = Capabilities(
        claims_separation=False,
        baseline={"coordination": False},
        baseline_label="each aircraft on its own path at its own speed (coordination off)",
        exchanges_messages=True,
        arrival_metrics=True,
    )
    Options = ArrivalOptions

    def __init__(self, setup: PlannerSetup) -> None:
        self.setup = setup
        vehicles = tuple(setup.vehicles)
        o = parse_options(setup.options, vehicles)
        self.opts = o
        missing = [v for v in vehicles if v not in setup.limits]
        if missing:
            raise ValueError(f"arrival planner: no VehicleLimits for {', '.join(missing)}")
        self.coordination = o.coordination
        self.gain = o.gain
        self.exchange = effective_exchange(o.exchange, setup.link_available)
        self.over_link = self.exchange == "link"
        schedule = [(0.0, parse_topology(o.topology, vehicles))]
        for item in o.topology_schedule:
            schedule.append((float(item.t_s), parse_topology(item.topology, vehicles)))
        schedule.sort(key=lambda e: e[0])
        self.topology = TimedTopology(tuple(schedule))
        if isinstance(o.delay_s, Mapping):
            delays, default_delay = edge_map(o.delay_s, vehicles, "delay_s"), 0.0
        else:
            delays, default_delay = {}, float(o.delay_s)
        self.weights = edge_map(o.weights, vehicles, "weights")
        max_delay = max([default_delay, *delays.values()]) + o.delay_jitter_s
        self.timeout_s = o.neighbour_timeout_s if o.neighbour_timeout_s is not None else 5 * setup.T_s + max_delay
        self.rng = np.random.default_rng(setup.seed)
        self.channel = DelayChannel(delays, default_delay, o.delay_jitter_s, o.message_loss, self.rng)
        self.env = {v: Envelope.of(v, setup.limits[v], o) for v in vehicles}
        noise_mps = o.report_noise_mps if o.report_noise_mps is not None else o.report_noise_m / 10.0
        self.noise = ReportNoise(o.report_noise_m, noise_mps, o.process_noise_mps2, o.observers)
        self.dt = o.plan_dt_s if o.plan_dt_s is not None else setup.T_s
        self.guidance = Guidance(
            env=self.env,
            threats=tuple((np.array([th.x_m, th.y_m]), th.radius_m) for th in o.threats),
            threat_margin_m=o.threat_margin_m,
            goal_tolerance_m=setup.goal_tolerance_m,
            T_s=setup.T_s,
            horizon=setup.horizon,
            dt_s=self.dt,
            lengthening=o.lengthening,
            preferred_speed_mps=o.preferred_speed_mps,
        )
        self.agents: dict[str, Agent] = {}

    # -- messages --------------------------------------------------------------------------------

    def _take_messages(self, inp: PlannerInput, t: float, active: Sequence[str], in_nb: Mapping[str, tuple[str, ...]]) -> None:
        """Hand every agent the neighbour values that have arrived by t; agents that left are dropped."""
        # Over the link, a value broadcast by a sender arrives at every aircraft; the receiver keeps
        # those of its in-neighbours (the directed graph is who listens to whom). The delay channel
        # then holds each for at least delay_s after sending (and drops message_loss of them), so a
        # scenario's consensus delay means the same in the linear world, which has no link.
        if self.over_link:
            for t_sent, sender, receiver, xi_abs in inp.messages:
                if receiver in self.agents and sender in in_nb.get(receiver, ()):
                    self.channel.send(Message(float(t_sent), sender, receiver, float(xi_abs) - float(t_sent)))
        # Deliver what arrived by now. Messages to vehicles that left are dropped with them.
        for msg in self.channel.deliver(t):
            ag = self.agents.get(msg.receiver)
            if ag is not None and msg.receiver in active:
                ag.consensus.receive(msg, t)
        for v in list(self.agents):
            if v not in active:
                del self.agents[v]  # left the problem; if it re-joins it starts afresh

    def _send(self, vid: str, xi: float, t: float, active: Sequence[str], in_nb: Mapping[str, tuple[str, ...]],
              info: dict[str, Any], broadcast: dict[str, float]) -> None:
        """Send the agreed arrival time xi (s, absolute) to the vehicles that listen to vid."""
        if self.over_link:
            broadcast[vid] = xi  # the world's link carries it to every aircraft
            return
        for r in active:
            if vid in in_nb.get(r, ()):
                msg = Message(t, vid, r, xi - t)
                self.channel.send(msg)
                info["messages"].append(msg.as_tuple())

    # -- the step --------------------------------------------------------------------------------

    def step(self, inp: PlannerInput) -> PlannerOutput:
        t = float(inp.t_s)
        setup = self.setup
        active = [v for v in setup.vehicles if v in set(inp.active)]
        unknown = [v for v in inp.active if v not in setup.vehicles]
        if unknown:
            raise ValueError(f"arrival planner: active vehicle(s) {', '.join(unknown)} not in setup.vehicles")
        in_nb = self.topology.in_neighbours(t, active) if self.coordination else {v: () for v in active}
        self._take_messages(inp, t, active, in_nb)
        out = PlannerOutput(plans={}, stats=[], arrived=(), info=self._step_info(active, in_nb), broadcast={})
        arrived: list[str] = []
        for vid in active:
            self._step_vehicle(inp, vid, t, active, in_nb, out, arrived)
        out.arrived = tuple(arrived)
        return out

    def _step_info(self, active: list[str], in_nb: Mapping[str, tuple[str, ...]]) -> dict[str, Any]:
        """The step's diagnostics, per vehicle, filled in by :meth:`_step_vehicle`."""
        setup = self.setup
        return {
            "eta_s": {},
            "consensus_s": {},
            "predicted_arrival_s": {},
            "speed_cmd_mps": {},
            "speed_limits_mps": {},
            "speed_cap_mps": {},
            "at_speed_limit": {},
            "remaining_m": {},
            "path_length_m": {},
            "path_extra_m": {},
            "path_kind": {},
            "path_deviation_m": {},  # distance off the path before any re-plan this step
            "disagreement_s": {},
            "bound_active": {},
            "status": {},
            "in_neighbours": {v: list(in_nb.get(v, ())) for v in active},
            "messages": [],  # exchange internal: what went into the delay channel this step
            "exchange": self.exchange,
            "filter": {},
            "goals": {},
            "goal_tolerance_m": setup.goal_tolerance_m,
            "coordination": self.coordination,
        }

    def _step_vehicle(self, inp: PlannerInput, vid: str, t: float, active: list[str],
                      in_nb: Mapping[str, tuple[str, ...]], out: PlannerOutput, arrived: list[str]) -> None:
        """One vehicle's agent this step: estimate, keep the path, agree on the time, plan, detect arrival."""
        setup, info, stats, plans, broadcast = self.setup, out.info, out.stats, out.plans, out.broadcast
        t_start = time.perf_counter()
        st = inp.states.get(vid)
        if st is None or vid not in inp.goals:
            stats.append(SolveStats(vid, inp.step, time.perf_counter() - t_start, "no_state"))
            return
        goal = np.asarray(inp.goals[vid], float)
        x_meas = st.as_vector()
        ag = self.agents.get(vid)
        joined = ag is None
        if ag is None:
            ag = Agent(vid, ConsensusAgent(vid, float("nan"), self.opts.delay_compensation), joined_s=t)
            self.agents[vid] = ag
        x_est, fdiag = self.noise.estimate(ag, x_meas, t, in_nb.get(vid, ()), active, self.rng)
        if fdiag:
            info["filter"][vid] = fdiag
        pos, vel = x_est[:2], x_est[2:]
        vel = self._plan_speed(inp, vid, t, vel)
        speed = float(np.linalg.norm(vel))
        env = self.env[vid]
        vmin, vmax = env.band
        self._keep_path(ag, goal, pos, vel, speed, t, info)
        D = self.guidance.remaining(ag)
        v_now = min(max(speed, 1.0), 10 * vmax)
        tm = self.guidance.time_model(ag, D, v_now)
        if ag.baseline_speed_mps is None:
            ag.baseline_speed_mps = float(min(max(speed, vmin), vmax))
        own_eta = D / v_now
        if self.coordination:
            vc, status, disagreement, xi, D, tm = self._coordinate(ag, joined, t, pos, vel, D, v_now, own_eta, tm,
                                                                   in_nb, info)
            self._send(vid, xi, t, active, in_nb, info, broadcast)
        else:
            vc, status = ag.baseline_speed_mps, "baseline"
            disagreement = float("nan")
            xi = t + tm.time(vc)
        prof = tm.profile
        info["eta_s"][vid] = own_eta
        info["consensus_s"][vid] = xi
        info["predicted_arrival_s"][vid] = t + tm.time(vc)
        # What the plan flies over the next step: the cruise speed unless a turn ahead (or the
        # ramp towards vc) holds it lower.
        v_next = float(prof.sample(vc, np.array([self.dt]))[0][0])
        cap = float(min(max(prof.envelope[0], vmin), vmax))
        info["speed_cmd_mps"][vid] = v_next
        info["speed_limits_mps"][vid] = list(env.band)
        info["speed_cap_mps"][vid] = cap
        info["at_speed_limit"][vid] = bool(v_next <= vmin + 1e-6 or v_next >= env.band[1] - 1e-6)
        info["remaining_m"][vid] = D
        assert ag.path is not None
        info["path_length_m"][vid] = ag.path.length_m
        info["path_extra_m"][vid] = ag.path.extra_m
        info["path_kind"][vid] = ag.path.kind
        info["disagreement_s"][vid] = disagreement
        info["status"][vid] = status
        info["goals"][vid] = [float(goal[0]), float(goal[1])]
        plans[vid] = self._plan(ag, t, pos, vel, prof, vc)
        # Arrived: inside the tolerance circle now, or crossed it since the last step (at 200 m/s a
        # 1 s step is longer than the circle's chord, so a vehicle can pass through between steps).
        here = x_meas[:2]
        prev = ag.prev_pos if ag.prev_pos is not None else here
        if segment_point_dist(prev, here, goal) <= setup.goal_tolerance_m:
            arrived.append(vid)
        ag.prev_pos = here.copy()
        stats.append(
            SolveStats(vid, inp.step, time.perf_counter() - t_start, status, extra={"joined": joined})
        )

    def _plan_speed(self, inp: PlannerInput, vid: str, t: float, vel: np.ndarray) -> np.ndarray:
        """The velocity (m/s) to plan from: the measured direction at the speed the plan the vehicle flies
        (``inp.plans``) gives for t, when the measured speed is within ``plan_speed_tol_mps`` of it; else the
        measured velocity.

        Why: a measured speed is as old as its fix (over a link with 0.2 s each way, 0.2-0.4 s), and while
        the vehicle ramps at its along-track limit that is a * age off (0.6 m/s at 2 m/s^2). Every step
        plans a ramp at the limit from that speed again, so the aircraft, which tracks the plan, loses
        a * age of each step's change: at a 1-s step the f16 slowed at 1.5 m/s^2 instead of 2 and reached
        the turns of its S-turn 15 m/s too fast, ran wide of them and the team's arrival spread grew to
        1.3 s. The plan's own speed is where the aircraft is told to be now; it is trusted while the
        aircraft follows it. Only the speed: the heading the aircraft actually flies lags the plan's in a
        turn, and planning from the plan's heading would start every turn too late."""
        tol = self.opts.plan_speed_tol_mps
        plan = inp.plans.get(vid)
        if tol is None or plan is None or plan.vehicle != vid:
            return vel
        _, v_ref, _ = plan.reference(t)
        sp, sp_ref = float(np.linalg.norm(vel)), float(np.linalg.norm(v_ref))
        return vel * (sp_ref / sp) if sp > 1e-6 and abs(sp_ref - sp) <= tol else vel

    def _keep_path(self, ag: Agent, goal: np.ndarray, pos: np.ndarray, vel: np.ndarray, speed: float, t: float,
                   info: dict[str, Any]) -> None:
        """Path upkeep: a new route for a new goal or no path yet, or when the vehicle is too far off
        its path or past its end without reaching the goal; else advance along it."""
        T_s = self.setup.T_s
        R = self.env[ag.vid].turn_R
        dev_lim = float(self.opts.replan_deviation_m) if self.opts.replan_deviation_m is not None else 2 * R
        if ag.goal is None or np.linalg.norm(ag.goal - goal) > 1e-6:
            ag.goal = goal
            self.guidance.new_path(ag, pos, vel, t)
            return
        assert ag.path is not None
        s, d = ag.path.project(pos, ag.s_m, back_m=max(2 * speed * T_s, 200.0), ahead_m=max(6 * speed * T_s, 1000.0))
        ag.s_m = s
        info["path_deviation_m"][ag.vid] = float(d)
        missed = (
            ag.s_m >= ag.path.length_m - 1.0
            and float(np.linalg.norm(pos - goal)) > self.setup.goal_tolerance_m
            and float((goal - pos) @ vel) < 0.0
        )
        if d > dev_lim or missed:
            # Off the path, or past its end without reaching the goal: a new route (loops back).
            self.guidance.new_path(ag, pos, vel, t)

    def _coordinate(self, ag: Agent, joined: bool, t: float, pos: np.ndarray, vel: np.ndarray, D: float,
                    v_now: float, own_eta: float, tm: TimeModel, in_nb: Mapping[str, tuple[str, ...]],
                    info: dict[str, Any]) -> tuple[float, str, float, float, float, TimeModel]:
        """One consensus update for ag and the path change it calls for. Returns (cruise speed m/s,
        status, disagreement s, agreed arrival time s, remaining length m, time model), the last two
        for the path it flies after any change."""
        o, setup, vid = self.opts, self.setup, ag.vid
        vmin, vmax = self.env[vid].band
        lo = t + tm.time(vmax)
        can_lengthen = o.lengthening != "none"
        # Its latest time is open while it can still lengthen its path; once no lengthened path
        # fits, the time at v_min bounds its value, so the projected consensus moves the team
        # to a time this vehicle can meet instead of one it cannot.
        # Likewise when its value is early by less than lengthening is worth: the team
        # then closes that last gap by meeting it at its v_min time.
        cons = ag.consensus
        t_slow = t + tm.time(vmin)
        small_gap = not joined and math.isfinite(cons.xi_s) and 0.0 < cons.xi_s - t_slow <= o.lengthen_min_early_s
        hi = math.inf if can_lengthen and not ag.stuck and not small_gap else t_slow
        if joined or not math.isfinite(cons.xi_s):
            cons.xi_s = min(max(t + own_eta, lo), hi)
        values = cons.neighbour_values(t, in_nb.get(vid, ()), self.timeout_s)
        w = {s: self.weights.get((s, vid), 1.0) for s in values}
        cons.update(values, w, self.gain, lo, hi)
        info["bound_active"][vid] = bool(cons.xi_s <= lo + 1e-9 or cons.xi_s >= hi - 1e-9)
        disagreement = cons.disagreement_s(values)
        T = cons.xi_s - t
        vc, status = tm.cruise(T)
        margin = float(o.lengthen_margin_mps) if o.lengthen_margin_mps is not None else 0.1 * (vmax - vmin)
        settled = disagreement <= o.settle_tol_s
        # Worth lengthening only when the error left at v_min is more than a planner step or
        # two: in the last seconds an S-turn no longer fits and an orbit would overshoot.
        # A stuck vehicle's own value sits at its bound; what it would need to lengthen for
        # is the time its neighbours hold.
        T_len = max([T] + [x - t for x in values.values()]) if ag.stuck else T
        early_by = T_len - tm.time(vmin)
        # A stuck vehicle holds the team's value apart by its own bound, so it retries
        # without waiting for agreement.
        too_slow = (
            can_lengthen and vc < vmin + margin - 1e-9 and (settled or ag.stuck)
            and early_by > o.lengthen_min_early_s
        )
        # A lengthened path that has become too long (the team moved earlier): shorten it.
        too_long = ag.path is not None and ag.path.extra_m > 0 and status == "late" and settled
        # A failed attempt (no geometry fits) is retried only after 5 steps: the search is the
        # planner's most expensive part and the answer changes slowly.
        if ((too_slow or too_long) and t - ag.last_replan_s >= setup.T_s - 1e-9
                and t - ag.last_try_s >= 5 * setup.T_s - 1e-9):
            self.guidance.lengthened_path(ag, pos, vel, T_len if too_slow else T, v_now, t,
                                          "longer" if too_slow else "shorter")
            if ag.last_replan_s != t:
                ag.last_try_s = t
                ag.stuck = too_slow
            D = self.guidance.remaining(ag)
            tm = self.guidance.time_model(ag, D, v_now)
            vc, status = tm.cruise(T)
            # Lengthening moves this vehicle's earliest time; keep the value feasible for it.
            lo = t + tm.time(vmax)
            cons.xi_s = max(cons.xi_s, lo)
        return vc, status, disagreement, cons.xi_s, D, tm

    def _plan(self, ag: Agent, t: float, pos: np.ndarray, vel: np.ndarray, prof: AlongProfile, vc: float) -> Plan:
        """The along-path speed profile (cruise vc) sampled at t + j dt, flown by a ZOH double
        integrator from the vehicle's (estimated) state pos, vel."""
        assert ag.path is not None and ag.goal is not None
        env = self.env[ag.vid]
        n = max(self.setup.horizon, 2)
        times = np.arange(n + 1) * self.dt
        v, s = prof.sample(vc, times)
        sj = ag.s_m + s
        pr = ag.path.point(sj)
        vr = ag.path.tangent(sj) * v[:, None]
        P, V, A = zoh_track(
            pos, vel, pr, vr, self.dt, band_mps=env.band, accel_mps2=env.accel, a_lat_max_mps2=env.a_lat,
        )
        dist_goal = np.linalg.norm(P - ag.goal, axis=1)
        inside = np.nonzero(dist_goal <= self.setup.goal_tolerance_m)[0]
        return Plan(
            vehicle=ag.vid,
            t0_s=t,
            dt_s=self.dt,
            positions_m=P,
            velocities_mps=V,
            accels_mps2=A,
            arrival_step=int(inside[0]) if len(inside) else None,
        )
