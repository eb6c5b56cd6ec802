"""Transports that carry MAVLink packets between the ground and each aircraft, in simulated time.

A transport moves opaque byte packets (one MAVLink packet each, as a UDP datagram or a radio frame
would) on numbered *channels*; it knows nothing about MAVLink. :class:`InProcessTransport` is the
default: a deterministic priority queue in simulated time whose :class:`LinkModel` applies the seeded
impairments of the scenario (latency, jitter, loss, reordering, duplication, bit errors). Another
medium (real UDP sockets, a radio model) only has to implement :class:`Transport`.

Times are seconds of simulated time; every random draw comes from the channel's own numpy Generator,
so a channel's impairments do not depend on the traffic of the others.
"""
from __future__ import annotations

import heapq
from dataclasses import dataclass
from typing import Protocol, Sequence

import numpy as np

# A packet chosen for reordering is swapped with the next packet sent on its channel; if none follows
# within this time (s) it is released on its own, so a quiet channel does not hold it forever.
REORDER_MAX_HOLD_S = 1.0
# MAVLink 2 header length: payload starts here. Bit errors are put in the payload or the checksum so
# the real X.25 CRC rejects them (an error in the length or flags bytes would instead desynchronise
# the parser and lose the next packet too, which would make the counters ambiguous).
_MAVLINK2_HEADER_LEN = 10
_MAVLINK2_SIGNATURE_LEN = 13


# A delivery is a plain tuple (hot path: ~150 packets per simulated second per five aircraft):
# (t_deliver_s, order, t_sent_s, channel, data). ``order`` breaks ties in sending order.
Delivery = tuple


class Transport(Protocol):
    """The medium between the ground and the aircraft."""

    def send(self, t_s: float, channel: int, data: bytes) -> None:
        """Hand one packet to channel ``channel`` at simulated time ``t_s`` (s)."""

    def deliver_due(self, t_s: float) -> Delivery | None:
        """The next packet due by ``t_s`` (in arrival order) as (t_deliver_s, order, t_sent_s, channel,
        data), or None when nothing more is due."""

    def flush(self) -> list[Delivery]:
        """Remove and return everything still in flight, in arrival order (used at close)."""


@dataclass(frozen=True)
class ChannelImpairments:
    """Impairments of one channel (one direction of one vehicle's link).

    latency_s: one-way delay (s); jitter_s: an extra delay uniform in [0, jitter_s] (s), FIFO
    preserved, as on a radio link; loss, reorder, duplicate, corrupt: probabilities per packet.
    """

    latency_s: float = 0.0
    jitter_s: float = 0.0
    loss: float = 0.0
    reorder: float = 0.0
    duplicate: float = 0.0
    corrupt: float = 0.0


@dataclass
class ChannelCounters:
    """What the link model did on one channel (ground truth of the medium, not what a receiver infers)."""

    sent: int = 0
    lost: int = 0
    corrupted: int = 0
    duplicated: int = 0
    reordered: int = 0
    bytes_sent: int = 0


class _Channel:
    __slots__ = ("imp", "rng", "counters", "last_deliver_s", "held", "latencies_s", "clean")

    def __init__(self, imp: ChannelImpairments, rng: np.random.Generator) -> None:
        self.imp = imp
        self.clean = imp == ChannelImpairments()  # a perfect link: no draws, delivered when sent
        self.rng = rng
        self.counters = ChannelCounters()
        self.last_deliver_s = -np.inf  # FIFO: nothing overtakes except a deliberately reordered packet
        self.held: Delivery | None = None  # a packet waiting to be swapped with the next one
        self.latencies_s: list[float] = []


