"""Stream-rate requests answered as ArduPilot does: REQUEST_DATA_STREAM changes a stream group's rate,
MAV_CMD_SET_MESSAGE_INTERVAL one message's, and every COMMAND_LONG gets a COMMAND_ACK. Rates are
measured in the ground's tlog (real bytes), not read back from the schedule."""
from __future__ import annotations

import numpy as np
import pytest

from harness.link import DEFAULT_GCS_SYSTEM_ID, codec
from harness.link import mavlink_dialect as mav2
from harness.link.endpoint import Endpoint
from harness.link.link_bench import straight_states
from tests.link.test_link import DT, ORIGIN, make, tlog_packets

GCS = DEFAULT_GCS_SYSTEM_ID


class Commander:
    """A GCS-side transmitter (the configured GCS id, unsigned link) putting requests on A1's uplink."""

    def __init__(self, net) -> None:
        self.net = net
        self.ep = Endpoint(GCS, mav2.MAV_COMP_ID_MISSIONPLANNER, 0, None)

    def send(self, t_s: float, build) -> None:
        self.net.inject(t_s, "A1", self.ep.encode(t_s, build(self.ep.mav)))

    def stream(self, t_s: float, stream_id: int, hz: int, start_stop: int = 1) -> None:
        self.send(t_s, lambda m: m.request_data_stream_encode(1, 1, stream_id, hz, start_stop))

    def command(self, t_s: float, command: int, p1: float = 0.0, p2: float = 0.0) -> None:
        self.send(t_s, lambda m: m.command_long_encode(1, 1, command, 0, p1, p2, 0, 0, 0, 0, 0))


def _tick(net, t0: float, t1: float) -> None:
    times = np.arange(int(round(t0 / DT)), int(round(t1 / DT))) * DT
    states = straight_states(ORIGIN, 0, times)
    for k, t in enumerate(times):
        net.vehicle_tick(float(t), "A1", states[k])
        net.advance(float(t))


def _decoded(tmp_path):
    m = mav2.MAVLink(None)
    return [(usec, m.decode(bytearray(p))) for usec, p in tlog_packets(tmp_path / "link.tlog")]


def _counts(msgs, t0: float, t1: float) -> dict[str, int]:
    """Messages aircraft 1 sent with stamps in [t0, t1) s."""
    lo, hi = codec.tlog_usec(t0), codec.tlog_usec(t1)
    out: dict[str, int] = {}
    for usec, msg in msgs:
        if lo <= usec < hi and msg.get_srcSystem() == 1:
            out[msg.get_type()] = out.get(msg.get_type(), 0) + 1
    return out


def test_request_data_stream_sets_ardupilots_stream_groups(tmp_path):
    net = make(tmp_path, ids=("A1",))
    c = Commander(net)
    _tick(net, 0.0, 10.0)
    c.stream(10.0, mav2.MAV_DATA_STREAM_POSITION, 2)  # GLOBAL_POSITION_INT + LOCAL_POSITION_NED
    c.stream(10.0, mav2.MAV_DATA_STREAM_EXTRA1, 0, start_stop=0)  # ATTITUDE off
    c.stream(10.0, mav2.MAV_DATA_STREAM_EXTRA2, 9, start_stop=2)  # start_stop 2: ignored, as ArduPilot does
    c.stream(10.0, mav2.MAV_DATA_STREAM_RAW_SENSORS, 50)  # a group these aircraft send nothing of
    _tick(net, 10.0, 20.0)
    c.stream(20.0, mav2.MAV_DATA_STREAM_ALL, 0)  # 0 Hz: everything but HEARTBEAT stops
    _tick(net, 20.0, 30.0)
    net.close()
    msgs = _decoded(tmp_path)
    # A request arriving at t acts from the next tick (the tick at t sent its telemetry first), and a
    # changed rate counts from the last message sent: GLOBAL_POSITION_INT at 10.0, then 10.5 .. 20.0.
    assert _counts(msgs, 0.0, 10.0) == {"HEARTBEAT": 10, "SYS_STATUS": 10, "GLOBAL_POSITION_INT": 50,
                                        "LOCAL_POSITION_NED": 50, "ATTITUDE": 100, "VFR_HUD": 40}
    assert _counts(msgs, 10.0 + DT, 20.0 + DT) == {"HEARTBEAT": 10, "SYS_STATUS": 10, "GLOBAL_POSITION_INT": 20,
                                                   "LOCAL_POSITION_NED": 20, "VFR_HUD": 40}
    assert _counts(msgs, 20.0 + DT, 30.0) == {"HEARTBEAT": 9}
    assert net.stats()["streams"]["A1"]["requests"] == 5


