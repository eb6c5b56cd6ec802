"""The MAVLink ground link on its own: real pymavlink bytes, the link model, signing, the tlog.

Aircraft states come from an analytic straight flight (harness.link.link_bench.straight_states, lat/lon by
pymap3d); clients that read the tlog (mavlogdump.py) and watch the mirror (MAVProxy) are in
test_link_clients.py.
"""
from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pymap3d
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from harness.link import DEFAULT_GCS_SYSTEM_ID, G2V, V2G, Channel, ChannelImpairments, MavLinkNetwork, codec
from harness.link import mavlink_dialect as mav2
from harness.link.link_bench import straight_plan, straight_states
from harness.scenario.model import Link, Origin
from planners.contract import Plan

ORIGIN = Origin(lat_deg=47.0, lon_deg=8.0, alt_m=400.0)
KEY = "a5" * 32
DT = 0.025  # autopilot tick, 40 Hz


def fly(net: MavLinkNetwork, ids, t_end_s: float, plan_every_s: float | None = 5.0, t_start_s: float = 0.0):
    """Drive the link as the run loop does: telemetry every tick, advance, plans every plan_every_s."""
    n0, n1 = int(round(t_start_s / DT)), int(round(t_end_s / DT))
    times = np.arange(n0, n1 + 1) * DT
    states = [straight_states(ORIGIN, i, times) for i in range(len(ids))]
    every = None if plan_every_s is None else int(round(plan_every_s / DT))
    for k, t in enumerate(times):
        t = float(t)
        for i, a in enumerate(ids):
            net.vehicle_tick(t, a, states[i][k])
        net.advance(t)
        if every is not None and (n0 + k) % every == 0:
            net.send_plans(t, {a: straight_plan(a, i, t) for i, a in enumerate(ids)})
    net.advance(float(times[-1]))  # what was sent at the last tick with no delay
    return times, states


def make(tmp_path=None, ids=("A1", "A2", "A3"), seed=0, **link):
    link.setdefault("gcs_system_id", DEFAULT_GCS_SYSTEM_ID)  # the link's default, whatever the schema says
    cfg = Link(**link)
    tlog = None if tmp_path is None else tmp_path / "link.tlog"
    return MavLinkNetwork(cfg, list(ids), ORIGIN, np.random.default_rng(seed), tlog)


def tlog_packets(path):
    """(usec, bytes) of every record of a tlog, split with pymavlink's own parser."""
    raw = path.read_bytes()
    out, i = [], 0
    while i < len(raw):
        usec = int.from_bytes(raw[i:i + 8], "big")
        plen = raw[i + 9]
        n = 10 + plen + 2 + (13 if raw[i + 10] & 1 else 0)
        out.append((usec, raw[i + 8:i + 8 + n]))
        i += 8 + n
    return out


# ---- telemetry and the ground's picture -------------------------------------------------------------

def test_ground_states_come_from_decoded_telemetry_within_quantisation():
    ids = ("A1", "A2", "A3")
    net = make(ids=ids)
    assert net.ground_states(0.0) == {}  # nobody heard yet: absent, not zero
    times, states = fly(net, ids, 10.0)
    t_q = 10.1  # between fixes: dead reckoning from the newest one
    gs = net.ground_states(t_q)
    alts = net.ground_altitudes()
    assert set(gs) == set(ids)
    for i, a in enumerate(ids):
        truth = straight_states(ORIGIN, i, np.array([t_q]))[0]
        # 1e-7 deg is 1.1 cm; velocity in cm/s over 0.1 s adds < 0.1 cm.
        assert np.max(np.abs(gs[a].position_m - truth.pos_enu_m[:2])) < 0.02
        assert np.max(np.abs(gs[a].velocity_mps - truth.vel_enu_mps[:2])) <= 0.005
        assert gs[a].t_s == t_q
        fix_truth = straight_states(ORIGIN, i, np.array([10.0]))[0]  # newest fix, not extrapolated
        assert abs(alts[a] - fix_truth.alt_msl_m) <= 0.0005
    s = net.stats()
    assert s[V2G]["total"]["received"] == s[V2G]["total"]["sent"] > 0
    assert s[V2G]["total"]["lost"] == 0 and s[V2G]["total"]["crc_failures"] == 0


