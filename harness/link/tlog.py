"""The link's byte sinks: the .tlog file and the live UDP mirror to a real ground station.

A tlog is what QGroundControl and MAVProxy write: per packet, an 8-byte big-endian timestamp (us since
the Unix epoch) followed by the raw MAVLink bytes. Stamps are simulated time mapped to a fixed epoch
(codec.SIM_EPOCH_UNIX_S), so the same run gives the same file.
"""
from __future__ import annotations

import os
import socket
import struct
import time
from pathlib import Path

_STAMP = struct.Struct(">Q")


class TlogWriter:
    """Streams records to ``<path>.partial`` and renames it to ``path`` on close.

    A run killed midway leaves only the clearly marked ``.partial`` file, never a truncated tlog under
    the final name.
    """

    def __init__(self, path: Path) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.partial = self.path.with_name(self.path.name + ".partial")
        self._f = open(self.partial, "wb")
        self.records = 0
        self.bytes = 0

    def write(self, usec: int, data: bytes) -> None:
        self._f.write(_STAMP.pack(usec))
        self._f.write(data)
        self.records += 1
        self.bytes += len(data)

    def flush(self) -> None:
        self._f.flush()

    def close(self) -> None:
        if self._f.closed:
            return
        self._f.flush()
        os.fsync(self._f.fileno())
        self._f.close()
        os.replace(self.partial, self.path)


def parse_udpout(spec: str) -> tuple[str, int]:
    """``udpout:HOST:PORT`` -> (host, port); anything else is a one-line error."""
    parts = spec.split(":")
    if len(parts) != 3 or parts[0] != "udpout" or not parts[1]:
        raise ValueError(f"link mirror {spec!r}: expected udpout:HOST:PORT (e.g. udpout:127.0.0.1:14550)")
    try:
        port = int(parts[2])
    except ValueError:
        raise ValueError(f"link mirror {spec!r}: port {parts[2]!r} is not a number") from None
    if not 0 < port < 65536:
        raise ValueError(f"link mirror {spec!r}: port {port} out of range 1..65535")
    return parts[1], port


class UdpMirror:
    """Sends every tlog'd packet as one UDP datagram to a ground station listening with ``udpin``."""

    def __init__(self, spec: str) -> None:
        host, port = parse_udpout(spec)
        try:
            self._addr = socket.getaddrinfo(host, port, socket.AF_INET, socket.SOCK_DGRAM)[0][4]
        except socket.gaierror as exc:
            raise ValueError(f"link mirror {spec!r}: cannot resolve host {host!r} ({exc})") from None
        self.spec = spec
        self._sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.datagrams = 0
        self.errors = 0

    def write(self, data: bytes) -> None:
        try:
            self._sock.sendto(data, self._addr)
            self.datagrams += 1
        except OSError:
            # Nobody listening (ICMP port unreachable) must not stop a run: the mirror is for watching.
            self.errors += 1

    def close(self) -> None:
        self._sock.close()


class WallClockPacer:
    """Holds simulated time back to the wall clock (for --realtime): sim time t_s is reached no earlier
    than t_s - t_first seconds after the first call."""

    def __init__(self) -> None:
        self._t0_sim: float | None = None
        self._t0_wall = 0.0

    def pace(self, t_s: float) -> None:
        now = time.monotonic()
        if self._t0_sim is None:
            self._t0_sim, self._t0_wall = t_s, now
            return
        ahead = (t_s - self._t0_sim) - (now - self._t0_wall)
        if ahead > 0.0:
            time.sleep(ahead)
