"""Consensus on the arrival time over a directed, time-varying communication graph with delays.

The coordination variable of vehicle i is xi_i, the team arrival time it currently believes in (s of
simulated time). It is exchanged as an ETA with a time stamp, ``(t_sent, from, to, eta = xi - t_sent)``,
so the receiver recovers ``xi_j = t_sent + eta`` exactly however long the message travelled: the delay
compensation of Ren & Beard style consensus with communication delays, ``theta_j(t - tau_ij) + v_ij``
(an absolute arrival time does not age). With ``compensate=False`` the receiver treats the ETA as current
(``t_recv + eta``): each delay then biases the team later by that delay.

Update (a weighted average with a positive self weight, the weights a_ij a receiver's trust in each
sender; projected as in Nedic-Ozdaglar-Parrilo constrained consensus):

    xi_i <- P_[lo_i, hi_i]( xi_i + gain * sum_j a_ij (xi_j - xi_i) / (1 + sum_j a_ij) )

lo_i is the earliest time vehicle i can arrive (v_max), hi_i the latest (v_min, or infinity when it may
lengthen its path). With 0 < gain <= 1 the weights are row-stochastic with a positive self weight, so on
a graph whose union over a bounded window has a spanning tree the values agree, and with the projections
they agree on a point all vehicles can meet when one exists.

Topologies: 'complete', 'ring' (i hears i-1, directed), 'bidirectional_ring', 'line' (i hears i-1, the
first is the root), or an explicit list of [from, to] edges; all over the scenario's vehicle order.
Repair without a central node: when a vehicle is inactive (dropped out or not joined), each of its
out-neighbours listens to its in-neighbours instead (a vehicle knows its neighbours' neighbours).

Pure: numpy only.
"""
from __future__ import annotations

import heapq
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

NAMED_TOPOLOGIES = ("complete", "ring", "bidirectional_ring", "line")


@dataclass(frozen=True, order=True)
class Message:
    """One coordination message. t_s: send time (s). eta_s: xi_sender - t_s (s)."""

    t_s: float
    sender: str
    receiver: str
    eta_s: float

    def as_tuple(self) -> tuple[float, str, str, float]:
        return (self.t_s, self.sender, self.receiver, self.eta_s)


def named_edges(name: str, vehicles: Sequence[str]) -> dict[str, tuple[str, ...]]:
    """In-neighbour sets {receiver: senders} of a named topology over ``vehicles`` (in order)."""
    n = len(vehicles)
    ins: dict[str, list[str]] = {v: [] for v in vehicles}
    if name == "complete":
        for v in vehicles:
            ins[v] = [u for u in vehicles if u != v]
    elif name in ("ring", "bidirectional_ring", "line"):
        for i, v in enumerate(vehicles):
            if n < 2:
                break
            if name != "line" or i > 0:
                ins[v].append(vehicles[(i - 1) % n])
            if name == "bidirectional_ring" and n > 2:
                ins[v].append(vehicles[(i + 1) % n])
    else:
        raise ValueError(f"unknown topology {name!r}; allowed: {', '.join(NAMED_TOPOLOGIES)} or a list of [from, to] edges")
    return {v: tuple(dict.fromkeys(s)) for v, s in ins.items()}


def parse_topology(spec: Any, vehicles: Sequence[str]) -> dict[str, tuple[str, ...]]:
    """A topology spec (name or list of [from, to] edges) as in-neighbour sets; bad ids are an error."""
    if isinstance(spec, str):
        return named_edges(spec, vehicles)
    if not isinstance(spec, (list, tuple)):
        raise ValueError(f"topology must be one of {', '.join(NAMED_TOPOLOGIES)} or a list of [from, to] edges, got {spec!r}")
    ins: dict[str, list[str]] = {v: [] for v in vehicles}
    for e in spec:
        if not (isinstance(e, (list, tuple)) and len(e) == 2):
            raise ValueError(f"topology edge {e!r} must be [from, to]")
        a, b = str(e[0]), str(e[1])
        for x in (a, b):
            if x not in ins:
                raise ValueError(f"topology edge {e!r}: unknown vehicle {x!r}; known: {', '.join(vehicles)}")
        if a != b and a not in ins[b]:
            ins[b].append(a)
    return {v: tuple(s) for v, s in ins.items()}


