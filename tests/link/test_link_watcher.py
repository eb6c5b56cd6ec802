"""A ground station on the live mirror, in pymavlink bytes: every request a GCS makes of a fixed-wing
autopilot gets its answer from the aircraft's watcher port, what would change the flight is refused
(and changes nothing: the run is the same with or without a watcher), and is obeyed and logged only
with ``link.watcher.control``."""
from __future__ import annotations

import re
import shutil
import socket
import subprocess
import sys
import time

import numpy as np
import pymap3d
import pytest

import harness
from aircraft.autopilot import DEFAULT_GAINS
from aircraft.profile import load_profile
from harness.link import G2V, V2G, MavLinkNetwork, codec, validate_link_settings
from harness.link import gcs_messages as gm
from harness.link import mavlink_dialect as mav2
from harness.link.gcs_params import Airframe
from harness.scenario.model import Link
from tests.link.test_link import ORIGIN, fly, tlog_packets

IDS = ("A1", "A2")
ALT_MSL = 1000.0
ORIGIN3 = (ORIGIN.lat_deg, ORIGIN.lon_deg, ORIGIN.alt_m)


class Watcher:
    """A ground station listening where the mirror sends (``udpin``), with MAVSDK's default identity."""

    def __init__(self, sysid: int = 245, compid: int = mav2.MAV_COMP_ID_MISSIONPLANNER) -> None:
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.setblocking(False)
        self.mav = mav2.MAVLink(None, sysid, compid)
        self._parser = mav2.MAVLink(None)
        self._parser.robust_parsing = True
        self.peer = None
        self.heard: list = []

    @property
    def spec(self) -> str:
        return f"udpout:127.0.0.1:{self.sock.getsockname()[1]}"

    def send(self, *builds) -> None:
        for build in builds:
            self.sock.sendto(codec.pack(self.mav, build(self.mav)), self.peer)
        time.sleep(0.05)  # loopback delivery before the network's next poll

    def read(self) -> list:
        """Every message received since the last call."""
        out = []
        while True:
            try:
                data = self.sock.recv(65535)
            except BlockingIOError:
                break
            out += self._parser.parse_buffer(data) or []
        return out

    def take(self) -> list:
        """What was heard since the last take (waiting for the last datagrams on loopback)."""
        time.sleep(0.05)
        out, self.heard = self.heard + self.read(), []
        return out

    def close(self) -> None:
        self.sock.close()


def _fly(net: MavLinkNetwork, w: Watcher | None, t_end_s: float, t_start_s: float = 0.0,
         plan_every_s: float | None = 5.0) -> None:
    """fly() in half-second pieces, the watcher reading in between (a socket buffer holds only a few
    hundred datagrams)."""
    edges = np.append(np.arange(t_start_s, t_end_s, 0.5), t_end_s)
    for k, (t0, t1) in enumerate(zip(edges, edges[1:])):
        fly(net, IDS, float(t1), plan_every_s=plan_every_s, t_start_s=float(t0) + (0.025 if k else 0.0))
        if w is not None:
            w.heard += w.read()


def _of(msgs, name: str, sysid: int | None = None) -> list:
    return [m for m in msgs if m.get_type() == name and (sysid is None or m.get_srcSystem() == sysid)]


def _network(watcher: Watcher | None, tlog=None, impairments=None, **watcher_cfg) -> MavLinkNetwork:
    prof = load_profile("c172p")
    cfg = Link(impairments=impairments or {}, watcher=watcher_cfg)
    net = MavLinkNetwork(cfg, list(IDS), ORIGIN, np.random.default_rng(3), tlog,
                         mirror=None if watcher is None else watcher.spec,
                         airframes={a: Airframe(prof, DEFAULT_GAINS, ALT_MSL) for a in IDS})
    if watcher is not None:
        watcher.peer = net._mirror.local_address
    return net


def _cmd(target: int, command: int, *params: float):
    p = list(params) + [0.0] * (7 - len(params))
    return lambda m: m.command_long_encode(target, 1, command, 0, *p)


