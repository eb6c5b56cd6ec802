"""What an aircraft sends when: its telemetry schedule, and rate requests answered as ArduPilot does.

The schedule starts from the scenario's ``link.rates``. A ground station may change it, with the two
requests ground stations send (MAVProxy sends both on connecting):

- REQUEST_DATA_STREAM (66, deprecated but what MAVProxy and Mission Planner send) sets the rate of a
  stream *group*. The groups are ArduPlane's: EXTENDED_STATUS holds SYS_STATUS, POSITION holds
  GLOBAL_POSITION_INT and LOCAL_POSITION_NED, EXTRA1 holds ATTITUDE, EXTRA2 holds VFR_HUD;
  MAV_DATA_STREAM_ALL sets every group. HEARTBEAT is in no group. ``start_stop`` 0 stops the group,
  1 starts it at ``req_message_rate`` Hz (0 Hz also stops), anything else is ignored. ArduPilot sends
  no reply, and neither does this.
- COMMAND_LONG MAV_CMD_SET_MESSAGE_INTERVAL (511) sets one message's interval: param1 the message id,
  param2 the interval in us (0: back to the configured rate, -1: stop; below 1 ms is 1 ms, above 60 s
  is 60 s, as ArduPilot clamps). A message this aircraft does not send is MAV_RESULT_FAILED.
  MAV_CMD_GET_MESSAGE_INTERVAL (510) answers MESSAGE_INTERVAL (interval_us -1 when off, 0 when the
  message is not sent at all). Both are acknowledged with COMMAND_ACK, as every COMMAND_LONG is.

A changed rate counts from the last message sent (one new period after it); a message that was off
is sent at the next tick.
"""
from __future__ import annotations

import math
from types import MappingProxyType

from harness.link import mavlink_dialect as mav2
from harness.link.settings import TELEMETRY

# Message id of each scheduled telemetry message, in TELEMETRY's order.
MESSAGE_IDS = (mav2.MAVLINK_MSG_ID_HEARTBEAT, mav2.MAVLINK_MSG_ID_SYS_STATUS, mav2.MAVLINK_MSG_ID_GLOBAL_POSITION_INT,
               mav2.MAVLINK_MSG_ID_LOCAL_POSITION_NED, mav2.MAVLINK_MSG_ID_ATTITUDE, mav2.MAVLINK_MSG_ID_VFR_HUD)
assert len(MESSAGE_IDS) == len(TELEMETRY)
# ArduPlane's stream groups (GCS_Mavlink.cpp STREAM_*_msgs), restricted to what these aircraft send.
STREAM_GROUPS = MappingProxyType({
    mav2.MAV_DATA_STREAM_EXTENDED_STATUS: ("sys_status",),
    mav2.MAV_DATA_STREAM_POSITION: ("global_position_int", "local_position_ned"),
    mav2.MAV_DATA_STREAM_EXTRA1: ("attitude",),
    mav2.MAV_DATA_STREAM_EXTRA2: ("vfr_hud",),
})
# The same groups as indices into TELEMETRY.
_MAIN_GROUPS = MappingProxyType({sid: tuple(TELEMETRY.index(n) for n in names) for sid, names in STREAM_GROUPS.items()})
# ArduPilot's bounds on a requested interval (GCS_MAVLINK::set_message_interval), us.
MIN_INTERVAL_US = 1_000
MAX_INTERVAL_US = 60_000_000


def period_us(hz: float) -> int:
    """Period (us) of a rate (Hz); 0 means off."""
    return int(round(1e6 / hz)) if hz > 0 else 0


