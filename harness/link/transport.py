"""Transports that carry MAVLink packets between the ground and each aircraft, in simulated time.

A transport moves opaque byte packets (one MAVLink packet each, as a UDP datagram or a radio frame
would) on named *channels*, one per direction of each aircraft's link; it knows nothing about MAVLink.
:class:`InProcessTransport` is the default: a deterministic priority queue in simulated time whose
:class:`LinkModel` applies the seeded impairments of the scenario (latency, jitter, loss, reordering,
duplication, bit errors). Another medium (real UDP sockets, a radio model) only has to implement
:class:`Transport`, including its own :meth:`Transport.stats`, which the link's report shows.

Times are seconds of simulated time; every random draw comes from the channel's own numpy Generator,
so a channel's impairments do not depend on the traffic of the others.
"""
from __future__ import annotations

import abc
import heapq
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

V2G = "vehicle_to_ground"
G2V = "ground_to_vehicle"
DIRECTIONS = (V2G, G2V)

# A packet chosen for reordering is swapped with the next packet sent on its channel; if none follows
# within this time (s) it is released on its own, so a quiet channel does not hold it forever.
REORDER_MAX_HOLD_S = 1.0
# MAVLink 2 header length: payload starts here. Bit errors are put in the payload or the checksum so
# the real X.25 CRC rejects them (an error in the length or flags bytes would instead desynchronise
# the parser and lose the next packet too, which would make the counters ambiguous).
_MAVLINK2_HEADER_LEN = 10
_MAVLINK2_SIGNATURE_LEN = 13


class Channel(NamedTuple):
    """One direction of one aircraft's link: ``index`` is the aircraft's position in scenario order,
    ``direction`` is :data:`V2G` (telemetry, plan echoes) or :data:`G2V` (commands, plans)."""

    index: int
    direction: str


def link_channels(n_aircraft: int) -> list[Channel]:
    """Both channels of every aircraft, in scenario order (downlink first)."""
    return [Channel(i, d) for i in range(n_aircraft) for d in DIRECTIONS]


class Delivery(NamedTuple):
    """A packet arriving: when (s), a tie-breaker in sending order, when it was sent (s), where, what."""

    t_deliver_s: float
    order: int
    t_sent_s: float
    channel: Channel
    data: bytes


@dataclass(frozen=True)
class ChannelStats:
    """What a medium did on one channel (its ground truth, not what a receiver infers).

    latencies_s: delay (s) of every packet delivered so far. ``extra``: any further counters a
    transport keeps (shown in the report next to these).
    """

    sent: int = 0
    lost: int = 0
    corrupted: int = 0
    duplicated: int = 0
    reordered: int = 0
    bytes_sent: int = 0
    latencies_s: tuple[float, ...] = ()
    extra: Mapping[str, int] = field(default_factory=dict)


class Transport(abc.ABC):
    """The medium between the ground and the aircraft. A context manager: leaving it closes it."""

    @abc.abstractmethod
    def send(self, t_s: float, channel: Channel, data: bytes) -> None:
        """Hand one packet to ``channel`` at simulated time ``t_s`` (s)."""

    @abc.abstractmethod
    def deliver_due(self, t_s: float) -> Delivery | None:
        """The next packet due by ``t_s`` (s), in arrival order, or None when nothing more is due."""

    @abc.abstractmethod
    def flush(self) -> list[Delivery]:
        """Remove and return everything still in flight, in arrival order (used at close)."""

    @abc.abstractmethod
    def stats(self) -> dict[Channel, ChannelStats]:
        """What the medium did so far, per channel it has carried packets on. No side effects."""

    def close(self) -> None:  # noqa: B027 (an optional hook: most media hold nothing to release)
        """Release what the medium holds (sockets, files). Idempotent; the default holds nothing."""

    def __enter__(self) -> Transport:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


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


class _ChannelState:
    __slots__ = ("imp", "rng", "clean", "sent", "lost", "corrupted", "duplicated", "reordered", "bytes_sent",
                 "last_deliver_s", "held", "latencies_s")

    def __init__(self, imp: ChannelImpairments, rng: np.random.Generator) -> None:
        self.imp = imp
        self.clean = imp == ChannelImpairments()  # a perfect link: no draws, delivered when sent
        self.rng = rng
        self.sent = self.lost = self.corrupted = self.duplicated = self.reordered = self.bytes_sent = 0
        self.last_deliver_s = -np.inf  # FIFO: nothing overtakes except a deliberately reordered packet
        self.held: Delivery | None = None  # a packet waiting to be swapped with the next one
        self.latencies_s: list[float] = []

    def stats(self) -> ChannelStats:
        return ChannelStats(self.sent, self.lost, self.corrupted, self.duplicated, self.reordered, self.bytes_sent,
                            tuple(self.latencies_s))


