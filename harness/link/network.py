"""The MAVLink 2 ground link: N aircraft and one ground station exchanging real pymavlink bytes.

Topology: each aircraft has its own point-to-point link to the ground (as with one telemetry radio per
aircraft), so two channels per aircraft: ``vehicle_to_ground`` (telemetry, plan echoes) and
``ground_to_vehicle`` (GCS heartbeat, setpoints, plans). Every MAVLink endpoint is its own pymavlink
``MAVLink`` object with its own sequence numbers, parser state and signing state: one per aircraft
(system id ``first_system_id + index``, component AUTOPILOT1, signing link id = its index) and, on the
ground, one per link (system id ``gcs_system_id``, component MISSIONPLANNER, link id = the index).

The parts, one module each: :mod:`.endpoint` (the receiver's checks), :mod:`.vehicle` (the aircraft
side), :mod:`.ground` (the ground side), :mod:`.routing` (who gets each packet), :mod:`.stats` (the
report), :mod:`.transport` (the medium), :mod:`.settings` (the checks of the settings).

Plan exchange (what DMPC needs): the ground sends each aircraft its plan; an aircraft that decoded a
complete, newer plan flies it and echoes it back, so the plans the planner "hears" are the plans the
aircraft are really flying, with both links' losses and delays in them. A plan that never arrives
leaves the aircraft on its previous plan, whose time base gives the predicted continuation.

Coordination (what the arrival planner's consensus needs): each aircraft broadcasts its agreed arrival
time as the standard NAMED_VALUE_FLOAT (name ``COORD_NAME``, value in s of mission time, time_boot_ms =
when it was sent) on its telemetry link, and the ground routes it to every other aircraft. Why this
message: it is the common set's one-named-scalar-with-a-timestamp, which every ground station already
shows and graphs (MAVProxy ``graph``, QGroundControl's MAVLink inspector, ``mavlogdump.py --types
NAMED_VALUE_FLOAT``); its 18-byte payload costs little at 1 Hz; the sender is the header's (signed)
source system, and the send time is the time stamp the consensus's delay compensation needs. A
dialect message would add only a receiver field, which a broadcast on a shared graph does not need.
float32 resolves a mission time of 1000 s to 0.06 ms.

The .tlog is the ground station's: packets received from the aircraft (stamped on arrival) and
packets the ground sent (stamped on sending), in time order, plus what a watcher sent and the
aircraft's watcher ports answered. The live mirror sends what came from the aircraft (main channels
and watcher ports), not the harness ground station's own packets.

Watchers (:mod:`.watcher_port`): with a mirror, each aircraft has a second MAVLink channel that
answers a ground station's queries (identity, parameters, mission, home, GPS, message intervals) and
sends the ground-station telemetry (GPS_RAW_INT, ...); ``link.watcher.telemetry`` turns that
telemetry on without a mirror (into the tlog). What would change the flight is refused unless
``link.watcher.control`` is on.
"""
from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from harness.link import codec
from harness.link.gcs_params import Airframe
from harness.link.ground import GroundLink
from harness.link.mirror import UdpMirror
from harness.link.pacing import WallClockPacer
from harness.link.routing import Router
from harness.link.settings import TELEMETRY, load_signing_key, parse_udpout, validate_link_settings
from harness.link.stats import PlanLag, channel_sections, trust_section
from harness.link.streams import period_us
from harness.link.tlog import GroundRecord, TlogWriter
from harness.link.transport import (
    G2V,
    V2G,
    Channel,
    ChannelImpairments,
    InProcessTransport,
    LinkModel,
    Transport,
    link_channels,
)
from harness.link.vehicle import VehicleLink
from harness.link.watcher_port import WatcherPort
from planners.contract import Plan, VehicleState

GCS_HEARTBEAT_PERIOD_US = 1_000_000  # a GCS sends HEARTBEAT at 1 Hz on every link


