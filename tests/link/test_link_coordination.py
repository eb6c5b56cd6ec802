"""Coordination values (the arrival planner's consensus) over the link: NAMED_VALUE_FLOAT broadcasts
routed by the ground to every other aircraft, two hops of delay and loss, forgeries rejected."""
from __future__ import annotations

import math

import pytest

from harness.link import G2V
from harness.link import mavlink_dialect as mav2
from tests.link.test_link import KEY, make, tlog_packets


def test_coordination_values_cross_two_hops_as_named_value_float(tmp_path):
    ids = ("A1", "A2", "A3")
    net = make(tmp_path, ids=ids, signing={"key_hex": KEY}, impairments={"latency_s": 0.2})
    net.send_coordination(1.0, {"A1": 73.25, "A3": 80.5})
    for t in (1.1, 1.2, 1.3):  # ticks, as the run loop advances the link
        net.advance(t)
    assert net.take_coordination() == []  # one hop done (at the ground, 1.2 s), the second still in flight
    assert net.ground_coordination() == {"A1": (1.0, 73.25), "A3": (1.0, 80.5)}
    net.advance(1.4)
    got = sorted(net.take_coordination(), key=lambda m: (m[2], m[1]))
    # Every other aircraft receives each value, with the sender's send time; no one hears itself.
    assert got == [(1.0, "A3", "A1", 80.5), (1.0, "A1", "A2", 73.25), (1.0, "A3", "A2", 80.5),
                   (1.0, "A1", "A3", 73.25)]
    assert net.take_coordination() == []  # taken once
    s = net.stats()["coordination"]
    assert s["A1"] == {"sent": 1, "heard_by_ground": 1, "forwarded_by_ground": 2, "received_from_others": 1}
    assert s["A2"]["sent"] == 0 and s["A2"]["received_from_others"] == 2
    net.close()
    # The ground's tlog holds the two broadcasts as a GCS sees them (mavlogdump --types NAMED_VALUE_FLOAT).
    m = mav2.MAVLink(None)
    nvf = [m.decode(bytearray(p)) for _, p in tlog_packets(tmp_path / "link.tlog")]
    nvf = [x for x in nvf if x.get_type() == "NAMED_VALUE_FLOAT"]
    assert sorted((x.get_srcSystem(), x.name, round(x.value, 3)) for x in nvf) == [(1, "ARR_T", 73.25), (3, "ARR_T", 80.5)]


def test_forged_coordination_values_are_rejected_when_signing():
    ids = ("A1", "A2")
    net = make(ids=ids, signing={"key_hex": KEY})
    forger = mav2.MAVLink(None, 1, mav2.MAV_COMP_ID_AUTOPILOT1)  # claims to be A1, has no key
    forged = bytes(forger.named_value_float_encode(2000, b"ARR_T", 1.0).pack(forger))
    net.inject(2.0, "A2", forged)
    net.send_coordination(2.0, {"A1": 90.0})
    net.advance(2.0)
    assert net.take_coordination() == [(2.0, "A1", "A2", 90.0)]
    assert net.stats()[G2V]["A2"]["rejected_unsigned"] == 1


def test_lossy_link_loses_coordination_values_at_its_rate():
    ids = tuple(f"A{i}" for i in range(4))
    net = make(ids=ids, seed=3, impairments={"loss": 0.3})
    n = 400
    for k in range(n):
        net.send_coordination(float(k), {a: 70.0 + k for a in ids})
        net.advance(float(k))
    got = net.take_coordination()
    sent_pairs = n * len(ids) * (len(ids) - 1)
    # Two hops of 30 % loss each: 49 % arrive; five standard deviations either side.
    p = 0.7 * 0.7
    assert abs(len(got) - p * sent_pairs) < 5 * math.sqrt(sent_pairs * p * (1 - p))
    assert all(v == pytest.approx(70.0 + t) for t, _, _, v in got)