@dataclass(frozen=True)
class TimedTopology:
    """Piecewise-constant graph: ``schedule`` = ((t_from_s, in-neighbour sets), ...) sorted by time."""

    schedule: tuple[tuple[float, Mapping[str, tuple[str, ...]]], ...]

    def base(self, t_s: float) -> Mapping[str, tuple[str, ...]]:
        cur = self.schedule[0][1]
        for t0, edges in self.schedule:
            if t_s + 1e-9 >= t0:
                cur = edges
        return cur

    def in_neighbours(self, t_s: float, active: Sequence[str]) -> dict[str, tuple[str, ...]]:
        """Effective in-neighbours among ``active`` vehicles at t_s, with the local repair rule."""
        return repair(self.base(t_s), set(active))


def repair(ins: Mapping[str, tuple[str, ...]], active: set[str]) -> dict[str, tuple[str, ...]]:
    """Replace inactive senders by their own (active) in-neighbours, transitively; no self loops."""
    out: dict[str, tuple[str, ...]] = {}
    for r in ins:
        if r not in active:
            continue
        seen: set[str] = set()
        result: list[str] = []
        stack = list(ins[r])
        while stack:
            s = stack.pop(0)
            if s in seen or s == r:
                continue
            seen.add(s)
            if s in active:
                result.append(s)
            else:
                stack.extend(ins.get(s, ()))
        out[r] = tuple(result)
    return out


@dataclass
class DelayChannel:
    """Messages in flight. Each message arrives at t_sent + delay (delay per edge plus seeded jitter), or
    is lost with probability ``loss``. ``deliver(t)`` returns the messages due by t in arrival order."""

    delay_s: Mapping[tuple[str, str], float]
    default_delay_s: float
    jitter_s: float
    loss: float
    rng: np.random.Generator
    _queue: list[tuple[float, int, Message]] = field(default_factory=list)
    _count: int = 0

    def send(self, msg: Message) -> None:
        if self.loss > 0.0 and self.rng.random() < self.loss:
            return
        d = self.delay_s.get((msg.sender, msg.receiver), self.default_delay_s)
        if self.jitter_s > 0.0:
            d += float(self.rng.uniform(0.0, self.jitter_s))
        self._count += 1
        heapq.heappush(self._queue, (msg.t_s + d, self._count, msg))

    def deliver(self, t_s: float) -> list[Message]:
        out = []
        while self._queue and self._queue[0][0] <= t_s + 1e-9:
            out.append(heapq.heappop(self._queue)[2])
        return out


@dataclass
class ConsensusAgent:
    """One vehicle's consensus state: its value xi_s and the newest value heard from each neighbour."""

    vehicle: str
    xi_s: float
    compensate: bool = True
    heard: dict[str, tuple[float, float]] = field(default_factory=dict)  # sender -> (t_sent, xi_sender)

    def receive(self, msg: Message, t_recv_s: float) -> None:
        xi_j = msg.t_s + msg.eta_s if self.compensate else t_recv_s + msg.eta_s
        old = self.heard.get(msg.sender)
        if old is None or msg.t_s >= old[0]:  # reordered older messages do not overwrite newer ones
            self.heard[msg.sender] = (msg.t_s, xi_j)

    def neighbour_values(self, t_s: float, senders: Sequence[str], timeout_s: float) -> dict[str, float]:
        return {
            s: self.heard[s][1]
            for s in senders
            if s in self.heard and t_s - self.heard[s][0] <= timeout_s + 1e-9
        }

    def update(
        self,
        values: Mapping[str, float],
        weights: Mapping[str, float],
        gain: float,
        lo_s: float,
        hi_s: float,
    ) -> float:
        """One projected consensus step; returns the new xi_s."""
        num = 0.0
        den = 1.0
        for s, x in values.items():
            a = weights.get(s, 1.0)
            num += a * (x - self.xi_s)
            den += a
        xi = self.xi_s + gain * num / den
        self.xi_s = float(min(max(xi, lo_s), hi_s)) if lo_s <= hi_s else float(lo_s)
        return self.xi_s

    def disagreement_s(self, values: Mapping[str, float]) -> float:
        """Largest |xi_j - xi_i| over the values heard (0 with no neighbours)."""
        return max((abs(x - self.xi_s) for x in values.values()), default=0.0)