class LinkModel:
    """Seeded impairments for every channel; decides each packet's fate when it is sent.

    Order of the draws per packet (fixed, so runs are reproducible): loss, jitter, duplicate,
    corrupt (per copy), reorder. A zero probability draws nothing, so an unimpaired link costs no
    random numbers.
    """

    def __init__(self, channels: Sequence[ChannelImpairments], rngs: Sequence[np.random.Generator]) -> None:
        if len(channels) != len(rngs):
            raise ValueError("LinkModel: one Generator per channel is needed")
        self._ch = [_Channel(imp, rng) for imp, rng in zip(channels, rngs)]

    def channel(self, i: int) -> _Channel:
        return self._ch[i]

    def __len__(self) -> int:
        return len(self._ch)

    def counters(self, i: int) -> ChannelCounters:
        return self._ch[i].counters

    def latencies(self, i: int) -> list[float]:
        """Latencies (s) of every packet delivered on channel i so far."""
        return self._ch[i].latencies_s

    def fate(self, t_s: float, channel: int, data: bytes) -> list[tuple[float, bytes]]:
        """(arrival time, bytes) of the copies one sent packet turns into (empty if lost), before
        reordering."""
        ch = self._ch[channel]
        imp = ch.imp
        c = ch.counters
        c.sent += 1
        c.bytes_sent += len(data)
        rng = ch.rng
        if imp.loss > 0.0 and rng.random() < imp.loss:
            c.lost += 1
            return []
        delay = imp.latency_s
        if imp.jitter_s > 0.0:
            delay += imp.jitter_s * rng.random()
        t_del = max(t_s + delay, ch.last_deliver_s)
        ch.last_deliver_s = t_del
        copies = 1
        if imp.duplicate > 0.0 and rng.random() < imp.duplicate:
            copies = 2
            c.duplicated += 1
        out = []
        for _ in range(copies):
            payload = data
            if imp.corrupt > 0.0 and rng.random() < imp.corrupt:
                payload = _flip_bit(data, rng)
                c.corrupted += 1
            out.append((t_del, payload))
        return out


def _flip_bit(data: bytes, rng: np.random.Generator) -> bytes:
    """One bit error in the payload or the checksum of a MAVLink 2 packet."""
    end = len(data)
    if len(data) > _MAVLINK2_HEADER_LEN and data[2] & 0x01:  # signed: keep the signature intact
        end -= _MAVLINK2_SIGNATURE_LEN
    start = _MAVLINK2_HEADER_LEN if end > _MAVLINK2_HEADER_LEN else 0
    i = int(rng.integers(start, end))
    b = bytearray(data)
    b[i] ^= 1 << int(rng.integers(0, 8))
    return bytes(b)


class InProcessTransport:
    """Deterministic in-process medium in simulated time, impaired by a :class:`LinkModel`.

    Packets come out in arrival-time order; ties keep the order they were sent in.
    """

    def __init__(self, model: LinkModel) -> None:
        self.model = model
        self._heap: list[Delivery] = []
        self._n = 0
        self._reorders = any(model.channel(i).imp.reorder > 0.0 for i in range(len(model)))

    def send(self, t_s: float, channel: int, data: bytes) -> None:
        ch = self.model.channel(channel)
        heap = self._heap
        if ch.clean:
            c = ch.counters
            c.sent += 1
            c.bytes_sent += len(data)
            heapq.heappush(heap, (t_s, self._n, t_s, channel, data))
            self._n += 1
            return
        copies = self.model.fate(t_s, channel, data)
        held = ch.held
        if held is not None:
            # The held packet goes right after this one (or alone if this one was lost).
            ch.held = None
            t_after = max([held[0]] + [t for t, _ in copies])
            ch.last_deliver_s = max(ch.last_deliver_s, t_after)
            for t, d in copies:
                heapq.heappush(heap, (t, self._n, t_s, channel, d))
                self._n += 1
            heapq.heappush(heap, (t_after, self._n, held[2], channel, held[4]))
            self._n += 1
            return
        if copies and ch.imp.reorder > 0.0 and ch.rng.random() < ch.imp.reorder:
            ch.counters.reordered += 1
            ch.held = (copies[0][0], -1, t_s, channel, copies[0][1])
            copies = copies[1:]  # a duplicate of a held packet arrives in the original's slot
        for t, d in copies:
            heapq.heappush(heap, (t, self._n, t_s, channel, d))
            self._n += 1

    def _release_stale_holds(self, t_s: float) -> None:
        for i in range(len(self.model)):
            ch = self.model.channel(i)
            h = ch.held
            if h is not None and t_s >= h[0] + REORDER_MAX_HOLD_S:
                heapq.heappush(self._heap, (h[0] + REORDER_MAX_HOLD_S, self._n, h[2], h[3], h[4]))
                self._n += 1
                ch.held = None

    def deliver_due(self, t_s: float) -> Delivery | None:
        if self._reorders:
            self._release_stale_holds(t_s)
        heap = self._heap
        if heap and heap[0][0] <= t_s:
            d = heapq.heappop(heap)
            self.model.channel(d[3]).latencies_s.append(d[0] - d[2])
            return d
        return None

    def flush(self) -> list[Delivery]:
        for i in range(len(self.model)):
            ch = self.model.channel(i)
            if ch.held is not None:
                h = ch.held
                heapq.heappush(self._heap, (h[0], self._n, h[2], h[3], h[4]))
                self._n += 1
                ch.held = None
        return [heapq.heappop(self._heap) for _ in range(len(self._heap))]