class LinkModel:
    """Seeded impairments for every channel; decides each packet's fate when it is sent.

    Order of the draws per packet (fixed, so runs are reproducible): loss, jitter, duplicate,
    corrupt (per copy), reorder. A zero probability draws nothing, so an unimpaired link costs no
    random numbers.
    """

    def __init__(self, channels: Mapping[Channel, ChannelImpairments], rngs: Sequence[np.random.Generator]) -> None:
        if len(channels) != len(rngs):
            raise ValueError("LinkModel: one Generator per channel is needed")
        self._ch = {c: _ChannelState(imp, rng) for (c, imp), rng in zip(channels.items(), rngs)}

    @property
    def channels(self) -> tuple[Channel, ...]:
        return tuple(self._ch)

    def impairments(self, channel: Channel) -> ChannelImpairments:
        return self._ch[channel].imp

    def set_impairments(self, channel: Channel, imp: ChannelImpairments) -> None:
        """Change one channel's impairments from now on (an outage, a radio moving out of range)."""
        ch = self._ch[channel]
        ch.imp = imp
        ch.clean = imp == ChannelImpairments()

    def state(self, channel: Channel) -> _ChannelState:
        return self._ch[channel]

    def stats(self) -> dict[Channel, ChannelStats]:
        return {c: ch.stats() for c, ch in self._ch.items()}

    def fate(self, t_s: float, channel: Channel, data: bytes) -> list[tuple[float, bytes]]:
        """(arrival time, bytes) of the copies one sent packet turns into (empty if lost), before
        reordering."""
        ch = self._ch[channel]
        imp = ch.imp
        ch.sent += 1
        ch.bytes_sent += len(data)
        rng = ch.rng
        if imp.loss > 0.0 and rng.random() < imp.loss:
            ch.lost += 1
            return []
        delay = imp.latency_s
        if imp.jitter_s > 0.0:
            delay += imp.jitter_s * rng.random()
        t_del = max(t_s + delay, ch.last_deliver_s)
        ch.last_deliver_s = t_del
        copies = 1
        if imp.duplicate > 0.0 and rng.random() < imp.duplicate:
            copies = 2
            ch.duplicated += 1
        out = []
        for _ in range(copies):
            payload = data
            if imp.corrupt > 0.0 and rng.random() < imp.corrupt:
                payload = _flip_bit(data, rng)
                ch.corrupted += 1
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


class InProcessTransport(Transport):
    """Deterministic in-process medium in simulated time, impaired by a :class:`LinkModel`.

    Packets come out in arrival-time order; ties keep the order they were sent in.
    """

    def __init__(self, model: LinkModel) -> None:
        self.model = model
        self._heap: list[Delivery] = []
        self._n = 0
        self._reorders = any(model.impairments(c).reorder > 0.0 for c in model.channels)

    def _push(self, t_deliver_s: float, t_sent_s: float, channel: Channel, data: bytes) -> None:
        heapq.heappush(self._heap, Delivery(t_deliver_s, self._n, t_sent_s, channel, data))
        self._n += 1

    def send(self, t_s: float, channel: Channel, data: bytes) -> None:
        ch = self.model.state(channel)
        if ch.clean:
            ch.sent += 1
            ch.bytes_sent += len(data)
            self._push(t_s, t_s, channel, data)
            return
        copies = self.model.fate(t_s, channel, data)
        held = ch.held
        if held is not None:
            # The held packet goes right after this one (or alone if this one was lost).
            ch.held = None
            t_after = max([held.t_deliver_s] + [t for t, _ in copies])
            ch.last_deliver_s = max(ch.last_deliver_s, t_after)
            for t, d in copies:
                self._push(t, t_s, channel, d)
            self._push(t_after, held.t_sent_s, channel, held.data)
            return
        if copies and ch.imp.reorder > 0.0 and ch.rng.random() < ch.imp.reorder:
            ch.reordered += 1
            ch.held = Delivery(copies[0][0], -1, t_s, channel, copies[0][1])
            copies = copies[1:]  # a duplicate of a held packet arrives in the original's slot
        for t, d in copies:
            self._push(t, t_s, channel, d)

    def set_impairments(self, channel: Channel, imp: ChannelImpairments) -> None:
        """Change one channel's impairments from now on (see :meth:`LinkModel.set_impairments`)."""
        self.model.set_impairments(channel, imp)
        self._reorders = self._reorders or imp.reorder > 0.0

    def _release_stale_holds(self, t_s: float) -> None:
        for c in self.model.channels:
            ch = self.model.state(c)
            h = ch.held
            if h is not None and t_s >= h.t_deliver_s + REORDER_MAX_HOLD_S:
                self._push(h.t_deliver_s + REORDER_MAX_HOLD_S, h.t_sent_s, c, h.data)
                ch.held = None

    def deliver_due(self, t_s: float) -> Delivery | None:
        if self._reorders:
            self._release_stale_holds(t_s)
        heap = self._heap
        if heap and heap[0].t_deliver_s <= t_s:
            d = heapq.heappop(heap)
            self.model.state(d.channel).latencies_s.append(d.t_deliver_s - d.t_sent_s)
            return d
        return None

    def flush(self) -> list[Delivery]:
        for c in self.model.channels:
            ch = self.model.state(c)
            if ch.held is not None:
                h = ch.held
                self._push(h.t_deliver_s, h.t_sent_s, c, h.data)
                ch.held = None
        return [heapq.heappop(self._heap) for _ in range(len(self._heap))]

    def stats(self) -> dict[Channel, ChannelStats]:
        return self.model.stats()
