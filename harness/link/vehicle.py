"""The aircraft side of one link: telemetry out, commands and plans in, as an autopilot handles them.

Trust: an aircraft acts only on commands from the configured ground station's system id (as ArduPilot
with SYSID_ENFORCE=1 and SYSID_MYGCS), whether or not signing is on; the only messages it takes from
anyone else are the other aircraft's coordination values (NAMED_VALUE_FLOAT, routed by the ground).
Everything else from another system id is dropped and counted as ``rejected_sysid``. With signing on,
the endpoint has already rejected unsigned, forged, replayed and copied-from-another-link packets.

Plans: a complete, newer plan is flown and echoed back on the telemetry link (the plan exchange DMPC
needs, and the ground's acknowledgement); an old plan arriving late is never flown.

Ground stations watching the live mirror talk to the aircraft's second channel, its watcher port
(:mod:`.watcher_port`, attached with :meth:`VehicleLink.attach_port`), never to this one.
"""
from __future__ import annotations

from collections.abc import Mapping

from harness.link import codec
from harness.link import mavlink_dialect as mav2
from harness.link.codec import text_field
from harness.link.endpoint import Endpoint
from harness.link.streams import TelemetrySchedule
from harness.link.transport import V2G, Channel, Transport
from planners.contract import Plan

VEHICLE_COMPONENT = mav2.MAV_COMP_ID_AUTOPILOT1
COORD_NAME = "ARR_T"  # NAMED_VALUE_FLOAT name of the agreed arrival time (s); at most 10 characters