class TelemetrySchedule:
    """Integer-microsecond schedule of telemetry messages (the main link's: index k follows ``TELEMETRY``).

    A message is due at the first tick at or after its due time; the next due time advances by whole
    periods, so the mean rate is exact whatever the tick rate, and a caller ticking slower than a rate
    skips rather than bursts.

    message_ids: the MAVLink id of message k (default: the main link's ``MESSAGE_IDS``); groups: the
    REQUEST_DATA_STREAM stream id -> the indices it sets (default: ArduPlane's groups of ``TELEMETRY``).
    """

    __slots__ = ("default_us", "period_us", "next_us", "next_due_us", "message_ids", "groups")

    def __init__(self, periods_us: list[int], message_ids: tuple[int, ...] = MESSAGE_IDS,
                 groups=_MAIN_GROUPS) -> None:
        if len(message_ids) != len(periods_us):
            raise ValueError("TelemetrySchedule: one message id per period")
        self.message_ids = tuple(message_ids)
        self.groups = groups
        self.default_us = list(periods_us)  # from the scenario: what interval 0 goes back to
        self.period_us = list(periods_us)  # 0 = off
        self.next_us = [0 if p > 0 else math.inf for p in periods_us]
        self.next_due_us = min(self.next_us)

    def due(self, t_us: int) -> list[int]:
        """Indices of the messages due at t_us (us), advancing their next due times."""
        out = []
        nxt, per = self.next_us, self.period_us
        for k in range(len(nxt)):
            if t_us < nxt[k]:
                continue
            out.append(k)
            n = nxt[k] + per[k]
            if n <= t_us:  # the caller ticks slower than this rate: skip, never burst
                n = t_us + per[k] - (t_us - nxt[k]) % per[k]
            nxt[k] = n
        self.next_due_us = min(nxt)
        return out

    def set_period(self, k: int, period: int, t_us: int) -> None:
        """Message k every ``period`` us (0: off) from t_us (us) on: the next one is a new period after
        the last one sent (due at once if that is past), or now for a message that was off."""
        old = self.period_us[k]
        self.period_us[k] = period
        if period <= 0:
            self.next_us[k] = math.inf
        elif old <= 0:
            self.next_us[k] = t_us
        else:
            self.next_us[k] = self.next_us[k] - old + period
        self.next_due_us = min(self.next_us)

    def request_data_stream(self, stream_id: int, rate_hz: int, start_stop: int, t_us: int) -> bool:
        """REQUEST_DATA_STREAM as ArduPilot handles it; True if the schedule changed."""
        if start_stop not in (0, 1):
            return False
        hz = rate_hz if start_stop == 1 else 0
        if stream_id == mav2.MAV_DATA_STREAM_ALL:
            ks = [k for group in self.groups.values() for k in group]
        else:
            ks = list(self.groups.get(stream_id, ()))
        for k in ks:
            self.set_period(k, period_us(hz), t_us)
        return bool(ks)

    def set_message_interval(self, msg_id: int, interval_us: int, t_us: int) -> int:
        """MAV_CMD_SET_MESSAGE_INTERVAL as ArduPilot handles it; returns the MAV_RESULT."""
        if msg_id not in self.message_ids:
            return mav2.MAV_RESULT_FAILED
        k = self.message_ids.index(msg_id)
        if interval_us == 0:
            period = self.default_us[k]
        elif interval_us == -1:
            period = 0
        elif interval_us < -1:
            return mav2.MAV_RESULT_DENIED
        else:
            period = min(max(interval_us, MIN_INTERVAL_US), MAX_INTERVAL_US)
        self.set_period(k, period, t_us)
        return mav2.MAV_RESULT_ACCEPTED

    def message_interval_us(self, msg_id: int) -> int:
        """MESSAGE_INTERVAL.interval_us: the period (us), -1 when off, 0 for a message never sent."""
        if msg_id not in self.message_ids:
            return 0
        p = self.period_us[self.message_ids.index(msg_id)]
        return p if p > 0 else -1

    def rates_hz(self, names: tuple[str, ...] = TELEMETRY) -> dict[str, float]:
        """Current rate of each message (Hz), for the report; ``names`` of the messages in order."""
        return {f"{name}_hz": (1e6 / p if p > 0 else 0.0) for name, p in zip(names, self.period_us)}
