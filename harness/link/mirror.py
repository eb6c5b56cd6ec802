"""The live mirror: every packet the aircraft sent (main channels as the ground received them, and their
watcher channels' answers), as UDP datagrams to a real ground station.

A ground station listening with ``udpin`` (``mavproxy.py --master=udpin:127.0.0.1:14550``) sees the
fleet as if it were on the harness's radio. The socket is bound to loopback when the ground station is
on this machine (never to every interface), or to the one local address that routes to a remote
one; it is connected, so it only hears from that ground station. What the watcher sends back (its
HEARTBEAT, REQUEST_DATA_STREAM, commands) is read, so it never piles up in the socket, and is counted
by message type; whether it is routed to the aircraft's watcher channels is the network's choice.
"""
from __future__ import annotations

import socket

from harness.link.settings import is_loopback, resolve_udpout

MAX_DATAGRAMS_PER_POLL = 256  # bounds one poll's work if a watcher floods the port


class UdpMirror:
    """Sends each packet as one datagram to ``udpout:HOST:PORT``; :meth:`poll` reads the replies."""

    def __init__(self, spec: str) -> None:
        host, port = resolve_udpout(spec, "link.mirror")
        self.spec = spec
        self._sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            if is_loopback(host):
                self._sock.bind(("127.0.0.1", 0))
            # connect() fixes the peer (only its datagrams are received) and, for a remote peer, binds
            # the socket to the local address of the route to it rather than to 0.0.0.0.
            self._sock.connect((host, port))
        except OSError as exc:
            self._sock.close()
            raise ValueError(f"link.mirror={spec!r}: cannot open the socket ({exc.strerror})") from None
        self._sock.setblocking(False)
        self.datagrams = 0
        self.errors = 0
        self.received = 0

    @property
    def local_address(self) -> tuple[str, int]:
        """(address, port) the mirror sends from and the watcher replies to."""
        return self._sock.getsockname()

    def write(self, data: bytes) -> None:
        try:
            self._sock.send(data)
            self.datagrams += 1
        except OSError:
            # Nobody listening (ICMP port unreachable) must not stop a run: the mirror is for watching.
            self.errors += 1

    def poll(self) -> list[bytes]:
        """Every datagram the watcher has sent since the last poll (non-blocking)."""
        out = []
        for _ in range(MAX_DATAGRAMS_PER_POLL):
            try:
                out.append(self._sock.recv(65535))
            except BlockingIOError:
                break
            except OSError:
                self.errors += 1  # a refused send is reported on the next receive: nothing to read
                break
        self.received += len(out)
        return out

    def close(self) -> None:
        self._sock.close()
