"""The ground station's side of one aircraft's link: what it decodes, and the plans it sends.

The ground's picture of an aircraft comes only from decoded bytes: GLOBAL_POSITION_INT (1e-7 deg, mm,
cm/s) converted to local ENU with pymap3d, as a GCS map does. Plans go down as the standard
SET_POSITION_TARGET_LOCAL_NED (the plan's reference now) plus the whole plan as HARNESS_PLAN_CHUNK
messages; the aircraft's echo of a plan is the acknowledgement, and until it is heard the chunks are
sent again every :data:`PLAN_RETRY_S` (a stop-and-wait ARQ).
"""
from __future__ import annotations

import math

from harness.link import codec
from harness.link import mavlink_dialect as mav2
from harness.link.endpoint import VERIFIED, Endpoint
from harness.link.transport import G2V, Channel, Transport
from harness.link.vehicle import COORD_NAME, text_field
from planners.contract import Plan

GCS_COMPONENT = mav2.MAV_COMP_ID_MISSIONPLANNER
# One second is longer than a round trip on a telemetry radio and short against a planner step of
# several seconds.
PLAN_RETRY_S = 1.0
# Messages the ground unpacks; it checks CRC and signature of every other one without unpacking it.
GROUND_DECODES = frozenset((mav2.MAVLINK_MSG_ID_HEARTBEAT, mav2.MAVLINK_MSG_ID_GLOBAL_POSITION_INT,
                            mav2.MAVLINK_MSG_ID_HARNESS_PLAN_CHUNK, mav2.MAVLINK_MSG_ID_NAMED_VALUE_FLOAT))


class GroundLink:
    """The ground station's endpoint on aircraft ``index``'s link (link id = index when signing)."""

    def __init__(self, gcs_sysid: int, index: int, aircraft_id: str, vehicle_sysid: int, key: bytes | None,
                 origin: tuple[float, float, float], transport: Transport) -> None:
        self.index = index
        self.vehicle_sysid = vehicle_sysid
        # One transmitter on this radio link, the aircraft: every signed packet must carry its link id.
        self.ep = Endpoint(gcs_sysid, GCS_COMPONENT, index, key, default_link=index)
        self.up = Channel(index, G2V)
        self._transport = transport
        self._origin = origin
        # The newest GLOBAL_POSITION_INT and its time (s); decoded to a Fix only when read (the planner
        # reads one fix per step, the aircraft sends five a second, and the ENU conversion is the cost).
        self._fix_msg = None
        self._fix_t_s = -math.inf
        self._fix: codec.Fix | None = None
        self.heard: Plan | None = None
        self.heard_id: int | None = None
        self.assembler = codec.PlanAssembler(aircraft_id)
        self.plans_heard = 0
        self.last_heartbeat = None
        self.plan_id_sent: int | None = None
        self.plans_sent = 0
        self.plan_sent: Plan | None = None
        self.retry_at_s = math.inf  # next retransmission of the unacknowledged plan
        self.plan_retries = 0
        self.coord: tuple[float, float] | None = None  # newest (t_sent, value) heard from this aircraft
        self.coord_heard = 0
        self.coord_forwarded = 0

    @property
    def fix(self) -> codec.Fix | None:
        """The newest position fix heard (local ENU), or None before the first."""
        if self._fix is None and self._fix_msg is not None:
            self._fix = codec.decode_global_position_int(self._fix_msg, *self._origin)
        return self._fix

    def encode(self, t_s: float, msg) -> bytes:
        return self.ep.encode(t_s, msg)

    def heartbeat(self, t_s: float) -> bytes:
        return self.encode(t_s, self.ep.mav.heartbeat_encode(mav2.MAV_TYPE_GCS, mav2.MAV_AUTOPILOT_INVALID, 0, 0,
                                                             mav2.MAV_STATE_ACTIVE))

    def plan_messages(self, t_s: float, plan: Plan) -> tuple[int, list]:
        """The next plan id and the messages that carry ``plan`` (checked: raises on a bad plan)."""
        pid = 0 if self.plan_id_sent is None else (self.plan_id_sent + 1) & 0xFFFF
        mav = self.ep.mav
        msgs = [codec.setpoint(mav, t_s, self.vehicle_sysid, plan)]
        msgs += codec.plan_chunks(mav, plan, pid, self.vehicle_sysid, self.vehicle_sysid)
        return pid, msgs

    def plan_sent_now(self, t_s: float, pid: int, plan: Plan) -> None:
        self.plan_id_sent, self.plan_sent = pid, plan
        self.plans_sent += 1
        self.retry_at_s = t_s + PLAN_RETRY_S

    def acknowledged(self) -> bool:
        return self.heard_id == self.plan_id_sent

    def retransmission(self, t_s: float) -> list[bytes]:
        """The unacknowledged plan's chunks again if its retry is due at t_s (s), else nothing."""
        if self.acknowledged():
            self.retry_at_s = math.inf
            return []
        if t_s < self.retry_at_s:
            return []
        self.plan_retries += 1
        self.retry_at_s = t_s + PLAN_RETRY_S
        mav = self.ep.mav
        return [self.encode(t_s, msg) for msg in
                codec.plan_chunks(mav, self.plan_sent, self.plan_id_sent, self.vehicle_sysid, self.vehicle_sysid)]

    def receive(self, t_s: float, data: bytes) -> tuple[str | None, int | None]:
        """Handle one packet from the aircraft at t_s (s). Returns (what to route, plan id heard):
        ``"coordination"`` when the packet is a coordination value to pass on to the other aircraft."""
        full = len(data) < 10 or data[0] != 0xFD or (data[7] | data[8] << 8 | data[9] << 16) in GROUND_DECODES
        m = self.ep.decode(t_s, data, full)
        if m is None or m is VERIFIED:
            return None, None
        if m._header.srcSystem != self.vehicle_sysid:
            self.ep.rx.not_for_me += 1
            return None, None
        t = m._type
        if t == "GLOBAL_POSITION_INT":
            fix_t = m.time_boot_ms * 1e-3
            if fix_t > self._fix_t_s:  # late or duplicated fixes never replace newer ones
                self._fix_msg, self._fix_t_s, self._fix = m, fix_t, None
        elif t == "HARNESS_PLAN_CHUNK":
            if m.plan_system != self.vehicle_sysid:
                return None, None
            done = self.assembler.add(m)
            if done is not None and codec.plan_id_newer(done[0], self.heard_id):
                self.heard_id, self.heard = done
                self.plans_heard += 1
                return None, self.heard_id
        elif t == "HEARTBEAT":
            self.last_heartbeat = (t_s, m.base_mode, m.custom_mode)
        elif t == "NAMED_VALUE_FLOAT" and text_field(m.name) == COORD_NAME:
            self.coord_heard += 1
            t_sent = m.time_boot_ms * 1e-3
            if self.coord is None or t_sent >= self.coord[0]:
                self.coord = (t_sent, float(m.value))
            return "coordination", None
        return None, None
