"""The link's trust model: commands only from the configured GCS system id, signed packets bound to
their link, and a mirror socket that listens on loopback only."""
from __future__ import annotations

import socket
import time

import numpy as np
import pytest

from harness.link import DEFAULT_GCS_SYSTEM_ID, G2V, V2G, MavLinkNetwork, codec
from harness.link import mavlink_dialect as mav2
from harness.link.endpoint import Endpoint
from harness.link.link_bench import straight_plan
from harness.scenario.model import Link
from tests.link.test_link import KEY, ORIGIN, fly, make, tlog_packets

GCS = DEFAULT_GCS_SYSTEM_ID


def _gcs_packet(t_s: float, build, sysid: int = GCS, link_id: int = 0, key: bytes | None = None) -> bytes:
    """Bytes of one message from a transmitter with ``sysid`` (the GCS by default), signed on
    ``link_id`` with ``key`` (unsigned if None)."""
    ep = Endpoint(sysid, mav2.MAV_COMP_ID_MISSIONPLANNER, link_id, key)
    return ep.encode(t_s, build(ep.mav))


def _all_streams(rate_hz: int, target: int = 0):
    return lambda m: m.request_data_stream_encode(target, 0, mav2.MAV_DATA_STREAM_ALL, rate_hz, 1)


# ---- SYSID_MYGCS: commands only from the configured ground station ------------------------------------

def test_without_signing_only_the_gcs_system_id_is_obeyed():
    ids = ("A1", "A2")
    net = make(ids=ids)
    fly(net, ids, 1.0, plan_every_s=None)
    before = net.vehicle_rates("A1")
    # MAVProxy's and QGroundControl's default id, and an arbitrary one: dropped and counted.
    for src in (255, 77):
        net.inject(1.0, "A1", _gcs_packet(1.0, _all_streams(1), sysid=src))
        net.inject(1.0, "A1", _gcs_packet(1.0, lambda m: codec.setpoint(m, 1.0, 1, straight_plan("A1", 0, 1.0)), sysid=src))
    net.advance(1.0)
    assert net.vehicle_rates("A1") == before
    assert net.vehicle_setpoint("A1") is None
    c = net.stats()[G2V]["A1"]
    assert c["rejected_sysid"] == 4 and c["received"] > 4  # accepted by the CRC, rejected by policy
    assert net.stats()["signing"]["commands_rejected"]["rejected_sysid"] == 4
    # The same request from the configured GCS id is obeyed: the check is on the id, not the message.
    net.inject(1.1, "A1", _gcs_packet(1.1, _all_streams(1)))
    net.advance(1.1)
    assert net.vehicle_rates("A1")["global_position_int_hz"] == 1.0 != before["global_position_int_hz"]
    assert net.stats()[G2V]["A1"]["rejected_sysid"] == 4


def test_coordination_from_another_aircraft_is_accepted_but_not_from_a_stranger():
    ids = ("A1", "A2")
    net = make(ids=ids)
    stranger = mav2.MAVLink(None, 77, mav2.MAV_COMP_ID_AUTOPILOT1)
    net.inject(2.0, "A2", codec.pack(stranger, stranger.named_value_float_encode(2000, b"ARR_T", 1.0)))
    net.send_coordination(2.0, {"A1": 90.0})
    net.advance(2.0)
    assert net.take_coordination() == [(2.0, "A1", "A2", 90.0)]
    assert net.stats()[G2V]["A2"]["rejected_sysid"] == 1


# ---- signed packets are bound to their link ----------------------------------------------------------

def test_a_signed_command_copied_to_another_aircrafts_link_is_rejected():
    ids = ("A1", "A2", "A3")
    key = bytes.fromhex(KEY)
    net = make(ids=ids, signing={"key_hex": KEY})
    fly(net, ids, 2.0, plan_every_s=None)
    default = net.vehicle_rates("A2")
    # A genuine GCS command on A1's link (link id 0, right key, fresh timestamp), addressed to every
    # aircraft (target 0) so whoever accepts it acts on it.
    # Its timestamp is just newer than the GCS's heartbeat of 2.0 s on that link.
    pkt = _gcs_packet(2.01, _all_streams(2), link_id=0, key=key)
    net.inject(2.0, "A1", pkt)
    net.inject(2.0, "A2", pkt)  # recorded on A1's link, replayed on A2's
    net.advance(2.0)
    assert net.vehicle_rates("A1")["attitude_hz"] == 2.0  # the genuine one is obeyed
    assert net.vehicle_rates("A2") == default  # the copy is not, although key and timestamp are good
    c = net.stats()[G2V]["A2"]
    assert c["rejected_wrong_link"] == 1 and c["rejected_replayed"] == 0
    assert net.stats()["signing"]["commands_rejected"]["rejected_wrong_link"] == 1
    # The receiver's replay window is untouched: A2's own genuine traffic still gets through.
    net.inject(2.1, "A2", _gcs_packet(2.11, _all_streams(4), link_id=1, key=key))
    net.advance(2.1)
    assert net.vehicle_rates("A2")["attitude_hz"] == 4.0