def test_rates_follow_the_configuration_with_integer_scheduling(tmp_path):
    # 15 Hz does not divide the 40 Hz tick: the mean rate must still be exact (no drift, no burst).
    rates = {"heartbeat_hz": 1, "sys_status_hz": 0.5, "global_position_int_hz": 5, "local_position_ned_hz": 0,
             "attitude_hz": 15, "vfr_hud_hz": 4}
    net = make(tmp_path, ids=("A1",), rates=rates)
    fly(net, ("A1",), 20.0 - DT, plan_every_s=None)
    net.close()
    counts: dict[str, int] = {}
    m = mav2.MAVLink(None)
    for _, pkt in tlog_packets(tmp_path / "link.tlog"):
        msg = m.decode(bytearray(pkt))
        if msg.get_srcSystem() == 1:
            counts[msg.get_type()] = counts.get(msg.get_type(), 0) + 1
    assert counts == {"HEARTBEAT": 20, "SYS_STATUS": 10, "GLOBAL_POSITION_INT": 100, "ATTITUDE": 300, "VFR_HUD": 80}


def test_vehicle_tick_is_a_no_op_when_nothing_is_due():
    net = make(ids=("A1",))
    st0 = straight_states(ORIGIN, 0, np.array([0.0]))[0]
    net.vehicle_tick(0.0, "A1", st0)
    before = net.stats()[V2G]["total"]["sent"]
    # Not due: the state is not even looked at (None would raise if it were encoded).
    net.vehicle_tick(0.025, "A1", None)
    assert net.stats()[V2G]["total"]["sent"] == before


def test_heartbeat_reports_armed_and_mode(tmp_path):
    net = make(tmp_path, ids=("A1",))
    fly(net, ("A1",), 1.0, plan_every_s=None)  # no plan yet: CRUISE
    net.send_plans(1.0, {"A1": straight_plan("A1", 0, 1.0)})
    fly(net, ("A1",), 3.0, plan_every_s=None, t_start_s=1.025)  # plan decoded: AUTO
    net.set_vehicle_status("A1", mode="LOITER", armed=False)
    fly(net, ("A1",), 4.0, plan_every_s=None, t_start_s=3.025)
    net.close()
    m = mav2.MAVLink(None)
    seen = []
    for _, pkt in tlog_packets(tmp_path / "link.tlog"):
        msg = m.decode(bytearray(pkt))
        if msg.get_type() == "HEARTBEAT" and msg.get_srcSystem() == 1:
            armed = bool(msg.base_mode & mav2.MAV_MODE_FLAG_SAFETY_ARMED)
            mode = {v: k for k, v in codec.MODE_NUMBERS.items()}[msg.custom_mode]
            seen.append((armed, mode, msg.type, msg.autopilot))
    assert seen[0] == (True, "CRUISE", mav2.MAV_TYPE_FIXED_WING, mav2.MAV_AUTOPILOT_ARDUPILOTMEGA)
    assert (True, "AUTO", mav2.MAV_TYPE_FIXED_WING, mav2.MAV_AUTOPILOT_ARDUPILOTMEGA) in seen
    assert seen[-1][:2] == (False, "LOITER")
    with pytest.raises(ValueError, match="known modes"):
        net.set_vehicle_status("A1", mode="WARP")


# ---- plans ----------------------------------------------------------------------------------------

