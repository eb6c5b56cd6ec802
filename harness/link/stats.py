"""The link's report: what the medium did, what each receiver counted, how far plans lagged.

Everything here is counted where it happens (a packet sent, rejected, a plan flown, an echo heard);
building the report reads the counters and changes nothing, so it can be called at any time.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from harness.link.transport import DIRECTIONS, G2V, V2G, Channel, ChannelStats

TRUST_REJECTIONS = ("rejected_unsigned", "rejected_wrong_key", "rejected_replayed", "rejected_wrong_link",
                    "rejected_sysid")


class PlanLag:
    """Simulated time (s) one aircraft flew an older plan than the newest the ground sent (stale), or
    none yet (missing), and the time the ground waited for the newest plan's echo."""

    __slots__ = ("newest_sent", "behind_since", "has_plan", "stale_s", "missing_s", "echo_since", "echo_wait_s")

    def __init__(self) -> None:
        self.newest_sent: int | None = None
        self.behind_since: float | None = None  # the aircraft is not flying newest_sent since then
        self.has_plan = False
        self.stale_s = 0.0
        self.missing_s = 0.0
        self.echo_since: float | None = None  # newest_sent not heard back since then
        self.echo_wait_s = 0.0

    def sent(self, t_s: float, pid: int) -> None:
        self.newest_sent = pid
        if self.behind_since is None:
            self.behind_since = t_s
        if self.echo_since is None:
            self.echo_since = t_s

    def flown(self, t_s: float, pid: int) -> None:
        """The aircraft started flying plan ``pid`` at t_s (s)."""
        if self.behind_since is not None:
            self._close(t_s)
            self.behind_since = None if pid == self.newest_sent else t_s
        self.has_plan = True

    def heard(self, t_s: float, pid: int) -> None:
        """The ground heard the aircraft's echo of plan ``pid`` at t_s (s)."""
        if self.echo_since is not None and pid == self.newest_sent:
            self.echo_wait_s += t_s - self.echo_since
            self.echo_since = None

    def _close(self, t_s: float) -> None:
        if self.has_plan:
            self.stale_s += t_s - self.behind_since
        else:
            self.missing_s += t_s - self.behind_since

    def totals(self, t_now_s: float) -> dict[str, float]:
        """The three times (s) up to t_now_s, open intervals included (without closing them)."""
        stale, missing, echo = self.stale_s, self.missing_s, self.echo_wait_s
        if self.behind_since is not None:
            open_s = max(0.0, t_now_s - self.behind_since)
            if self.has_plan:
                stale += open_s
            else:
                missing += open_s
        if self.echo_since is not None:
            echo += max(0.0, t_now_s - self.echo_since)
        return {"vehicle_plan_stale_s": stale, "vehicle_plan_missing_s": missing, "echo_wait_s": echo}


def latency_stats(lats: Sequence[float]) -> dict:
    if len(lats) == 0:
        return {"n": 0, "mean": None, "p95": None, "max": None}
    a = np.asarray(lats)
    return {"n": int(a.size), "mean": float(a.mean()), "p95": float(np.percentile(a, 95)), "max": float(a.max())}


def medium_dict(c: ChannelStats) -> dict:
    d = {"sent": c.sent, "lost": c.lost, "corrupted": c.corrupted, "duplicated": c.duplicated,
         "reordered": c.reordered, "bytes_sent": c.bytes_sent, "latency_s": latency_stats(c.latencies_s)}
    d.update({k: int(v) for k, v in c.extra.items()})
    return d


def channel_sections(ids: Sequence[str], receivers: Mapping[Channel, dict],
                     medium: Mapping[Channel, ChannelStats]) -> dict:
    """{direction: {aircraft: counters, "total": sums}}: the receiver's counts next to the medium's."""
    out: dict = {}
    for direction in DIRECTIONS:
        sec: dict = {}
        totals: dict = {}
        lat_all: list[float] = []
        for i, aid in enumerate(ids):
            ch = Channel(i, direction)
            d = dict(receivers[ch])
            m = medium.get(ch)
            if m is not None:
                d.update(medium_dict(m))
                lat_all.extend(m.latencies_s)
            sec[aid] = d
            for k, val in d.items():
                if isinstance(val, int):
                    totals[k] = totals.get(k, 0) + val
        totals["latency_s"] = latency_stats(lat_all)
        sec["total"] = totals
        out[direction] = sec
    return out


def trust_section(sections: dict, signing_enabled: bool) -> dict:
    """Rejections by reason, both ways, and those of commands (ground to aircraft) alone."""
    up, down = sections[G2V]["total"], sections[V2G]["total"]
    rej = {k: up.get(k, 0) + down.get(k, 0) for k in TRUST_REJECTIONS}
    return {"enabled": signing_enabled, **rej, "commands_rejected": {k: up.get(k, 0) for k in TRUST_REJECTIONS}}