def test_a_signed_telemetry_packet_copied_to_another_link_is_rejected_by_the_ground(tmp_path):
    ids = ("A1", "A2")
    net = make(tmp_path, ids=ids, signing={"key_hex": KEY})
    fly(net, ids, 2.0, plan_every_s=None)
    net._record.flush(2.0, to_disk=True)
    m = mav2.MAVLink(None)
    a1_fix = [p for _, p in tlog_packets(tmp_path / "link.tlog.partial")
              if p[5] == 1 and m.decode(bytearray(p)).get_type() == "GLOBAL_POSITION_INT"][-1]
    before = net.stats()[V2G]["A2"]
    net.inject(2.0, "A2", a1_fix, direction=V2G)
    net.advance(2.0)
    after = net.stats()[V2G]["A2"]
    assert after["rejected_wrong_link"] == before["rejected_wrong_link"] + 1
    assert after["received"] == before["received"]  # not accepted (then set aside as not_for_me)
    # Routed coordination keeps its sender's link id and is still accepted on every other link.
    net.send_coordination(2.5, {"A1": 50.0})
    net.advance(2.5)
    assert net.take_coordination() == [(2.5, "A1", "A2", 50.0)]


# ---- the live mirror -----------------------------------------------------------------------------------

def _listener():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    s.settimeout(5.0)
    return s


@pytest.mark.parametrize("route", [False, True])
@pytest.mark.parametrize("watcher_sysid", [GCS, 255])
def test_mirror_binds_loopback_and_reads_the_watcher(route, watcher_sysid):
    gcs_station = _listener()
    port = gcs_station.getsockname()[1]
    ids = ("A1",)
    net = MavLinkNetwork(Link(gcs_system_id=GCS), list(ids), ORIGIN, np.random.default_rng(0), None,
                         mirror=f"udpout:127.0.0.1:{port}", route_watcher=route)
    try:
        assert net._mirror.local_address[0] == "127.0.0.1"  # never 0.0.0.0
        fly(net, ids, 1.0, plan_every_s=None)
        data, peer = gcs_station.recvfrom(65535)
        assert peer == net._mirror.local_address and data[0] == 0xFD
        # The watcher answers (as MAVProxy does on connecting): a heartbeat and a stream request.
        w = mav2.MAVLink(None, watcher_sysid, mav2.MAV_COMP_ID_MISSIONPLANNER)
        gcs_station.sendto(codec.pack(w, w.heartbeat_encode(mav2.MAV_TYPE_GCS, mav2.MAV_AUTOPILOT_INVALID, 0, 0, 0)), peer)
        gcs_station.sendto(codec.pack(w, w.request_data_stream_encode(1, 1, mav2.MAV_DATA_STREAM_ALL, 2, 1)), peer)
        # A third party on the same machine is not the connected peer: never read.
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as other:
            other.sendto(codec.pack(w, w.request_data_stream_encode(1, 1, mav2.MAV_DATA_STREAM_ALL, 7, 1)), peer)
        time.sleep(0.2)  # loopback delivery
        fly(net, ids, 2.0, plan_every_s=None, t_start_s=1.025)
        s = net.stats()
        assert s["mirror"]["from_watcher"] == {"HEARTBEAT": 1, "REQUEST_DATA_STREAM": 1}
        # Routed to the watcher port, never to the main channel: even a watcher with the harness's own
        # system id cannot change the rates the planner reads (link.watcher.control is off).
        assert net.vehicle_rates("A1")["attitude_hz"] == 10.0
        assert s["mirror"]["routed_to_aircraft"] == (2 if route else 0)
        port = s["watcher"]["aircraft"]["A1"]
        assert port["refused"] == ({"REQUEST_DATA_STREAM:MAV_DATA_STREAM_ALL": 1} if route else {})
        assert port["rates"]["gps_raw_int_hz"] == (2.0 if route else 1.0)  # the port's own streams: the watcher's
        assert s[G2V]["A1"]["rejected_sysid"] == 0 and s[G2V]["A1"]["received"] > 0
    finally:
        net.close()
        gcs_station.close()


def test_mirror_to_a_remote_host_is_not_bound_to_every_interface():
    # A documentation address (TEST-NET-1): the route to it picks one local address, never 0.0.0.0.
    try:
        net = MavLinkNetwork(Link(), ["A1"], ORIGIN, np.random.default_rng(0), None, mirror="udpout:192.0.2.1:14550")
    except ValueError as exc:
        pytest.skip(f"no route to a remote address here: {exc}")
    try:
        assert net._mirror.local_address[0] not in ("0.0.0.0", "")
    finally:
        net.close()