class MavLinkNetwork:
    """Ground station + aircraft over real MAVLink 2 bytes, in simulated time.

    cfg: harness.scenario.model.Link (checked with :func:`validate_link_settings`). aircraft_ids: in scenario
    order (index i gets system id cfg.first_system_id + i). origin: harness.scenario.model.Origin of the local
    ENU frame. rng: the link's Generator (one child stream per channel is spawned from it). tlog_path:
    where to write the tlog (None: no tlog). mirror: ``udpout:HOST:PORT`` for a live ground station
    (overrides cfg.mirror). realtime: hold simulated time to the wall clock in :meth:`advance`.
    transport: another medium than the default in-process one (it gets :class:`Channel` objects and
    reports its own :meth:`Transport.stats`; :meth:`close` closes it). route_watcher: deliver what the
    mirror's ground station sends to the watcher ports of the aircraft it targets (None: whenever there
    is a mirror; see :mod:`.routing`). airframes: {aircraft: Airframe} for the parameter set and the
    mission's altitude (absent: the link's own parameters only, altitudes unknown).
    """

    def __init__(self, cfg, aircraft_ids: Sequence[str], origin, rng: np.random.Generator,
                 tlog_path: Path | None, mirror: str | None = None, realtime: bool = False,
                 transport: Transport | None = None, route_watcher: bool | None = None,
                 airframes: Mapping[str, Airframe] | None = None) -> None:
        ids = list(aircraft_ids)
        if not ids:
            raise ValueError("MavLinkNetwork: no aircraft")
        if len(set(ids)) != len(ids):
            raise ValueError(f"MavLinkNetwork: duplicate aircraft ids in {ids}")
        validate_link_settings(cfg, aircraft_count=len(ids))
        self.cfg = cfg
        self.ids = tuple(ids)
        self._key = load_signing_key(cfg.signing)
        if transport is None:
            imp = cfg.impairments
            ch_imp = ChannelImpairments(imp.latency_s, imp.jitter_s, imp.loss, imp.reorder, imp.duplicate, imp.corrupt)
            chans = link_channels(len(ids))
            transport = InProcessTransport(LinkModel({c: ch_imp for c in chans}, rng.spawn(len(chans))))
        self._transport = transport
        origin3 = (float(origin.lat_deg), float(origin.lon_deg), float(origin.alt_m))
        periods = [period_us(float(getattr(cfg.rates, f"{name}_hz"))) for name in TELEMETRY]
        sysids = [cfg.first_system_id + i for i in range(len(ids))]
        fleet = {s: (i, aid) for i, (s, aid) in enumerate(zip(sysids, ids))}
        self._vehicles = [VehicleLink(i, aid, s, cfg.gcs_system_id, self._key, periods, fleet, transport)
                          for i, (s, aid) in enumerate(zip(sysids, ids))]
        self._index = {aid: i for i, aid in enumerate(ids)}
        self._ground = [GroundLink(cfg.gcs_system_id, i, aid, s, self._key, origin3, transport)
                        for i, (s, aid) in enumerate(zip(sysids, ids))]
        self._lags = [PlanLag() for _ in ids]
        mirror = mirror if mirror is not None else cfg.mirror
        self._watcher = _watcher_settings(cfg)
        self._mirror, self._vehicle_mirrors = _open_mirrors(mirror, self._watcher[2], len(ids))
        watched = self._mirror is not None or bool(self._vehicle_mirrors)
        tlog = TlogWriter(Path(tlog_path)) if tlog_path is not None else None
        self._record = GroundRecord(tlog, self._mirror, self._vehicle_mirrors)
        self._router = Router(self._vehicles, self._ground, transport, self._record, self._lags)
        self._route_watcher = watched if route_watcher is None else bool(route_watcher) and watched
        self._attach_ports(origin3, airframes or {}, watched)
        self._pacer = WallClockPacer() if (realtime or cfg.realtime) else None
        self._next_gcs_hb_us = 0
        self._retry_at_s = math.inf
        self._t_last_s = 0.0
        self._closed = False
        self._planner_steps = 0
        self._used_predicted = {aid: 0 for aid in ids}
        self._stale_states = {aid: 0 for aid in ids}
        self._injected = 0
        self._in_flight_at_close = 0

    @property
    def transport(self) -> Transport:
        return self._transport

    def _attach_ports(self, origin3: tuple[float, float, float], airframes: Mapping[str, Airframe],
                      watched: bool) -> None:
        """A watcher port on every aircraft when a watcher can be answered or its telemetry is wanted."""
        control, telemetry, _ = self._watcher
        streams = watched if telemetry is None else telemetry
        if not (streams or self._route_watcher):
            return
        add = self._record.add
        for v in self._vehicles:
            v.attach_port(WatcherPort(v, self._key, lambda t, d, i=v.index: add(t, d, i), origin3,
                                      airframes.get(v.aircraft_id), control, streams))

    def _i(self, where: str, aircraft_id: str) -> int:
        try:
            return self._index[aircraft_id]
        except KeyError:
            raise ValueError(f"{where}: unknown aircraft {aircraft_id!r}; known: {', '.join(self.ids)}") from None

    # ---- aircraft side ---------------------------------------------------------------------------

    def vehicle_tick(self, t_s: float, aircraft_id: str, state) -> None:
        """Encode and send the telemetry of ``aircraft_id`` due at t_s (s) from its AircraftState.

        Cheap when nothing is due: one integer comparison. Rates come from cfg.rates (and what a
        ground station requested since); the mean rate is exact whatever the autopilot rate.
        """
        self._vehicles[self._i("vehicle_tick", aircraft_id)].tick(t_s, state)

    def set_vehicle_status(self, aircraft_id: str, mode: str | None = None, armed: bool | None = None) -> None:
        """Override what the aircraft's HEARTBEAT reports (mode: one of codec.MODE_NUMBERS; None = automatic:
        AUTO once it has a plan, CRUISE before)."""
        v = self._vehicles[self._i("set_vehicle_status", aircraft_id)]
        if mode is not None and mode not in codec.MODE_NUMBERS:
            raise ValueError(f"mode {mode!r}: known modes are {', '.join(codec.MODE_NUMBERS)}")
        v.mode_override = mode
        if armed is not None:
            v.armed = bool(armed)

    def vehicle_plan(self, aircraft_id: str) -> Plan | None:
        """The newest plan this aircraft has decoded (what its autopilot tracks); None before the first."""
        return self._vehicles[self._i("vehicle_plan", aircraft_id)].plan

    def vehicle_setpoint(self, aircraft_id: str) -> codec.Setpoint | None:
        """The newest SET_POSITION_TARGET_LOCAL_NED this aircraft decoded (ENU, SI)."""
        return self._vehicles[self._i("vehicle_setpoint", aircraft_id)].setpoint

    def vehicle_rates(self, aircraft_id: str) -> dict[str, float]:
        """The telemetry rates (Hz) this aircraft sends at now (the scenario's, or as requested since)."""
        return self._vehicles[self._i("vehicle_rates", aircraft_id)].schedule.rates_hz()

    def send_coordination(self, t_s: float, values: dict[str, float]) -> None:
        """Each aircraft in ``values`` broadcasts its coordination value (s of mission time) at t_s (s)."""
        targets = [(self._vehicles[self._i("send_coordination", aid)], value) for aid, value in values.items()]
        for v, value in targets:
            v.broadcast_coordination(t_s, value)

    def take_coordination(self) -> list[tuple[float, str, str, float]]:
        """Every coordination message the aircraft decoded since the last call, as (t_sent_s, sender,
        receiver, value), in scenario order of the receivers. Taking them empties the inboxes."""
        out = []
        for v in self._vehicles:
            out.extend(v.coord_inbox)
            v.coord_inbox = []
        return out

    # ---- ground side -----------------------------------------------------------------------------

    def ground_coordination(self) -> dict[str, tuple[float, float]]:
        """Newest coordination value the ground heard from each aircraft: {aircraft: (t_sent_s, value)}."""
        return {aid: g.coord for aid, g in zip(self.ids, self._ground) if g.coord is not None}

    def send_plans(self, t_s: float, plans: dict[str, Plan]) -> None:
        """Send each aircraft its plan: a setpoint (the plan's reference at t_s) and the whole plan.

        All plans are checked before any is sent, so a bad plan raises without a partial send.
        """
        batch = []
        for aid, plan in plans.items():
            g = self._ground[self._i("send_plans", aid)]
            pid, msgs = g.plan_messages(t_s, plan)
            batch.append((g, pid, plan, msgs))
        for g, pid, plan, msgs in batch:
            g.plan_sent_now(t_s, pid, plan)
            self._lags[g.index].sent(t_s, pid)
            self._retry_at_s = min(self._retry_at_s, g.retry_at_s)
            for msg in msgs:
                self._router.ground_send(t_s, g.index, g.encode(t_s, msg))

    def _retransmit_plans(self, t_s: float) -> None:
        nxt = math.inf
        for g in self._ground:
            for data in g.retransmission(t_s):
                self._router.ground_send(t_s, g.index, data)
            nxt = min(nxt, g.retry_at_s)
        self._retry_at_s = nxt

    def inject(self, t_s: float, aircraft_id: str, data: bytes, direction: str = G2V) -> None:
        """Put foreign bytes on one channel (a third transmitter: tests, attack scenarios); they go
        through the link model but not into the tlog, which holds only what the ground sent and got."""
        i = self._i("inject", aircraft_id)
        if direction not in (G2V, V2G):
            raise ValueError(f"inject: direction must be {G2V!r} or {V2G!r}")
        self._injected += 1
        self._transport.send(t_s, Channel(i, direction), bytes(data))

    def ground_states(self, t_s: float) -> dict[str, VehicleState]:
        """The ground's estimate (local ENU, 2-D) from decoded telemetry, dead-reckoned from the newest
        fix to t_s (s). Aircraft never heard are absent; VehicleState.t_s is t_s."""
        out = {}
        for aid, g in zip(self.ids, self._ground):
            f = g.fix
            if f is not None:
                out[aid] = VehicleState(f.pos_m + f.vel_mps * (t_s - f.t_s), f.vel_mps.copy(), t_s)
        return out

    def ground_fix_times(self) -> dict[str, float]:
        """Time of validity (s) of the newest decoded position fix per aircraft (for staleness checks)."""
        return {aid: g.fix.t_s for aid, g in zip(self.ids, self._ground) if g.fix is not None}

    def ground_altitudes(self) -> dict[str, float]:
        """Newest decoded altitude per aircraft, m MSL."""
        return {aid: g.fix.alt_msl_m for aid, g in zip(self.ids, self._ground) if g.fix is not None}

    def heard_plans(self) -> dict[str, Plan]:
        """Newest plan heard back from each aircraft (what it is flying), for PlannerInput.plans."""
        return {aid: g.heard for aid, g in zip(self.ids, self._ground) if g.heard is not None}

    def note_planner_inputs(self, t_s: float, used_predicted: Sequence[str], stale_states: Sequence[str]) -> None:
        """Count, per planner step, the aircraft whose plan (or state) the planner took from an older
        message's prediction because the newest had not arrived."""
        unknown = sorted((set(used_predicted) | set(stale_states)) - set(self.ids))
        if unknown:
            raise ValueError(f"note_planner_inputs: unknown aircraft {', '.join(map(repr, unknown))}; known: {', '.join(self.ids)}")
        self._planner_steps += 1
        for aid in used_predicted:
            self._used_predicted[aid] += 1
        for aid in stale_states:
            self._stale_states[aid] += 1

    # ---- time --------------------------------------------------------------------------------------

    def advance(self, t_s: float) -> None:
        """Deliver every packet due by t_s (s) and run both ends' receive logic; GCS heartbeats at 1 Hz."""
        t_us = int(round(t_s * 1e6))
        second = t_us >= self._next_gcs_hb_us
        if second:
            for g in self._ground:
                self._router.ground_send(t_s, g.index, g.heartbeat(t_s))
            self._next_gcs_hb_us += GCS_HEARTBEAT_PERIOD_US * (1 + (t_us - self._next_gcs_hb_us) // GCS_HEARTBEAT_PERIOD_US)
        if self._mirror is not None:
            self._router.from_watcher(t_s, self._mirror.poll(), self._route_watcher)
        for i, m in enumerate(self._vehicle_mirrors):
            self._router.from_watcher(t_s, m.poll(), self._route_watcher, only=i)
        self._router.deliver(t_s)
        if t_s >= self._retry_at_s:  # after the deliveries: an echo arriving now cancels the retry
            self._retransmit_plans(t_s)
            self._router.deliver(t_s)  # on a zero-latency link the retry lands in this tick
        # Once per simulated second to disk: `mavlogdump.py -f link.tlog.partial` can follow.
        self._record.flush(t_s, to_disk=second)
        self._t_last_s = max(self._t_last_s, t_s)
        if self._pacer is not None:
            self._pacer.pace(t_s)

    # ---- report --------------------------------------------------------------------------------------

    def stats(self) -> dict:
        """The report's link section (stable keys); reading it changes nothing. Per direction and
        aircraft: the medium's truth (sent, lost, corrupted, duplicated, reordered, latency, and any
        counter a custom transport adds) and the receiver's counts (received, CRC failures,
        rejections by reason, out of order, gaps by sequence number)."""
        receivers = {}
        for i, (v, g) in enumerate(zip(self._vehicles, self._ground)):
            receivers[Channel(i, V2G)] = g.ep.rx.as_dict()
            receivers[Channel(i, G2V)] = v.ep.rx.as_dict()
        out = channel_sections(self.ids, receivers, self._transport.stats())
        out["signing"] = trust_section(out, self._key is not None)
        t_now = self._t_last_s
        out["plans"] = {
            aid: {"sent": g.plans_sent, "decoded_by_vehicle": v.plans_decoded, "heard_back": g.plans_heard,
                  "retransmissions": g.plan_retries, **lag.totals(t_now)}
            for aid, v, g, lag in zip(self.ids, self._vehicles, self._ground, self._lags)
        }
        out["coordination"] = {
            aid: {"sent": v.coord_sent, "heard_by_ground": g.coord_heard, "forwarded_by_ground": g.coord_forwarded,
                  "received_from_others": v.coord_received}
            for aid, v, g in zip(self.ids, self._vehicles, self._ground)
        }
        out["streams"] = {aid: {"requests": v.stream_requests, "commands": v.commands, **v.schedule.rates_hz()}
                          for aid, v in zip(self.ids, self._vehicles)}
        out["planner_inputs"] = {"steps": self._planner_steps, "used_predicted_plans": dict(self._used_predicted),
                                 "stale_states": dict(self._stale_states)}
        imp = self.cfg.impairments
        out["impairments"] = {k: getattr(imp, k) for k in ("latency_s", "jitter_s", "loss", "reorder", "duplicate", "corrupt")}
        out["system_ids"] = {"aircraft": {aid: v.sysid for aid, v in zip(self.ids, self._vehicles)},
                             "gcs": self.cfg.gcs_system_id}
        out["injected"] = self._injected
        out["in_flight_at_close"] = self._in_flight_at_close
        tl = self._record.tlog
        if tl is not None:
            out["tlog"] = {"path": str(tl.path), "packets": tl.records, "bytes": tl.bytes}
        out["watcher"] = self._watcher_stats()
        if self._mirror is not None or self._vehicle_mirrors:
            out["mirror"] = {"from_watcher": dict(self._router.watcher_messages),
                             "routed_to_aircraft": self._router.watcher_routed}
            if self._mirror is not None:
                out["mirror"].update(spec=self._mirror.spec, datagrams=self._mirror.datagrams,
                                     send_errors=self._mirror.errors)
            if self._vehicle_mirrors:
                out["mirror"]["vehicle_ports"] = {
                    aid: {"spec": m.spec, "datagrams": m.datagrams, "send_errors": m.errors}
                    for aid, m in zip(self.ids, self._vehicle_mirrors)}
        return out

    def _watcher_stats(self) -> dict:
        """What watchers asked and got, per aircraft; ``reproducible`` is False once one changed the flight."""
        control = self._watcher[0]
        ports = {aid: v.port.stats() for aid, v in zip(self.ids, self._vehicles) if v.port is not None}
        changes = sum(len(p["changes"]) for p in ports.values())
        return {"routed": self._route_watcher, "ports": bool(ports),
                "control": control, "changes_accepted": changes, "reproducible": changes == 0,
                "refused": sum(sum(p["refused"].values()) for p in ports.values()), "aircraft": ports}

    def close(self) -> None:
        """Write out what is buffered, then close the tlog (atomic rename), the mirror and the transport.
        Packets still in flight are not delivered (counted as in_flight_at_close). Idempotent."""
        if self._closed:
            return
        self._closed = True
        self._in_flight_at_close = len(self._transport.flush())
        self._record.close()
        self._transport.close()

    def __enter__(self) -> MavLinkNetwork:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _watcher_settings(cfg) -> tuple[bool, bool | None, str | None]:
    """(control, telemetry, ports) of ``link.watcher`` (absent: off, automatic, none)."""
    w = getattr(cfg, "watcher", None)
    return (False, None, None) if w is None else (bool(w.control), w.telemetry, w.ports)


def _open_mirrors(fleet: str | None, ports: str | None, n: int) -> tuple[UdpMirror | None, list[UdpMirror]]:
    """The fleet's mirror and, with ``ports`` (udpout:HOST:PORT), one mirror per aircraft on PORT + i;
    a socket that cannot be opened closes those already open and raises."""
    opened: list[UdpMirror] = []
    try:
        if ports:
            host, port = parse_udpout(ports, "link.watcher.ports")
            opened = [UdpMirror(f"udpout:{host}:{port + i}") for i in range(n)]
        return (UdpMirror(fleet) if fleet else None), opened
    except ValueError:
        for m in opened:
            m.close()
        raise