def test_every_request_gets_its_answer_from_each_aircraft(tmp_path):
    w = Watcher()
    net = _network(w, tmp_path / "link.tlog")
    try:
        _fly(net, w, 1.0)  # a plan at t = 0: the aircraft fly it (mode AUTO)
        w.send(lambda m: m.ping_encode(777, 9, 0, 0), lambda m: m.timesync_encode(0, 42),
               _cmd(1, mav2.MAV_CMD_REQUEST_MESSAGE, mav2.MAVLINK_MSG_ID_AUTOPILOT_VERSION),
               _cmd(2, mav2.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES, 1),
               _cmd(0, mav2.MAV_CMD_REQUEST_MESSAGE, mav2.MAVLINK_MSG_ID_HOME_POSITION),
               _cmd(1, mav2.MAV_CMD_REQUEST_MESSAGE, mav2.MAVLINK_MSG_ID_GPS_GLOBAL_ORIGIN),
               _cmd(1, mav2.MAV_CMD_SET_MESSAGE_INTERVAL, mav2.MAVLINK_MSG_ID_GPS_RAW_INT, 200_000),
               _cmd(1, mav2.MAV_CMD_GET_MESSAGE_INTERVAL, mav2.MAVLINK_MSG_ID_GLOBAL_POSITION_INT),
               lambda m: m.param_request_list_encode(1, 1),
               lambda m: m.param_request_read_encode(2, 1, b"SYSID_THISMAV", -1),
               lambda m: m.mission_request_list_encode(1, 1, mav2.MAV_MISSION_TYPE_MISSION),
               lambda m: m.mission_request_list_encode(1, 1, mav2.MAV_MISSION_TYPE_FENCE))
        _fly(net, w, 3.0, 1.025, None)
        got = w.take()
        count = _of(got, "MISSION_COUNT", 1)
        assert [(c.count, c.mission_type) for c in count] == [(17, 0), (0, mav2.MAV_MISSION_TYPE_FENCE)]
        w.send(*[lambda m, k=k: m.mission_request_int_encode(1, 1, k, 0) for k in range(17)],
               lambda m: m.mission_ack_encode(1, 1, mav2.MAV_MISSION_ACCEPTED, 0))
        _fly(net, w, 3.5, 3.025, None)
        plan = net.vehicle_plan("A1")
        net.close()  # writes out the record: the mirror's last datagrams
        got += w.take()
    finally:
        net.close()
        w.close()

    for sysid in (1, 2):  # PING and TIMESYNC are broadcast: both answer, to the asker
        (ping,) = _of(got, "PING", sysid)
        assert (ping.time_usec, ping.seq, ping.target_system, ping.target_component) == (777, 9, 245, 190)
        (ts,) = _of(got, "TIMESYNC", sysid)
        assert ts.ts1 == 42 and ts.tc1 > 0
        homes = _of(got, "HOME_POSITION", sysid)  # streamed at 0.5 Hz and once more as asked for at 1 s
        assert len(homes) == 3 and {(h.latitude, h.longitude, h.altitude) for h in homes} == {(470000000, 80000000, 400000)}
        (ver,) = _of(got, "AUTOPILOT_VERSION", sysid)
        assert ver.uid == sysid and ver.flight_sw_version == gm.flight_sw_version(harness.__version__)
        for cap in (mav2.MAV_PROTOCOL_CAPABILITY_MAVLINK2, mav2.MAV_PROTOCOL_CAPABILITY_MISSION_INT,
                    mav2.MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_C_CAST):
            assert ver.capabilities & cap
        hb = _of(got, "HEARTBEAT", sysid)[-1]
        assert (hb.autopilot, hb.type, hb.custom_mode) == (mav2.MAV_AUTOPILOT_ARDUPILOTMEGA, mav2.MAV_TYPE_FIXED_WING,
                                                           codec.MODE_NUMBERS["AUTO"])
        (ext,) = _of(got, "EXTENDED_SYS_STATE", sysid)[-1:]
        assert ext.landed_state == mav2.MAV_LANDED_STATE_IN_AIR
        for name in ("SYSTEM_TIME", "POSITION_TARGET_GLOBAL_INT", "NAV_CONTROLLER_OUTPUT", "MISSION_CURRENT"):
            assert _of(got, name, sysid), name
        gps = _of(got, "GPS_RAW_INT", sysid)
        assert gps and all(g.fix_type == mav2.GPS_FIX_TYPE_3D_FIX for g in gps)
    assert not [m for m in got if m.get_srcSystem() == 245]  # the harness's own GCS is not mirrored
    acks = {(a.get_srcSystem(), a.command): a.result for a in _of(got, "COMMAND_ACK")}
    assert acks == {(1, mav2.MAV_CMD_REQUEST_MESSAGE): 0, (2, mav2.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES): 0,
                    (2, mav2.MAV_CMD_REQUEST_MESSAGE): 0, (1, mav2.MAV_CMD_SET_MESSAGE_INTERVAL): 0,
                    (1, mav2.MAV_CMD_GET_MESSAGE_INTERVAL): 0}
    (gpo,) = _of(got, "GPS_GLOBAL_ORIGIN", 1)
    assert (gpo.latitude, gpo.longitude, gpo.altitude) == (470000000, 80000000, 400000)
    (iv,) = _of(got, "MESSAGE_INTERVAL", 1)
    assert (iv.message_id, iv.interval_us) == (mav2.MAVLINK_MSG_ID_GLOBAL_POSITION_INT, 200_000)  # 5 Hz
    # GPS_RAW_INT at the 5 Hz asked for once the interval changed (1.0 s .. 3.5 s), 1 Hz before
    g1 = [g.time_usec for g in _of(got, "GPS_RAW_INT", 1)]
    assert len([t for t in g1 if t > 1.3e6]) >= 10 and len(_of(got, "GPS_RAW_INT", 2)) <= 4

    # parameters: the whole set, each index once, values as the airframe and the link have them
    values = _of(got, "PARAM_VALUE", 1)
    n = values[0].param_count
    assert sorted(v.param_index for v in values) == list(range(n))
    p = {codec.text_field(v.param_id): (v.param_value, v.param_type) for v in values}
    prof = load_profile("c172p")
    assert p["SYSID_THISMAV"] == (1.0, mav2.MAV_PARAM_TYPE_INT16) and p["SYSID_MYGCS"][0] == 245.0
    assert p["SR1_POSITION"][0] == 5.0 and p["SR1_EXTRA1"][0] == 10.0
    assert p["HRN_ALT"][0] == ALT_MSL and np.float32(p["HRN_F_MAX"][0]) == np.float32(prof.f_max_mps2)
    assert np.float32(p["HA_ROLL_KP"][0]) == np.float32(DEFAULT_GAINS["roll_kp"])
    (sys2,) = _of(got, "PARAM_VALUE", 2)
    assert (codec.text_field(sys2.param_id), sys2.param_value) == ("SYSID_THISMAV", 2.0)

    # the mission is the plan being flown: home, then every sample, at the assigned altitude
    items = sorted(_of(got, "MISSION_ITEM_INT", 1), key=lambda i: i.seq)
    assert [i.seq for i in items] == list(range(17))
    assert (items[0].x, items[0].y) == (470000000, 80000000)
    lat = np.array([i.x for i in items[1:]]) * 1e-7
    lon = np.array([i.y for i in items[1:]]) * 1e-7
    e, nn, _ = pymap3d.geodetic2enu(lat, lon, ALT_MSL, *ORIGIN3)
    assert np.abs(np.c_[e, nn] - plan.positions_m).max() < 0.02  # 1e-7 deg and the curvature at 2 km
    assert all(i.z == ALT_MSL and i.command == mav2.MAV_CMD_NAV_WAYPOINT for i in items[1:])

    # the tlog holds the watcher's requests and the answers, both ways
    srcs = {(d[5], d[7] | d[8] << 8 | d[9] << 16) for _, d in tlog_packets(tmp_path / "link.tlog")}
    assert (245, mav2.MAVLINK_MSG_ID_PARAM_REQUEST_LIST) in srcs and (1, mav2.MAVLINK_MSG_ID_MISSION_ITEM_INT) in srcs
    s = net.stats()
    assert s["watcher"]["routed"] and s["watcher"]["reproducible"] and s["watcher"]["refused"] == 0
    assert s["mirror"]["routed_to_aircraft"] == sum(sum(a["received"].values()) for a in s["watcher"]["aircraft"].values())