def test_plan_goes_down_as_setpoint_and_chunks_and_comes_back_as_echo():
    ids = ("A1", "A2")
    net = make(ids=ids)
    fly(net, ids, 1.0, plan_every_s=None)
    plans = {a: straight_plan(a, i, 1.0) for i, a in enumerate(ids)}
    plans["A2"].arrival_step = 7
    assert net.vehicle_plan("A1") is None
    net.send_plans(1.0, plans)
    net.advance(1.0)
    for a in ids:
        got = net.vehicle_plan(a)
        assert got is not None and got.vehicle == a
        np.testing.assert_allclose(got.positions_m, plans[a].positions_m, rtol=1e-7, atol=1e-3)
        assert got.t0_s == pytest.approx(1.0, abs=1e-6) and got.dt_s == pytest.approx(5.0, abs=1e-6)
        sp = net.vehicle_setpoint(a)
        p, v, _ = plans[a].reference(1.0)
        np.testing.assert_allclose(sp.pos_m, p, atol=1e-3)
        np.testing.assert_allclose(sp.vel_mps, v, atol=1e-5)
    heard = net.heard_plans()
    assert set(heard) == set(ids) and heard["A2"].arrival_step == 7 and heard["A1"].arrival_step is None
    s = net.stats()["plans"]
    # Zero latency: flown and heard back in the tick it was sent, so no time behind.
    assert s["A1"] == {"sent": 1, "decoded_by_vehicle": 1, "heard_back": 1, "retransmissions": 0,
                       "vehicle_plan_stale_s": 0.0, "vehicle_plan_missing_s": 0.0, "echo_wait_s": 0.0}


plan_arrays = st.integers(min_value=1, max_value=60).flatmap(
    lambda n: st.tuples(
        st.just(n),
        st.lists(st.floats(-3e5, 3e5, allow_nan=False), min_size=2 * (n + 1), max_size=2 * (n + 1)),
        st.lists(st.floats(-300, 300, allow_nan=False), min_size=2 * (n + 1), max_size=2 * (n + 1)),
        st.lists(st.floats(-20, 20, allow_nan=False), min_size=2 * n, max_size=2 * n),
        st.one_of(st.none(), st.integers(0, n)),
        st.floats(0.0, 1e5, allow_nan=False), st.floats(0.05, 60.0, allow_nan=False),
    )
)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(plan_arrays)
def test_any_plan_survives_the_round_trip_exactly(arrs):
    """The plan the vehicle flies and the plan the ground hears are the plan sent, bit for bit (DMPC's
    coupling: each vehicle continues exactly the plan the others planned against)."""
    n, pos, vel, acc, arrival, t0, dt = arrs
    plan = Plan("A1", t0, dt, np.reshape(pos, (n + 1, 2)), np.reshape(vel, (n + 1, 2)), np.reshape(acc, (n, 2)), arrival)
    net = make(ids=("A1",))
    net.send_plans(0.0, {"A1": plan})
    net.advance(0.0)
    for got in (net.vehicle_plan("A1"), net.heard_plans()["A1"]):
        assert got is not None and got.arrival_step == arrival
        np.testing.assert_array_equal(got.positions_m, plan.positions_m)
        np.testing.assert_array_equal(got.velocities_mps, plan.velocities_mps)
        np.testing.assert_array_equal(got.accels_mps2, plan.accels_mps2)
        assert abs(got.t0_s - t0) <= 0.5e-6 and abs(got.dt_s - dt) <= 0.5e-6


def test_a_plan_too_long_for_the_link_is_a_clear_error():
    net = make(ids=("A1",))
    n = 260
    p = Plan("A1", 0.0, 1.0, np.zeros((n + 1, 2)), np.zeros((n + 1, 2)), np.zeros((n, 2)))
    with pytest.raises(ValueError, match="at most 254"):
        net.send_plans(0.0, {"A1": p})
    with pytest.raises(ValueError, match="unknown aircraft 'ZZ'"):
        net.send_plans(0.0, {"ZZ": p})
    bad = straight_plan("A1", 0, 0.0)
    bad.positions_m[3, 1] = np.nan
    with pytest.raises(ValueError, match="non-finite"):
        net.send_plans(0.0, {"A1": bad})


