"""An aircraft's second MAVLink channel: the one a ground station watching the live mirror talks to.

A real autopilot has one MAVLink channel per port, each with its own sequence numbers, signing link id
and stream rates. The harness's ground station uses the aircraft's main channel (over the simulated
radio, :mod:`.vehicle`); what a watcher (MAVSDK, QGroundControl, MAVProxy) sends is routed to this one,
and its answers go straight to the ground's record (tlog and mirror), never through the link model:
so nothing a watcher asks changes what the main channel carries, the link's seeded draws or the
flight, and a run gives the same results whoever watches.

It answers as a fixed-wing ArduPilot does: PING and TIMESYNC; COMMAND_LONG / COMMAND_INT
MAV_CMD_REQUEST_MESSAGE (AUTOPILOT_VERSION, HOME_POSITION, GPS_GLOBAL_ORIGIN and every message it
sends), REQUEST_AUTOPILOT_CAPABILITIES, SET / GET_MESSAGE_INTERVAL, with COMMAND_ACK; REQUEST_DATA_STREAM;
the parameter protocol (:mod:`.gcs_params`) and the mission protocol (the plan being flown,
:mod:`.gcs_mission`). Its own streams (``PORT_TELEMETRY``: GPS_RAW_INT, SYSTEM_TIME, EXTENDED_SYS_STATE,
POSITION_TARGET_GLOBAL_INT, NAV_CONTROLLER_OUTPUT, MISSION_CURRENT, HOME_POSITION) are the watcher's to set.

What would change the flight is refused unless the run allows it (``link.watcher.control``): the main
channel's rates (which the planner's fixes come from: SET_MESSAGE_INTERVAL of a main message,
REQUEST_DATA_STREAM of a main group, PARAM_SET of an SR1_* rate) are then applied and each change is
logged (report and tlog; the run is then not reproducible from its seed). Mode changes, arming,
navigation commands, setpoints and mission uploads are always refused (DENIED, or MISSION_DENIED):
this autopilot flies the planner's plans and nothing else. Every refusal is counted.
"""
from __future__ import annotations

import math
from collections.abc import Callable

import harness
from harness.link import codec
from harness.link import gcs_messages as gm
from harness.link import mavlink_dialect as mav2
from harness.link.codec import text_field
from harness.link.endpoint import Endpoint
from harness.link.gcs_mission import MissionItem, item_message, plan_items
from harness.link.gcs_params import Airframe, build_table
from harness.link.settings import MAX_RATE_HZ
from harness.link.streams import TelemetrySchedule, period_us

WATCHER_LINK_ID_BASE = 128  # signing link id of aircraft i's watcher port: 128 + i (its main link is i)
# The port's own telemetry, its default rates (Hz) and ArduPlane's stream group of each.
# HOME_POSITION at PX4's 0.5 Hz: a ground station that connects late (or a MAVSDK plugin made after the
# answer to its request went by) learns home without asking.
PORT_TELEMETRY = ("gps_raw_int", "system_time", "extended_sys_state", "position_target_global_int",
                  "nav_controller_output", "mission_current", "home_position")
PORT_RATES_HZ = (1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.5)
PORT_MESSAGE_IDS = (mav2.MAVLINK_MSG_ID_GPS_RAW_INT, mav2.MAVLINK_MSG_ID_SYSTEM_TIME,
                    mav2.MAVLINK_MSG_ID_EXTENDED_SYS_STATE, mav2.MAVLINK_MSG_ID_POSITION_TARGET_GLOBAL_INT,
                    mav2.MAVLINK_MSG_ID_NAV_CONTROLLER_OUTPUT, mav2.MAVLINK_MSG_ID_MISSION_CURRENT,
                    mav2.MAVLINK_MSG_ID_HOME_POSITION)