def _meddle(w: Watcher) -> None:
    """Everything a ground station may send that would change the flight, and a few queries."""
    w.send(_cmd(1, mav2.MAV_CMD_SET_MESSAGE_INTERVAL, mav2.MAVLINK_MSG_ID_GLOBAL_POSITION_INT, 50_000),
           lambda m: m.request_data_stream_encode(0, 0, mav2.MAV_DATA_STREAM_ALL, 20, 1),
           lambda m: m.param_set_encode(2, 1, b"SR1_POSITION", 20.0, mav2.MAV_PARAM_TYPE_REAL32),
           lambda m: m.param_set_encode(1, 1, b"HRN_F_MAX", 3.0, mav2.MAV_PARAM_TYPE_REAL32),
           _cmd(1, mav2.MAV_CMD_DO_SET_MODE, 1, codec.MODE_NUMBERS["RTL"]),
           _cmd(2, mav2.MAV_CMD_COMPONENT_ARM_DISARM, 0),
           lambda m: m.set_mode_encode(1, 1, codec.MODE_NUMBERS["LOITER"]),
           lambda m: m.mission_count_encode(1, 1, 3, 0),
           lambda m: m.set_position_target_local_ned_encode(0, 1, 1, mav2.MAV_FRAME_LOCAL_NED, 0, 0, 0, 0, 0, 0, 0,
                                                            0, 0, 0, 0, 0),
           lambda m: m.param_request_list_encode(0, 0), lambda m: m.mission_request_list_encode(0, 0, 0))