def test_lost_plans_leave_the_vehicle_on_its_last_plan_and_are_counted():
    ids = ("A1",)
    net = make(ids=ids)
    fly(net, ids, 2.0, plan_every_s=None)
    first = straight_plan("A1", 0, 2.0)
    net.send_plans(2.0, {"A1": first})
    net.advance(2.0)
    assert net.vehicle_plan("A1") is not None
    # Cut the uplink: every later plan is lost, the vehicle keeps flying the first one.
    net.transport.set_impairments(Channel(0, G2V), ChannelImpairments(loss=1.0))
    net.send_plans(7.0, {"A1": straight_plan("A1", 0, 7.0)})
    fly(net, ids, 9.0, plan_every_s=None, t_start_s=7.0)
    before = net.stats()
    for _ in range(3):
        got = net.vehicle_plan("A1")
    assert got.t0_s == pytest.approx(2.0)
    # Its time base gives the predicted continuation at any later time.
    p, _, _ = got.reference(9.0)
    np.testing.assert_allclose(p, first.reference(9.0)[0], atol=1e-2)
    heard = net.heard_plans()
    assert heard["A1"].t0_s == pytest.approx(2.0)
    assert net.stats() == before  # the getters count nothing
    s = net.stats()["plans"]["A1"]
    # Behind from the lost send at 7 s to the last tick at 9 s, however often anyone asked.
    assert s["vehicle_plan_stale_s"] == pytest.approx(2.0) and s["echo_wait_s"] == pytest.approx(2.0)
    assert s["vehicle_plan_missing_s"] == 0.0
    assert s["retransmissions"] == 2  # the ground kept trying, once per PLAN_RETRY_S (at 8 and 9 s)


def test_planner_input_counters():
    net = make(ids=("A1", "A2"))
    net.note_planner_inputs(5.0, ["A1"], [])
    net.note_planner_inputs(10.0, ["A1", "A2"], ["A2"])
    s = net.stats()["planner_inputs"]
    assert s == {"steps": 2, "used_predicted_plans": {"A1": 2, "A2": 1}, "stale_states": {"A1": 0, "A2": 1}}


# ---- impairments ----------------------------------------------------------------------------------

def test_thirty_percent_loss_and_half_second_latency():
    ids = tuple(f"A{i}" for i in range(5))
    net = make(ids=ids, impairments={"loss": 0.3, "latency_s": 0.5}, signing={"key_hex": KEY})
    fly(net, ids, 60.0)
    net.advance(61.0)  # let what is in flight land
    s = net.stats()
    for direction in (V2G, G2V):
        tot = s[direction]["total"]
        n = tot["sent"]
        # Binomial(n, 0.3): five standard deviations either side.
        sd = math.sqrt(n * 0.3 * 0.7)
        assert abs(tot["lost"] - 0.3 * n) < 5 * sd
        assert tot["received"] + tot["lost"] <= n  # the rest is still in flight at 60 s
        assert tot["latency_s"]["mean"] == pytest.approx(0.5) and tot["latency_s"]["max"] == pytest.approx(0.5)
        # What the receivers infer from sequence gaps agrees with what the model did (losses after a
        # channel's last received packet are invisible to it: p/(1-p) = 0.43 expected per channel).
        assert 0 <= tot["lost"] - tot["seq_gaps"] <= 3 * len(ids)
    # The ground still has every aircraft, at most a few fixes old.
    gs = net.ground_states(61.0)
    assert set(gs) == set(ids)
    ages = net.ground_fix_times()
    assert all(60.0 - t < 2.0 for t in ages.values())
    for i, a in enumerate(ids):
        truth = straight_states(ORIGIN, i, np.array([61.0]))[0]
        assert np.max(np.abs(gs[a].position_m - truth.pos_enu_m[:2])) < 0.05  # constant velocity: DR is exact
    # Plans: retransmission until the echo is heard keeps the fleet on recent plans.
    for a in ids:
        p = s["plans"][a]
        assert p["sent"] == 13 and p["decoded_by_vehicle"] >= 10 and p["retransmissions"] > 0