PORT_GROUPS = {mav2.MAV_DATA_STREAM_EXTENDED_STATUS: (0, 2, 3, 4, 5), mav2.MAV_DATA_STREAM_EXTRA3: (1,)}
# Commands that would change the flight and that this autopilot never obeys (it flies only the plans).
_FLIGHT_COMMANDS = frozenset((
    mav2.MAV_CMD_DO_SET_MODE, mav2.MAV_CMD_COMPONENT_ARM_DISARM, mav2.MAV_CMD_MISSION_START,
    mav2.MAV_CMD_NAV_RETURN_TO_LAUNCH, mav2.MAV_CMD_NAV_LAND, mav2.MAV_CMD_NAV_TAKEOFF, mav2.MAV_CMD_NAV_LOITER_UNLIM,
    mav2.MAV_CMD_DO_REPOSITION, mav2.MAV_CMD_DO_CHANGE_SPEED, mav2.MAV_CMD_DO_SET_HOME,
    mav2.MAV_CMD_DO_FLIGHTTERMINATION, mav2.MAV_CMD_DO_PAUSE_CONTINUE, mav2.MAV_CMD_DO_SET_MISSION_CURRENT,
    mav2.MAV_CMD_DO_JUMP, mav2.MAV_CMD_OVERRIDE_GOTO, mav2.MAV_CMD_CONDITION_YAW,
))
_SETPOINTS = frozenset(("SET_MODE", "SET_POSITION_TARGET_LOCAL_NED", "SET_POSITION_TARGET_GLOBAL_INT",
                        "SET_ATTITUDE_TARGET", "MANUAL_CONTROL", "RC_CHANNELS_OVERRIDE", "MISSION_COUNT",
                        "MISSION_ITEM", "MISSION_ITEM_INT", "MISSION_CLEAR_ALL", "MISSION_SET_CURRENT",
                        "MISSION_WRITE_PARTIAL_LIST", "SET_HOME_POSITION", "SET_GPS_GLOBAL_ORIGIN"))
# Commands whose first parameter is a message id.
_ID_COMMANDS = frozenset((mav2.MAV_CMD_REQUEST_MESSAGE, mav2.MAV_CMD_SET_MESSAGE_INTERVAL,
                          mav2.MAV_CMD_GET_MESSAGE_INTERVAL))
_MISSION_MESSAGES = frozenset(("MISSION_COUNT", "MISSION_ITEM", "MISSION_ITEM_INT", "MISSION_CLEAR_ALL",
                               "MISSION_SET_CURRENT", "MISSION_WRITE_PARTIAL_LIST"))


def _whole(x: float) -> int | None:
    """A command's float parameter as the integer it carries; None for NaN, infinities and values beyond
    int32 (a watcher's bytes are not trusted to be sane)."""
    return int(x) if math.isfinite(x) and abs(x) < 2**31 else None


def _name(enum: str, value: int) -> str:
    e = mav2.enums.get(enum, {}).get(value)
    return e.name if e is not None else str(value)


