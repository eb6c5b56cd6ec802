"""The link's Transport interface: named channels and deliveries, stats() and close(), a custom medium
that keeps its statistics, and getters that count nothing."""
from __future__ import annotations

import json
from collections import deque

import numpy as np
import pytest

from harness.link import (
    G2V,
    V2G,
    Channel,
    ChannelImpairments,
    ChannelStats,
    Delivery,
    InProcessTransport,
    LinkModel,
    MavLinkNetwork,
    Transport,
)
from harness.link.transport import link_channels
from harness.scenario.model import Link
from tests.link.test_link import DT, KEY, ORIGIN, fly, make


class DelayLine(Transport):
    """A lossless FIFO medium with one fixed delay (s) per direction and counters of its own."""

    def __init__(self, delay_s: dict[str, float]) -> None:
        self.delay_s = delay_s
        self.queue: deque[Delivery] = deque()
        self.n = 0
        self.sent: dict[Channel, int] = {}
        self.bytes: dict[Channel, int] = {}
        self.lat: dict[Channel, list[float]] = {}
        self.max_in_flight = 0
        self.closed = 0

    def send(self, t_s, channel, data):
        assert isinstance(channel, Channel) and channel.direction in (V2G, G2V)
        self.queue.append(Delivery(t_s + self.delay_s[channel.direction], self.n, t_s, channel, data))
        self.n += 1
        self.sent[channel] = self.sent.get(channel, 0) + 1
        self.bytes[channel] = self.bytes.get(channel, 0) + len(data)
        self.max_in_flight = max(self.max_in_flight, len(self.queue))

    def deliver_due(self, t_s):
        # Both directions share one queue; each direction's delay is constant, so the head is the
        # earliest only per direction: pick the earliest due one.
        due = [d for d in self.queue if d.t_deliver_s <= t_s]
        if not due:
            return None
        d = min(due)
        self.queue.remove(d)
        self.lat.setdefault(d.channel, []).append(d.t_deliver_s - d.t_sent_s)
        return d

    def flush(self):
        out = sorted(self.queue)
        self.queue.clear()
        return out

    def stats(self):
        return {c: ChannelStats(sent=n, bytes_sent=self.bytes[c], latencies_s=tuple(self.lat.get(c, ())),
                                extra={"max_in_flight": self.max_in_flight}) for c, n in self.sent.items()}

    def close(self):
        self.closed += 1


def test_a_custom_transport_keeps_its_statistics_in_the_report():
    ids = ("A1", "A2")
    medium = DelayLine({V2G: 0.1, G2V: 0.05})
    net = MavLinkNetwork(Link(), list(ids), ORIGIN, np.random.default_rng(0), None, transport=medium)
    assert net.transport is medium
    fly(net, ids, 10.0)
    net.advance(11.0)  # everything lands (the GCS heartbeat sent at 11 s too, by 11.2 s)
    net.advance(11.2)
    s = net.stats()
    for direction, delay in ((V2G, 0.1), (G2V, 0.05)):
        for i, a in enumerate(ids):
            c = s[direction][a]
            ch = Channel(i, direction)
            assert c["sent"] == medium.sent[ch] > 0  # the medium's own count, not a default zero
            assert c["bytes_sent"] == medium.bytes[ch]
            assert c["received"] == c["sent"]  # lossless: the receiver got everything the medium carried
            assert c["latency_s"]["n"] == c["sent"]
            assert c["latency_s"]["mean"] == pytest.approx(delay) and c["latency_s"]["max"] == pytest.approx(delay)
            assert c["max_in_flight"] == medium.max_in_flight > 0  # a counter only this medium has
        assert s[direction]["total"]["sent"] == sum(medium.sent[Channel(i, direction)] for i in range(len(ids)))
    json.dumps(s)  # still the report's JSON
    net.close()
    net.close()
    assert medium.closed == 1  # the network closes the medium it was given, once


def test_transport_is_a_context_manager_and_close_is_idempotent():
    with DelayLine({V2G: 0.0, G2V: 0.0}) as medium:
        medium.send(0.0, Channel(0, V2G), b"x")
    assert medium.closed == 1
    model = LinkModel({c: ChannelImpairments() for c in link_channels(1)}, np.random.default_rng(0).spawn(2))
    with InProcessTransport(model) as tr:
        tr.send(0.0, Channel(0, G2V), b"abc")
    assert tr.stats()[Channel(0, G2V)].sent == 1  # statistics survive close


def test_deliveries_and_channels_are_named():
    model = LinkModel({c: ChannelImpairments(latency_s=0.25) for c in link_channels(2)}, np.random.default_rng(0).spawn(4))
    tr = InProcessTransport(model)
    tr.send(1.0, Channel(1, V2G), b"down")
    tr.send(1.0, Channel(0, G2V), b"up")
    assert tr.deliver_due(1.2) is None
    d = tr.deliver_due(1.25)
    assert isinstance(d, Delivery)
    assert (d.channel, d.data, d.t_sent_s, d.t_deliver_s) == (Channel(1, V2G), b"down", 1.0, 1.25)
    assert d.channel.index == 1 and d.channel.direction == V2G
    assert tr.deliver_due(1.25).channel == Channel(0, G2V)
    st = tr.stats()
    assert st[Channel(1, V2G)].latencies_s == (0.25,) and st[Channel(0, V2G)].sent == 0
    with pytest.raises(TypeError):
        Transport()  # an interface: the medium must implement it


def _run(getters: bool, tmp_path):
    """An impaired, signed run; with ``getters`` every getter is called at every tick."""
    ids = ("A1", "A2", "A3")
    net = make(tmp_path, ids=ids, seed=5, signing={"key_hex": KEY},
               impairments={"loss": 0.2, "latency_s": 0.3, "jitter_s": 0.1, "reorder": 0.05})
    n = int(round(20.0 / DT))
    from harness.link.link_bench import straight_plan, straight_states

    times = np.arange(n + 1) * DT
    states = [straight_states(ORIGIN, i, times) for i in range(len(ids))]
    for k, t in enumerate(times):
        t = float(t)
        for i, a in enumerate(ids):
            net.vehicle_tick(t, a, states[i][k])
        net.advance(t)
        if k % 200 == 0:
            net.send_plans(t, {a: straight_plan(a, i, t) for i, a in enumerate(ids)})
            net.send_coordination(t, {a: 100.0 + t for a in ids})
        if getters:
            for a in ids:
                net.vehicle_plan(a)
                net.vehicle_setpoint(a)
                net.vehicle_rates(a)
            net.heard_plans()
            net.ground_states(t + 0.01)
            net.ground_fix_times()
            net.ground_altitudes()
            net.ground_coordination()
            net.stats()
    coord = net.take_coordination()
    net.close()
    return net.stats(), (tmp_path / "link.tlog").read_bytes(), coord


def test_getters_have_no_side_effects(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    quiet = _run(False, tmp_path / "a")
    asked = _run(True, tmp_path / "b")
    strip = lambda s: json.dumps(s, sort_keys=True).replace(str(tmp_path / "a"), "").replace(str(tmp_path / "b"), "")  # noqa: E731
    assert strip(asked[0]) == strip(quiet[0])
    assert asked[1] == quiet[1] and asked[2] == quiet[2]
    assert quiet[0]["plans"]["A1"]["sent"] == 5 and quiet[2]  # the run did exchange plans and values