def _flight(net: MavLinkNetwork, w: Watcher | None) -> list:
    """Fly 12 s on an impaired link (a watcher meddling at 2 s and 7 s); the ground's picture each tick."""
    seen = []
    for t0, t1 in ((0.0, 2.0), (2.025, 7.0), (7.025, 12.0)):
        if w is not None and t0 > 0:
            _meddle(w)
        _fly(net, w, t1, t0)
        st = net.ground_states(t1)
        seen.append({a: s.as_vector().tolist() for a, s in st.items()})
        seen.append({a: (p.t0_s, p.positions_m.tolist()) for a, p in net.heard_plans().items()})
        seen.append([net.vehicle_rates(a) for a in IDS])
    return seen


def test_a_meddling_watcher_is_refused_and_changes_nothing():
    imp = {"loss": 0.1, "latency_s": 0.05, "jitter_s": 0.03, "duplicate": 0.05, "corrupt": 0.02}
    alone = _network(None, impairments=imp)
    w = Watcher()
    watched = _network(w, impairments=imp)
    try:
        a = _flight(alone, None)
        b = _flight(watched, w)
    finally:
        alone.close()
        watched.close()
    assert a == b
    sa, sb = alone.stats(), watched.stats()
    for key in (V2G, G2V, "plans", "coordination", "streams", "planner_inputs"):
        assert sa[key] == sb[key], key
    assert sa["watcher"]["aircraft"] == {}  # no mirror: no watcher ports at all
    wb = sb["watcher"]
    assert wb["reproducible"] and wb["changes_accepted"] == 0 and not wb["control"]
    assert wb["aircraft"]["A1"]["refused"] == {
        "COMMAND:MAV_CMD_DO_SET_MODE": 2, "MISSION_COUNT": 2, "PARAM_SET:HRN_F_MAX": 2, "REQUEST_DATA_STREAM:MAV_DATA_STREAM_ALL": 2,
        "SET_MESSAGE_INTERVAL:GLOBAL_POSITION_INT": 2, "SET_MODE": 2, "SET_POSITION_TARGET_LOCAL_NED": 2}
    assert wb["aircraft"]["A2"]["refused"] == {
        "COMMAND:MAV_CMD_COMPONENT_ARM_DISARM": 2, "PARAM_SET:SR1_POSITION": 2, "REQUEST_DATA_STREAM:MAV_DATA_STREAM_ALL": 2}
    got = w.take()
    w.close()
    assert {(a.get_srcSystem(), a.command, a.result) for a in _of(got, "COMMAND_ACK")} == {
        (1, mav2.MAV_CMD_SET_MESSAGE_INTERVAL, mav2.MAV_RESULT_DENIED), (1, mav2.MAV_CMD_DO_SET_MODE, mav2.MAV_RESULT_DENIED),
        (2, mav2.MAV_CMD_COMPONENT_ARM_DISARM, mav2.MAV_RESULT_DENIED)}
    assert {m.type for m in _of(got, "MISSION_ACK", 1)} == {mav2.MAV_MISSION_DENIED}
    # PARAM_SET refused: the value stays, and a STATUSTEXT says why
    sr1 = [v for v in _of(got, "PARAM_VALUE", 2) if codec.text_field(v.param_id) == "SR1_POSITION"]
    assert sr1 and {v.param_value for v in sr1} == {5.0}
    assert len(_of(got, "MISSION_COUNT", 1)) == 2 and len(_of(got, "MISSION_COUNT", 2)) == 2


