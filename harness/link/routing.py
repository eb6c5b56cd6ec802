"""Who gets each packet: deliveries to the aircraft and the ground, the ground as a MAVLink router.

Coordination values are routed as a MAVLink router routes a broadcast message: the same bytes,
signature included, go out on every other aircraft's link, so a value crosses two radio hops with
both links' losses and delays.

A ground station watching the live mirror is a second ground station on the ground's router. What
it sends is counted by message type and, with ``route_watcher`` (the default whenever there is a
mirror), routed to the watcher port of the aircraft it targets (every aircraft for a broadcast) and
recorded in the tlog. Routed packets and the ports' answers go straight between the router and the
ports, not through the link model, and never reach an aircraft's main channel: the experiment must
not depend on who watches (a packet on the simulated radio would change the seeded link draws, and a
command on the main channel the flight). Whatever a watcher's system id, it is never taken for the
harness's ground station.
"""
from __future__ import annotations

from collections.abc import Sequence

from harness.link import mavlink_dialect as mav2
from harness.link.ground import GroundLink
from harness.link.stats import PlanLag
from harness.link.tlog import GroundRecord
from harness.link.transport import G2V, Transport
from harness.link.vehicle import VehicleLink


class Router:
    """Moves packets between the transport and the endpoints of every link."""

    def __init__(self, vehicles: Sequence[VehicleLink], grounds: Sequence[GroundLink], transport: Transport,
                 record: GroundRecord, lags: Sequence[PlanLag]) -> None:
        self.vehicles = list(vehicles)
        self.grounds = list(grounds)
        self.transport = transport
        self.record = record
        self.lags = list(lags)
        self._by_sysid = {v.sysid: v for v in self.vehicles}
        self._watcher_parser = mav2.MAVLink(None)
        self._watcher_parser.robust_parsing = True
        self.watcher_messages: dict[str, int] = {}
        self.watcher_routed = 0

    def ground_send(self, t_s: float, index: int, data: bytes) -> None:
        """The ground sends ``data`` to aircraft ``index`` at t_s (s): recorded, then on the uplink."""
        self.record.add(t_s, data)  # the tlog only: the harness's own GCS is not mirrored
        self.transport.send(t_s, self.grounds[index].up, data)

    def deliver(self, t_s: float) -> None:
        """Run both ends' receive logic on every packet due by t_s (replies sent meanwhile included)."""
        tr = self.transport
        while (d := tr.deliver_due(t_s)) is not None:
            i = d.channel.index
            if d.channel.direction == G2V:
                self._to_vehicle(d.t_deliver_s, i, d.data)
            else:
                self._to_ground(d.t_deliver_s, i, d.data)

    def _to_vehicle(self, t_s: float, i: int, data: bytes) -> None:
        pid = self.vehicles[i].receive(t_s, data)
        if pid is not None:
            self.lags[i].flown(t_s, pid)

    def _to_ground(self, t_s: float, i: int, data: bytes) -> None:
        self.record.add(t_s, data, i)  # every byte the ground got, corrupt ones too (mavlogdump shows BAD_DATA)
        g = self.grounds[i]
        route, heard = g.receive(t_s, data)
        if heard is not None:
            self.lags[i].heard(t_s, heard)
        if route == "coordination":
            # Not recorded again: the tlog already holds the packet as received.
            for j, other in enumerate(self.grounds):
                if j != i:
                    g.coord_forwarded += 1
                    self.transport.send(t_s, other.up, data)

    def from_watcher(self, t_s: float, datagrams: Sequence[bytes], route: bool, only: int | None = None) -> None:
        """Count (and if ``route``, record and deliver at t_s to the watcher ports) what a watching
        ground station sent; ``only``: the index of the one aircraft its port shows (None: the fleet's)."""
        p = self._watcher_parser
        for dg in datagrams:
            try:
                msgs = p.parse_buffer(dg) or []
            except mav2.MAVError:
                msgs = []
            for m in msgs:
                name = m.get_type()
                self.watcher_messages[name] = self.watcher_messages.get(name, 0) + 1
                if not route or name == "BAD_DATA":
                    continue
                target = getattr(m, "target_system", 0)
                targets = self.vehicles if target == 0 else [v for v in (self._by_sysid.get(target),) if v is not None]
                if only is not None:
                    targets = [v for v in targets if v.index == only]
                raw = bytes(m.get_msgbuf())
                self.record.add(t_s, raw)
                for v in targets:
                    if v.port is not None:
                        self.watcher_routed += 1
                        v.port.receive(t_s, raw)