def test_corrupt_packets_are_rejected_by_the_crc_and_counted():
    ids = ("A1", "A2")
    net = make(ids=ids, impairments={"corrupt": 0.2})
    fly(net, ids, 20.0)
    s = net.stats()
    for direction in (V2G, G2V):
        for a in ids:
            c = s[direction][a]
            assert c["corrupted"] > 0
            assert c["crc_failures"] == c["corrupted"]
            assert c["received"] + c["crc_failures"] == c["sent"]
    # The ground's fixes are from intact packets only: still within quantisation of the truth.
    gs = net.ground_states(20.0)
    truth = straight_states(ORIGIN, 1, np.array([20.0]))[0]
    assert np.max(np.abs(gs["A2"].position_m - truth.pos_enu_m[:2])) < 0.03


def test_duplicates_and_reordering_are_seen_by_the_receiver():
    ids = ("A1",)
    net = make(ids=ids, impairments={"duplicate": 0.1})
    fly(net, ids, 30.0)
    c = net.stats()[V2G]["A1"]
    assert c["duplicated"] > 0 and c["duplicate_seq"] == c["duplicated"]
    assert c["received"] == c["sent"] + c["duplicated"]

    net = make(ids=ids, impairments={"reorder": 0.1})
    fly(net, ids, 30.0)
    c = net.stats()[V2G]["A1"]
    assert c["reordered"] > 0 and c["out_of_order"] == c["reordered"]
    assert c["received"] == c["sent"]
    # With signing, a packet that arrives after a newer one of its stream is a replay to MAVLink 2.
    net = make(ids=ids, impairments={"reorder": 0.1}, signing={"key_hex": KEY})
    fly(net, ids, 30.0)
    c = net.stats()[V2G]["A1"]
    assert c["reordered"] > 0 and c["rejected_replayed"] == c["reordered"]


def test_jitter_keeps_fifo_order_and_bounds_latency():
    ids = ("A1",)
    net = make(ids=ids, impairments={"latency_s": 0.2, "jitter_s": 0.3})
    fly(net, ids, 20.0)
    c = net.stats()[V2G]["A1"]
    assert c["out_of_order"] == 0
    assert 0.2 <= c["latency_s"]["mean"] <= 0.5 and c["latency_s"]["max"] <= 0.5 + 1e-9


def test_same_seed_same_bytes_other_seed_other_bytes(tmp_path):
    imp = {"loss": 0.2, "latency_s": 0.3, "jitter_s": 0.1, "reorder": 0.05, "duplicate": 0.05, "corrupt": 0.05}
    outs = []
    for k, seed in enumerate((7, 7, 8)):
        d = tmp_path / str(k)
        d.mkdir()
        net = make(d, ids=("A1", "A2"), seed=seed, impairments=imp, signing={"key_hex": KEY})
        fly(net, ("A1", "A2"), 15.0)
        net.close()
        outs.append(((d / "link.tlog").read_bytes(), json.dumps(net.stats(), sort_keys=True).replace(str(d), "")))
    assert outs[0] == outs[1]
    assert outs[0][0] != outs[2][0]


def test_bad_configuration_is_a_clear_error(tmp_path):
    with pytest.raises(ValueError, match="expected udpout:HOST:PORT"):
        MavLinkNetwork(Link(), ["A1"], ORIGIN, np.random.default_rng(0), None, mirror="tcp:1.2.3.4:5")
    with pytest.raises(ValueError, match="collides"):
        make(ids=("A1", "A2"), gcs_system_id=2)
    with pytest.raises(ValueError, match="duplicate"):
        make(ids=("A1", "A1"))
    net = make(ids=("A1",))
    with pytest.raises(ValueError, match="unknown aircraft 'X'; known: A1"):
        net.vehicle_tick(0.0, "X", None)
    with pytest.raises(ValueError, match="unknown aircraft 'Y'"):
        net.note_planner_inputs(0.0, [], ["Y"])


# ---- tlog -----------------------------------------------------------------------------------------