def test_with_control_a_watcher_sets_the_rates_and_each_change_is_logged(tmp_path):
    w = Watcher(sysid=255)
    net = _network(w, tmp_path / "link.tlog", control=True)
    try:
        _fly(net, w, 1.0)
        w.send(_cmd(1, mav2.MAV_CMD_SET_MESSAGE_INTERVAL, mav2.MAVLINK_MSG_ID_GLOBAL_POSITION_INT, 100_000),
               lambda m: m.param_set_encode(2, 1, b"SR1_EXTRA1", 2.0, mav2.MAV_PARAM_TYPE_REAL32),
               lambda m: m.param_set_encode(2, 1, b"HRN_F_MAX", 3.0, mav2.MAV_PARAM_TYPE_REAL32),
               _cmd(1, mav2.MAV_CMD_DO_SET_MODE, 1, codec.MODE_NUMBERS["RTL"]))
        _fly(net, w, 3.0, 1.025, None)
        net.close()
        got = w.take()
    finally:
        net.close()
        w.close()
    assert net.vehicle_rates("A1")["global_position_int_hz"] == 10.0
    assert net.vehicle_rates("A2")["attitude_hz"] == 2.0 and net.vehicle_rates("A2")["global_position_int_hz"] == 5.0
    acks = {(a.get_srcSystem(), a.command): a.result for a in _of(got, "COMMAND_ACK")}
    assert acks == {(1, mav2.MAV_CMD_SET_MESSAGE_INTERVAL): mav2.MAV_RESULT_ACCEPTED,
                    (1, mav2.MAV_CMD_DO_SET_MODE): mav2.MAV_RESULT_DENIED}  # modes: never
    p2 = {codec.text_field(v.param_id): v.param_value for v in _of(got, "PARAM_VALUE", 2)}
    assert p2["SR1_EXTRA1"] == 2.0 and np.float32(p2["HRN_F_MAX"]) == np.float32(0.78)  # read-only stays
    s = net.stats()["watcher"]
    assert s["control"] and not s["reproducible"] and s["changes_accepted"] == 2
    assert [(c["from"], c["what"], c["value"]) for c in s["aircraft"]["A1"]["changes"]] == [
        ("255/190", "SET_MESSAGE_INTERVAL:GLOBAL_POSITION_INT", 100_000.0)]
    assert [(c["what"], c["value"]) for c in s["aircraft"]["A2"]["changes"]] == [("PARAM_SET:SR1_EXTRA1", 2.0)]
    # logged in the tlog too, as the aircraft's STATUSTEXT
    texts = []
    for _, d in tlog_packets(tmp_path / "link.tlog"):
        if d[7] | d[8] << 8 | d[9] << 16 == mav2.MAVLINK_MSG_ID_STATUSTEXT:
            texts.append(codec.text_field(mav2.MAVLink(None).decode(bytearray(d)).text))
    assert "255/190 set GLOBAL_POSITION_INT=100000" in texts and "255/190 set SR1_EXTRA1=2" in texts