def _acks(msgs, t_s: float):
    return [(m.command, m.result, m.target_system) for usec, m in msgs
            if m.get_type() == "COMMAND_ACK" and usec == codec.tlog_usec(t_s)]


def test_set_message_interval_is_acknowledged_and_changes_one_message(tmp_path):
    net = make(tmp_path, ids=("A1",))
    c = Commander(net)
    _tick(net, 0.0, 5.0)
    c.command(5.0, mav2.MAV_CMD_SET_MESSAGE_INTERVAL, mav2.MAVLINK_MSG_ID_ATTITUDE, 500_000)  # 2 Hz
    c.command(5.0, mav2.MAV_CMD_SET_MESSAGE_INTERVAL, mav2.MAVLINK_MSG_ID_VFR_HUD, -1)  # off
    c.command(5.0, mav2.MAV_CMD_SET_MESSAGE_INTERVAL, mav2.MAVLINK_MSG_ID_RAW_IMU, 100_000)  # not sent here
    c.command(5.0, mav2.MAV_CMD_GET_MESSAGE_INTERVAL, mav2.MAVLINK_MSG_ID_ATTITUDE)
    c.command(5.0, mav2.MAV_CMD_DO_SET_MODE, 1, 15)  # not a command these aircraft take
    _tick(net, 5.0, 15.0)
    c.command(15.0, mav2.MAV_CMD_SET_MESSAGE_INTERVAL, mav2.MAVLINK_MSG_ID_ATTITUDE, 0)  # back to the scenario's
    c.command(15.0, mav2.MAV_CMD_SET_MESSAGE_INTERVAL, mav2.MAVLINK_MSG_ID_HEARTBEAT, 10)  # clamped to 1 ms
    _tick(net, 15.0, 20.0)
    rates = net.vehicle_rates("A1")
    net.close()
    msgs = _decoded(tmp_path)
    assert _acks(msgs, 5.0) == [
        (mav2.MAV_CMD_SET_MESSAGE_INTERVAL, mav2.MAV_RESULT_ACCEPTED, GCS),
        (mav2.MAV_CMD_SET_MESSAGE_INTERVAL, mav2.MAV_RESULT_ACCEPTED, GCS),
        (mav2.MAV_CMD_SET_MESSAGE_INTERVAL, mav2.MAV_RESULT_FAILED, GCS),
        (mav2.MAV_CMD_GET_MESSAGE_INTERVAL, mav2.MAV_RESULT_ACCEPTED, GCS),
        (mav2.MAV_CMD_DO_SET_MODE, mav2.MAV_RESULT_UNSUPPORTED, GCS)]
    (mi,) = [m for _, m in msgs if m.get_type() == "MESSAGE_INTERVAL"]
    assert (mi.message_id, mi.interval_us) == (mav2.MAVLINK_MSG_ID_ATTITUDE, 500_000)
    n = _counts(msgs, 5.0 + DT, 15.0 + DT)  # ATTITUDE at 5.5 .. 15.0, every 0.5 s after the one at 5.0
    assert n["ATTITUDE"] == 20 and "VFR_HUD" not in n and n["GLOBAL_POSITION_INT"] == 50
    assert _counts(msgs, 15.0 + DT, 20.0)["ATTITUDE"] == 49  # 10 Hz again from 15.1 s
    assert rates["heartbeat_hz"] == pytest.approx(1000.0)  # 1 ms: once per 25 ms tick at most
    assert _counts(msgs, 16.0, 20.0)["HEARTBEAT"] == 160