def test_tlog_is_time_ordered_in_simulated_time_and_atomic(tmp_path):
    ids = ("A1", "A2")
    net = make(tmp_path, ids=ids, impairments={"latency_s": 0.3})
    fly(net, ids, 10.0)
    assert not (tmp_path / "link.tlog").exists() and (tmp_path / "link.tlog.partial").exists()
    net.close()
    net.close()  # idempotent
    recs = tlog_packets(tmp_path / "link.tlog")
    stamps = [u for u, _ in recs]
    assert stamps == sorted(stamps)
    assert stamps[0] == codec.SIM_EPOCH_UNIX_S * 1_000_000
    assert stamps[-1] <= codec.tlog_usec(10.0)
    s = net.stats()
    # Both directions: everything the ground sent, everything it received.
    assert len(recs) == s["tlog"]["packets"] == s[G2V]["total"]["sent"] + s[V2G]["total"]["received"]
    srcs = {p[5] for _, p in recs}
    assert srcs == {1, 2, DEFAULT_GCS_SYSTEM_ID}


def test_v2_even_if_mavutil_was_imported_first_in_v1_mode():
    code = (
        "import os; os.environ.pop('MAVLINK20', None)\n"
        "from pymavlink import mavutil\n"
        "assert mavutil.mavlink.WIRE_PROTOCOL_VERSION == '1.0'\n"
        "import numpy as np\n"
        "from harness.link import MavLinkNetwork\n"
        "from harness.scenario.model import Link, Origin\n"
        "net = MavLinkNetwork(Link(), ['A'], Origin(lat_deg=0, lon_deg=0), np.random.default_rng(0), None)\n"
        "net.send_plans(0.0, {})\n"
        "assert os.environ['MAVLINK20'] == '1'\n"
        "b = net._ground[0].heartbeat(0.0)\n"
        "assert b[0] == 0xFD, b\n"
        "print('ok')\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and r.stdout.strip() == "ok", r.stderr


def test_stats_are_json_and_have_the_report_keys():
    ids = ("A1", "A2")
    net = make(ids=ids, impairments={"loss": 0.1}, signing={"key_hex": KEY})
    fly(net, ids, 6.0)
    s = json.loads(json.dumps(net.stats()))
    for direction in (V2G, G2V):
        for a in (*ids, "total"):
            for k in ("sent", "received", "lost", "corrupted", "duplicated", "reordered", "crc_failures",
                      "rejected_unsigned", "rejected_wrong_key", "rejected_replayed", "latency_s"):
                assert k in s[direction][a]
            assert set(s[direction][a]["latency_s"]) == {"n", "mean", "p95", "max"}
    assert {"signing", "plans", "planner_inputs", "impairments", "system_ids"} <= set(s)
    assert s["system_ids"] == {"aircraft": {"A1": 1, "A2": 2}, "gcs": DEFAULT_GCS_SYSTEM_ID}
    assert DEFAULT_GCS_SYSTEM_ID == 245  # MAVSDK's GCS id: not MAVProxy's or QGroundControl's 255


def test_geodesy_matches_pymap3d_round_trip():
    """The ground converts lat/lon back with pymap3d: a fix decodes to the ENU position it was made from."""
    m = mav2.MAVLink(None, 1, 1)
    for e, n, u in ((0.0, 0.0, 600.0), (12345.6, -9876.5, 1500.0), (-40000.0, 30000.0, 200.0)):
        lat, lon, alt = pymap3d.enu2geodetic(e, n, u, ORIGIN.lat_deg, ORIGIN.lon_deg, ORIGIN.alt_m)
        msg = m.global_position_int_encode(0, int(round(lat * 1e7)), int(round(lon * 1e7)), int(round(alt * 1e3)),
                                           0, 0, 0, 0, 0)
        fix = codec.decode_global_position_int(msg, ORIGIN.lat_deg, ORIGIN.lon_deg, ORIGIN.alt_m)
        assert np.max(np.abs(fix.pos_m - [e, n])) < 0.012