def _tool(name: str, *args: str, cwd) -> str:
    exe = shutil.which(name)
    cmd = [exe] if exe else [sys.executable, "-m", f"pymavlink.tools.{name.removesuffix('.py')}"]
    r = subprocess.run(cmd + list(args), capture_output=True, text=True, timeout=120, cwd=cwd)
    assert r.returncode == 0, r.stderr[-2000:]
    return r.stdout


def test_without_a_mirror_link_watcher_telemetry_puts_gps_in_the_tlog_for_pymavlink_tools(tmp_path):
    net = MavLinkNetwork(Link(watcher={"telemetry": True}), ["A1"], ORIGIN, np.random.default_rng(0),
                         tmp_path / "link.tlog")
    fly(net, ("A1",), 10.0)
    net.close()
    assert net.stats()["watcher"]["aircraft"]["A1"]["answered"]["GPS_RAW_INT"] == 11  # 1 Hz, 0 .. 10 s
    out = _tool("mavsummarize.py", "link.tlog", cwd=tmp_path)
    dist = float(re.search(r"Total distance : ([0-9.]+)m", out).group(1))
    assert 490.0 < dist < 510.0, out  # 10 s at 50 m/s
    assert "Autonomous sections: 1" in out  # AUTO from the first plan on
    out = _tool("mavtogpx.py", "link.tlog", cwd=tmp_path)
    n = int(re.search(r"with (\d+) points", out).group(1))
    gpx = (tmp_path / "link.tlog.gpx").read_text()
    lats = [float(x) for x in re.findall(r'<trkpt lat="([0-9.]+)"', gpx)]
    assert n == len(lats) > 10 and all(abs(la - ORIGIN.lat_deg) < 1e-4 for la in lats)


def test_nonsense_from_a_watcher_is_refused_and_never_stops_the_run():
    w = Watcher()
    net = _network(w, control=True)
    nan, inf = float("nan"), float("inf")
    try:
        _fly(net, w, 1.0)
        w.send(_cmd(1, mav2.MAV_CMD_REQUEST_MESSAGE, nan), _cmd(1, mav2.MAV_CMD_SET_MESSAGE_INTERVAL, 33, inf),
               _cmd(1, mav2.MAV_CMD_GET_MESSAGE_INTERVAL, -inf), _cmd(1, mav2.MAV_CMD_REQUEST_MESSAGE, 3e9),
               _cmd(1, mav2.MAV_CMD_SET_MESSAGE_INTERVAL, 424242, 1000), _cmd(1, 31999),
               lambda m: m.param_set_encode(1, 1, b"SR1_POSITION", nan, mav2.MAV_PARAM_TYPE_REAL32),
               lambda m: m.param_set_encode(1, 1, b"SR1_EXTRA1", -4.0, mav2.MAV_PARAM_TYPE_REAL32),
               lambda m: m.param_set_encode(1, 1, b"NO_SUCH_PARAM", 1.0, mav2.MAV_PARAM_TYPE_REAL32),
               lambda m: m.param_request_read_encode(1, 1, b"", 9999),
               lambda m: m.mission_request_int_encode(1, 1, 9999, 0))
        _fly(net, w, 2.0, 1.025, None)
        net.close()
        got = w.take()
    finally:
        net.close()
        w.close()
    acks = [(a.command, a.result) for a in _of(got, "COMMAND_ACK", 1)]
    assert acks == [(mav2.MAV_CMD_REQUEST_MESSAGE, mav2.MAV_RESULT_DENIED),
                    (mav2.MAV_CMD_SET_MESSAGE_INTERVAL, mav2.MAV_RESULT_DENIED),
                    (mav2.MAV_CMD_GET_MESSAGE_INTERVAL, mav2.MAV_RESULT_DENIED),
                    (mav2.MAV_CMD_REQUEST_MESSAGE, mav2.MAV_RESULT_DENIED),
                    (mav2.MAV_CMD_SET_MESSAGE_INTERVAL, mav2.MAV_RESULT_FAILED),  # a message it never sends
                    (31999, mav2.MAV_RESULT_UNSUPPORTED)]
    assert net.vehicle_rates("A1") == net.vehicle_rates("A2")  # nothing changed, control or not
    s = net.stats()["watcher"]
    assert s["changes_accepted"] == 0
    assert s["aircraft"]["A1"]["refused"] == {"PARAM_SET:SR1_EXTRA1": 1, "PARAM_SET:SR1_POSITION": 1}
    assert [m.type for m in _of(got, "MISSION_ACK", 1)] == [mav2.MAV_MISSION_INVALID_SEQUENCE]
    values = {codec.text_field(v.param_id): v.param_value for v in _of(got, "PARAM_VALUE", 1)}
    assert values == {"SR1_POSITION": 5.0, "SR1_EXTRA1": 10.0}  # unchanged; nothing for the unknown ones