class WatcherPort:
    """Aircraft ``vehicle``'s watcher channel (a :class:`~harness.link.vehicle.VehicleLink`).

    emit(t_s, bytes): where its packets go (the ground's record). origin: (lat deg, lon deg, alt m) of
    the local frame. airframe: what its parameters show (None: the link's own only). control: obey
    what would change the flight. streams: send ``PORT_TELEMETRY`` at ``PORT_RATES_HZ``.
    """

    def __init__(self, vehicle, key: bytes | None, emit: Callable[[float, bytes], None],
                 origin: tuple[float, float, float], airframe: Airframe | None, control: bool, streams: bool) -> None:
        self.v = vehicle
        self.ep = Endpoint(vehicle.sysid, mav2.MAV_COMP_ID_AUTOPILOT1, WATCHER_LINK_ID_BASE + vehicle.index, key)
        self._emit = emit
        self.origin = origin
        self.alt_msl_m = None if airframe is None else float(airframe.altitude_msl_m)
        self.control = control
        self.schedule = TelemetrySchedule([period_us(hz if streams else 0.0) for hz in PORT_RATES_HZ],
                                          PORT_MESSAGE_IDS, PORT_GROUPS)
        setter = self._set_stream_param if control else None
        self.params = build_table(vehicle.sysid, vehicle.gcs_sysid, vehicle.schedule, setter, airframe)
        self.state = None  # the newest AircraftState the aircraft ticked with
        self._t_us = 0
        self._mission: list[MissionItem] | None = None  # the download in progress
        self.received: dict[str, int] = {}
        self.answered: dict[str, int] = {}
        self.refused: dict[str, int] = {}
        self.changes: list[dict] = []

    # ---- out -------------------------------------------------------------------------------------

    def send(self, t_s: float, msg) -> None:
        name = msg.get_type()
        self.answered[name] = self.answered.get(name, 0) + 1
        self._emit(t_s, self.ep.encode(t_s, msg))

    def tick(self, t_s: float, t_us: int, state) -> None:
        """Send the port's telemetry due at t_us (us of simulated time t_s, s)."""
        for k in self.schedule.due(t_us):
            msg = self._message(PORT_MESSAGE_IDS[k], t_s, state)
            if msg is not None:
                self.send(t_s, msg)

    def plan_changed(self, t_s: float) -> None:
        """The aircraft started flying a new plan: announce the new mission (MISSION_CURRENT)."""
        self.send(t_s, self._mission_current(t_s))

    def _mission_current(self, t_s: float):
        plan = self.v.plan
        if plan is None:
            return gm.mission_current(self.ep.mav, 0, 1)
        return gm.mission_current(self.ep.mav, gm.next_sample(plan, t_s) + 1, plan.positions_m.shape[0] + 1)

    def _message(self, msg_id: int, t_s: float, s):
        """A message by id, now; None if this aircraft has nothing to put in it yet (or never sends it)."""
        mav, plan = self.ep.mav, self.v.plan
        if msg_id == mav2.MAVLINK_MSG_ID_AUTOPILOT_VERSION:
            return gm.autopilot_version(mav, self.v.sysid, harness.__version__)
        if msg_id == mav2.MAVLINK_MSG_ID_HOME_POSITION:
            return gm.home_position(mav, t_s, self.origin)
        if msg_id == mav2.MAVLINK_MSG_ID_GPS_GLOBAL_ORIGIN:
            return gm.gps_global_origin(mav, t_s, self.origin)
        if msg_id == mav2.MAVLINK_MSG_ID_SYSTEM_TIME:
            return gm.system_time(mav, t_s)
        if msg_id == mav2.MAVLINK_MSG_ID_EXTENDED_SYS_STATE:
            return gm.extended_sys_state(mav)
        if msg_id == mav2.MAVLINK_MSG_ID_MISSION_CURRENT:
            return self._mission_current(t_s)
        if msg_id == mav2.MAVLINK_MSG_ID_HEARTBEAT:
            return codec.heartbeat(mav, self.v.armed, self.v.mode())
        if s is None:
            return None
        if msg_id == mav2.MAVLINK_MSG_ID_GPS_RAW_INT:
            return gm.gps_raw_int(mav, t_s, s)
        if msg_id == mav2.MAVLINK_MSG_ID_GLOBAL_POSITION_INT:
            return codec.global_position_int(mav, t_s, s)
        if msg_id == mav2.MAVLINK_MSG_ID_LOCAL_POSITION_NED:
            return codec.local_position_ned(mav, t_s, s)
        if msg_id == mav2.MAVLINK_MSG_ID_ATTITUDE:
            return codec.attitude(mav, t_s, s)
        if msg_id == mav2.MAVLINK_MSG_ID_VFR_HUD:
            return codec.vfr_hud(mav, s)
        if plan is None:
            return None
        if msg_id == mav2.MAVLINK_MSG_ID_POSITION_TARGET_GLOBAL_INT:
            return gm.position_target_global_int(mav, t_s, plan, self.origin, self.alt_msl_m)
        if msg_id == mav2.MAVLINK_MSG_ID_NAV_CONTROLLER_OUTPUT:
            return gm.nav_controller_output(mav, t_s, plan, s, self.alt_msl_m)
        return None

    # ---- in --------------------------------------------------------------------------------------

    def receive(self, t_s: float, data: bytes) -> None:
        """Handle one packet a watcher sent (already addressed to this aircraft or broadcast)."""
        m = self.ep.decode(t_s, data)
        if m is None:
            return
        self._t_us = int(round(t_s * 1e6))
        t = m._type
        self.received[t] = self.received.get(t, 0) + 1
        handler = _HANDLERS.get(t)
        if handler is not None:
            handler(self, t_s, m)
        elif t in _SETPOINTS:
            self._refuse(t)
            if t in _MISSION_MESSAGES:
                self._mission_ack(t_s, m, mav2.MAV_MISSION_DENIED)
            elif t == "SET_MODE":
                self._ack(t_s, m, mav2.MAV_CMD_DO_SET_MODE, mav2.MAV_RESULT_DENIED)

    def _for_me(self, m) -> bool:
        return m.target_system in (0, self.v.sysid) and getattr(m, "target_component", 0) in (0, self.ep.mav.srcComponent)

    def _refuse(self, what: str) -> None:
        self.refused[what] = self.refused.get(what, 0) + 1

    def _changed(self, t_s: float, m, what: str, value: float) -> None:
        """Log a change a watcher made to the flight: in the report, and in the tlog as a STATUSTEXT."""
        h = m._header
        src = f"{h.srcSystem}/{h.srcComponent}"
        self.changes.append({"t_s": t_s, "from": src, "what": what, "value": value})
        text = f"{src} set {what.split(':')[-1]}={value:g}"
        self.send(t_s, self.ep.mav.statustext_encode(mav2.MAV_SEVERITY_NOTICE, text.encode()[:50]))

    def _ack(self, t_s: float, m, command: int, result: int) -> None:
        h = m._header
        self.send(t_s, self.ep.mav.command_ack_encode(command, result, 0, 0, h.srcSystem, h.srcComponent))

    def _ping(self, t_s: float, m) -> None:
        if m.target_system == 0:  # a request (a reply to a ping of ours would name us)
            h = m._header
            self.send(t_s, self.ep.mav.ping_encode(m.time_usec, m.seq, h.srcSystem, h.srcComponent))

    def _timesync(self, t_s: float, m) -> None:
        if m.tc1 == 0:  # a request: answer with our clock (ns)
            self.send(t_s, self.ep.mav.timesync_encode(int(round(t_s * 1e9)), m.ts1))

    def _command(self, t_s: float, m) -> None:
        if not self._for_me(m):
            return
        cmd = m.command
        p1, p2 = _whole(m.param1), _whole(m.param2)
        if cmd in _ID_COMMANDS and (p1 is None or (cmd == mav2.MAV_CMD_SET_MESSAGE_INTERVAL and p2 is None)):
            self._ack(t_s, m, cmd, mav2.MAV_RESULT_DENIED)  # supported, but its parameters are not numbers
        elif cmd == mav2.MAV_CMD_REQUEST_MESSAGE:
            reply = self._message(p1, t_s, self.state)
            self._ack(t_s, m, cmd, mav2.MAV_RESULT_ACCEPTED if reply is not None else mav2.MAV_RESULT_UNSUPPORTED)
            if reply is not None:
                self.send(t_s, reply)
        elif cmd == mav2.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES:
            self._ack(t_s, m, cmd, mav2.MAV_RESULT_ACCEPTED)
            self.send(t_s, self._message(mav2.MAVLINK_MSG_ID_AUTOPILOT_VERSION, t_s, None))
        elif cmd == mav2.MAV_CMD_SET_MESSAGE_INTERVAL:
            self._ack(t_s, m, cmd, self._set_interval(t_s, m, p1, p2))
        elif cmd == mav2.MAV_CMD_GET_MESSAGE_INTERVAL:
            msg_id = p1
            sched = self.schedule if msg_id in PORT_MESSAGE_IDS else self.v.schedule
            self._ack(t_s, m, cmd, mav2.MAV_RESULT_ACCEPTED)
            self.send(t_s, self.ep.mav.message_interval_encode(msg_id, sched.message_interval_us(msg_id)))
        elif cmd in _FLIGHT_COMMANDS:
            self._refuse(f"COMMAND:{_name('MAV_CMD', cmd)}")
            self._ack(t_s, m, cmd, mav2.MAV_RESULT_DENIED)
        else:
            self._ack(t_s, m, cmd, mav2.MAV_RESULT_UNSUPPORTED)

    def _set_interval(self, t_s: float, m, msg_id: int, interval_us: int) -> int:
        if msg_id in PORT_MESSAGE_IDS:
            return self.schedule.set_message_interval(msg_id, interval_us, self._t_us)
        if msg_id not in self.v.schedule.message_ids:
            return mav2.MAV_RESULT_FAILED
        what = f"SET_MESSAGE_INTERVAL:{mav2.mavlink_map[msg_id].msgname}"
        if not self.control:
            self._refuse(what)
            return mav2.MAV_RESULT_DENIED
        result = self.v.schedule.set_message_interval(msg_id, interval_us, self._t_us)
        if result == mav2.MAV_RESULT_ACCEPTED:
            self._changed(t_s, m, what, float(interval_us))
        return result

    def _data_stream(self, t_s: float, m) -> None:
        if m.target_system not in (0, self.v.sysid) or m.start_stop not in (0, 1):
            return
        self.schedule.request_data_stream(m.req_stream_id, m.req_message_rate, m.start_stop, self._t_us)
        main = m.req_stream_id == mav2.MAV_DATA_STREAM_ALL or m.req_stream_id in self.v.schedule.groups
        if not main:
            return
        what = f"REQUEST_DATA_STREAM:{_name('MAV_DATA_STREAM', m.req_stream_id)}"
        if not self.control:
            self._refuse(what)
            return
        if self.v.schedule.request_data_stream(m.req_stream_id, m.req_message_rate, m.start_stop, self._t_us):
            self._changed(t_s, m, what, float(m.req_message_rate if m.start_stop else 0))

    # ---- parameters ----------------------------------------------------------------------------

    def _param_list(self, t_s: float, m) -> None:
        if self._for_me(m):
            for i in range(len(self.params)):
                self.send(t_s, self.params.value_message(self.ep.mav, i))

    def _param_read(self, t_s: float, m) -> None:
        if self._for_me(m):
            i = self.params.find(text_field(m.param_id), m.param_index)
            if i is not None:
                self.send(t_s, self.params.value_message(self.ep.mav, i))

    def _param_set(self, t_s: float, m) -> None:
        if not self._for_me(m):
            return
        name = text_field(m.param_id)
        i = self.params.find(name, -1)
        if i is None:
            return  # an unknown name gets no answer (as ArduPilot)
        p = self.params.params[i]
        value = float(m.param_value)
        if p.set is None or not 0.0 <= value <= MAX_RATE_HZ:
            self._refuse(f"PARAM_SET:{name}")
            if p.set is not None:
                text = f"{name}: 0..{MAX_RATE_HZ:g} Hz"
            else:
                text = f"{name}: needs link.watcher.control" if name.startswith("SR1_") else f"{name}: read-only"
            self.send(t_s, self.ep.mav.statustext_encode(mav2.MAV_SEVERITY_WARNING, text.encode()[:50]))
        else:
            p.set(value)
            self._changed(t_s, m, f"PARAM_SET:{name}", value)
        self.send(t_s, self.params.value_message(self.ep.mav, i))  # the value now, changed or not

    def _set_stream_param(self, stream: int, hz: float) -> None:
        self.v.schedule.request_data_stream(stream, hz, 1 if hz > 0 else 0, self._t_us)

    # ---- mission -------------------------------------------------------------------------------

    def _items(self, t_s: float) -> list[MissionItem]:
        plan = self.v.plan
        cur = 0 if plan is None else gm.next_sample(plan, t_s) + 1
        return plan_items(plan, self.origin, self.alt_msl_m, cur)

    def _mission_list(self, t_s: float, m) -> None:
        if not self._for_me(m):
            return
        h = m._header
        mtype = getattr(m, "mission_type", mav2.MAV_MISSION_TYPE_MISSION)
        if mtype == mav2.MAV_MISSION_TYPE_MISSION:
            self._mission = self._items(t_s)
            n = len(self._mission)
        else:
            n = 0  # no fence, no rally points
        self.send(t_s, self.ep.mav.mission_count_encode(h.srcSystem, h.srcComponent, n, mtype))

    def _mission_request(self, t_s: float, m) -> None:
        if not self._for_me(m):
            return
        h = m._header
        mtype = getattr(m, "mission_type", mav2.MAV_MISSION_TYPE_MISSION)
        items = self._mission if self._mission is not None else self._items(t_s)
        if mtype != mav2.MAV_MISSION_TYPE_MISSION or not 0 <= m.seq < len(items):
            self._mission_ack(t_s, m, mav2.MAV_MISSION_INVALID_SEQUENCE)
            return
        self.send(t_s, item_message(self.ep.mav, items[m.seq], h.srcSystem, h.srcComponent))

    def _mission_done(self, t_s: float, m) -> None:
        if self._for_me(m):
            self._mission = None

    def _mission_ack(self, t_s: float, m, result: int) -> None:
        h = m._header
        mtype = getattr(m, "mission_type", mav2.MAV_MISSION_TYPE_MISSION)
        self.send(t_s, self.ep.mav.mission_ack_encode(h.srcSystem, h.srcComponent, result, mtype))

    # ---- report --------------------------------------------------------------------------------

    def stats(self) -> dict:
        return {"received": dict(sorted(self.received.items())), "answered": dict(sorted(self.answered.items())),
                "refused": dict(sorted(self.refused.items())), "changes": list(self.changes),
                "rates": self.schedule.rates_hz(PORT_TELEMETRY), "rx": self.ep.rx.as_dict()}


_HANDLERS = {
    "PING": WatcherPort._ping,
    "TIMESYNC": WatcherPort._timesync,
    "COMMAND_LONG": WatcherPort._command,
    "COMMAND_INT": WatcherPort._command,
    "REQUEST_DATA_STREAM": WatcherPort._data_stream,
    "PARAM_REQUEST_LIST": WatcherPort._param_list,
    "PARAM_REQUEST_READ": WatcherPort._param_read,
    "PARAM_SET": WatcherPort._param_set,
    "MISSION_REQUEST_LIST": WatcherPort._mission_list,
    "MISSION_REQUEST_INT": WatcherPort._mission_request,
    "MISSION_REQUEST": WatcherPort._mission_request,
    "MISSION_ACK": WatcherPort._mission_done,
}