class VehicleLink:
    """One aircraft's MAVLink endpoint and what it has decoded.

    fleet: {system id: (link index, aircraft id)} of every aircraft (whose coordination values it accepts).
    periods_us: telemetry periods (us) in ``settings.TELEMETRY`` order, 0 = off.
    """

    def __init__(self, index: int, aircraft_id: str, sysid: int, gcs_sysid: int, key: bytes | None,
                 periods_us: list[int], fleet: Mapping[int, tuple[int, str]], transport: Transport) -> None:
        self.index = index
        self.aircraft_id = aircraft_id
        self.sysid = sysid
        self.gcs_sysid = gcs_sysid
        self.fleet = {s: aid for s, (_, aid) in fleet.items()}
        # Signed packets from the GCS carry this link's id; another aircraft's carry its own link's id.
        links = {gcs_sysid: index, **{s: i for s, (i, _) in fleet.items()}}
        self.ep = Endpoint(sysid, VEHICLE_COMPONENT, index, key, links)
        self.down = Channel(index, V2G)
        self._transport = transport
        self.schedule = TelemetrySchedule(periods_us)
        self.plan: Plan | None = None
        self.plan_id: int | None = None
        self.assembler = codec.PlanAssembler(aircraft_id)
        self.setpoint: codec.Setpoint | None = None
        self.armed = True
        self.mode_override: str | None = None
        self.plans_decoded = 0
        self.last_gcs_heartbeat_s: float | None = None
        self.coord_inbox: list[tuple[float, str, str, float]] = []  # (t_sent, sender, self, value), not yet taken
        self.coord_sent = 0
        self.coord_received = 0
        self.stream_requests = 0
        self.commands = 0
        self.port = None  # the watcher port (watcher_port.WatcherPort), if the run has one

    def attach_port(self, port) -> None:
        self.port = port

    def mode(self) -> str:
        """The mode HEARTBEAT reports: the override, else AUTO once it flies a plan, CRUISE before.

        AUTO, not GUIDED: the aircraft flies the whole plan it holds (downloadable as its mission, with
        MISSION_CURRENT), on its own between plans, as ArduPlane flies a mission; and MAVSDK 4.1 names
        AUTO (MISSION) but reports ArduPlane's GUIDED and CRUISE as UNKNOWN."""
        return self.mode_override or ("AUTO" if self.plan is not None else "CRUISE")

    def send(self, t_s: float, msg) -> None:
        self._transport.send(t_s, self.down, self.ep.encode(t_s, msg))

    # ---- telemetry -------------------------------------------------------------------------------

    def tick(self, t_s: float, state) -> None:
        """Send the telemetry due at t_s (s) from ``state`` (an AircraftState). One comparison when
        nothing is due (the state is not even looked at)."""
        t_us = int(round(t_s * 1e6))
        port = self.port
        if port is not None:
            port.state = state
            if t_us >= port.schedule.next_due_us:
                port.tick(t_s, t_us, state)
        if t_us < self.schedule.next_due_us:
            return
        mav = self.ep.mav
        for k in self.schedule.due(t_us):
            if k == 0:
                msg = codec.heartbeat(mav, self.armed, self.mode())
            elif k == 1:
                rx = self.ep.rx
                seen = rx.received + rx.seq_gaps
                drop = int(round(10000 * rx.seq_gaps / seen)) if seen else 0
                msg = codec.sys_status(mav, drop, rx.errors())
            elif k == 2:
                msg = codec.global_position_int(mav, t_s, state)
            elif k == 3:
                msg = codec.local_position_ned(mav, t_s, state)
            elif k == 4:
                msg = codec.attitude(mav, t_s, state)
            else:
                msg = codec.vfr_hud(mav, state)
            self.send(t_s, msg)

    def broadcast_coordination(self, t_s: float, value: float) -> None:
        """Broadcast this aircraft's coordination value (s of mission time) on its telemetry link."""
        msg = self.ep.mav.named_value_float_encode(codec.time_boot_ms(t_s), COORD_NAME.encode(), float(value))
        self.coord_sent += 1
        self.send(t_s, msg)

    # ---- receive ---------------------------------------------------------------------------------

    def receive(self, t_s: float, data: bytes) -> int | None:
        """Handle one packet from the uplink at t_s (s). Returns the plan id it started flying, if any."""
        m = self.ep.decode(t_s, data)
        if m is None:
            return None
        src = m._header.srcSystem
        t = m._type
        if src != self.gcs_sysid:
            if t == "NAMED_VALUE_FLOAT" and src in self.fleet:
                self._coordination(m, src)
            else:
                self.ep.rx.rejected_sysid += 1
            return None
        if t == "HARNESS_PLAN_CHUNK":
            return self._plan_chunk(t_s, m)
        if t == "SET_POSITION_TARGET_LOCAL_NED":
            if m.target_system != self.sysid:
                self.ep.rx.not_for_me += 1
                return None
            sp = codec.decode_setpoint(m)
            if self.setpoint is None or sp.t_s >= self.setpoint.t_s:
                self.setpoint = sp
        elif t == "HEARTBEAT":
            if m.type == mav2.MAV_TYPE_GCS:
                self.last_gcs_heartbeat_s = t_s
        elif t == "REQUEST_DATA_STREAM":
            if m.target_system not in (0, self.sysid):
                self.ep.rx.not_for_me += 1
                return None
            self.stream_requests += 1
            self.schedule.request_data_stream(m.req_stream_id, m.req_message_rate, m.start_stop, int(round(t_s * 1e6)))
        elif t == "COMMAND_LONG":
            if m.target_system not in (0, self.sysid):
                self.ep.rx.not_for_me += 1
                return None
            self._command_long(t_s, m)
        else:
            self.ep.rx.not_for_me += 1  # e.g. a coordination value from the GCS itself: nobody's agreed time
        return None

    def _plan_chunk(self, t_s: float, m) -> int | None:
        if m.target_system != self.sysid or m.plan_system != self.sysid:
            self.ep.rx.not_for_me += 1
            return None
        done = self.assembler.add(m)
        if done is None:
            return None
        pid, plan = done
        started = None
        if codec.plan_id_newer(pid, self.plan_id):
            self.plan, self.plan_id = plan, pid
            self.plans_decoded += 1
            started = pid
            if self.port is not None:
                self.port.plan_changed(t_s)
        elif pid != self.plan_id:
            return None  # an old plan arriving late: never fly backwards
        # Publish the plan now being flown; a retransmission of the current plan means the echo was lost.
        for msg in codec.plan_chunks(self.ep.mav, self.plan, pid, self.sysid, 0):
            self.send(t_s, msg)
        return started

    def _coordination(self, m, src: int) -> None:
        sender = self.fleet[src]
        if text_field(m.name) != COORD_NAME or sender == self.aircraft_id:
            self.ep.rx.not_for_me += 1
            return
        self.coord_received += 1
        self.coord_inbox.append((m.time_boot_ms * 1e-3, sender, self.aircraft_id, float(m.value)))

    def _command_long(self, t_s: float, m) -> None:
        self.commands += 1
        h = m._header
        t_us = int(round(t_s * 1e6))
        if m.command == mav2.MAV_CMD_SET_MESSAGE_INTERVAL:
            self.stream_requests += 1
            result = self.schedule.set_message_interval(int(m.param1), int(m.param2), t_us)
        elif m.command == mav2.MAV_CMD_GET_MESSAGE_INTERVAL:
            msg_id = int(m.param1)
            self.send(t_s, self.ep.mav.message_interval_encode(msg_id, self.schedule.message_interval_us(msg_id)))
            result = mav2.MAV_RESULT_ACCEPTED
        else:
            result = mav2.MAV_RESULT_UNSUPPORTED
        self.send(t_s, self.ep.mav.command_ack_encode(m.command, result, 0, 0, h.srcSystem, h.srcComponent))