def _consecutive_watchers(n: int) -> list[Watcher]:
    """n watchers on consecutive loopback ports (as the per-vehicle ports are)."""
    for _ in range(50):
        first = Watcher()
        base = first.sock.getsockname()[1]
        ws = [first]
        try:
            for i in range(1, n):
                w = Watcher()
                w.sock.close()
                w.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
                w.sock.bind(("127.0.0.1", base + i))
                w.sock.setblocking(False)
                ws.append(w)
            return ws
        except OSError:
            for w in ws:
                w.close()
    raise RuntimeError("no consecutive free UDP ports")


def test_per_vehicle_ports_show_one_aircraft_each_and_route_to_it_only():
    ws = _consecutive_watchers(2)
    base = ws[0].sock.getsockname()[1]
    prof = load_profile("c172p")
    net = MavLinkNetwork(Link(watcher={"ports": f"udpout:127.0.0.1:{base}"}), list(IDS), ORIGIN,
                         np.random.default_rng(3), None, airframes={a: Airframe(prof, DEFAULT_GAINS, ALT_MSL) for a in IDS})
    for w, m in zip(ws, net._vehicle_mirrors):
        w.peer = m.local_address
    try:
        _fly(net, None, 1.0)
        for w in ws:  # each asks every system (broadcast) and aircraft 1 by name
            w.send(lambda m: m.param_request_read_encode(0, 0, b"SYSID_THISMAV", -1),
                   lambda m: m.param_request_read_encode(1, 1, b"HRN_ALT", -1))
        _fly(net, None, 2.0, 1.025, None)
        net.close()
        got = [w.take() for w in ws]
    finally:
        net.close()
        for w in ws:
            w.close()
    for i, g in enumerate(got):
        assert {m.get_srcSystem() for m in g} == {i + 1}  # its own aircraft only, on its own port
        assert _of(g, "GPS_RAW_INT") and _of(g, "GLOBAL_POSITION_INT") and _of(g, "HEARTBEAT")
    assert [codec.text_field(v.param_id) for v in _of(got[0], "PARAM_VALUE")] == ["SYSID_THISMAV", "HRN_ALT"]
    assert [codec.text_field(v.param_id) for v in _of(got[1], "PARAM_VALUE")] == ["SYSID_THISMAV"]  # not aircraft 1's
    s = net.stats()
    assert set(s["mirror"]["vehicle_ports"]) == set(IDS) and "spec" not in s["mirror"]
    assert s["mirror"]["vehicle_ports"]["A2"]["spec"] == f"udpout:127.0.0.1:{base + 1}"
    assert s["mirror"]["routed_to_aircraft"] == 3 and s["watcher"]["routed"]


def test_per_vehicle_ports_beyond_65535_are_refused_with_the_key_named():
    with pytest.raises(ValueError, match=r"^link\.watcher\.ports='udpout:127\.0\.0\.1:65535': aircraft i listen "
                                         r"on port \+ i, up to 65536; expected a port <= 65534$"):
        validate_link_settings(Link(watcher={"ports": "udpout:127.0.0.1:65535"}), aircraft_count=2)
    with pytest.raises(ValueError, match=r"^link\.watcher\.ports='tcp:x': expected udpout:HOST:PORT"):
        validate_link_settings(Link(watcher={"ports": "tcp:x"}), aircraft_count=2)
