"""The ground station's record of the link: the .tlog file, fed in time order.

A tlog is what QGroundControl and MAVProxy write: per packet, an 8-byte big-endian timestamp (us since
the Unix epoch) followed by the raw MAVLink bytes. Stamps are simulated time mapped to a fixed epoch
(codec.SIM_EPOCH_UNIX_S), so the same run gives the same file. Read it with
``mavlogdump.py --dialect harness_link link.tlog`` once the dialect is installed
(``python -m harness.link.dialect install``).
"""
from __future__ import annotations

import math
import os
import struct
from collections.abc import Sequence
from pathlib import Path

from harness.link import codec
from harness.link.mirror import UdpMirror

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


class GroundRecord:
    """Every packet the ground sent (stamped on sending) or received (stamped on arrival), to the tlog
    and the mirrors, in time order. The mirrors get only what the aircraft sent (a record's ``source``,
    the aircraft's index; None for the rest): a watcher must see the aircraft, not the harness's own
    ground station as one more system (MAVSDK lists every system it hears, and its default identity is
    the harness's 245/190). ``mirror`` gets every aircraft's packets, ``vehicle_mirrors[i]`` (if any)
    aircraft i's only.

    A plan sent at t is recorded before the telemetry that arrived just before t is delivered, so
    records are buffered and written in stamp order up to the time the link has reached.
    """

    def __init__(self, tlog: TlogWriter | None, mirror: UdpMirror | None,
                 vehicle_mirrors: Sequence[UdpMirror] = ()) -> None:
        self.tlog = tlog
        self.mirror = mirror
        self.vehicle_mirrors = list(vehicle_mirrors)
        self._records: list[tuple[int, int, bytes, int | None]] = []  # (usec, n, bytes, source)
        self._n = 0
        self._off = tlog is None and mirror is None and not self.vehicle_mirrors

    def add(self, t_s: float, data: bytes, source: int | None = None) -> None:
        """Record ``data`` at t_s (s); ``source``: the index of the aircraft that sent it (mirrored),
        None for the tlog only."""
        if self._off:
            return
        self._records.append((codec.tlog_usec(t_s), self._n, data, source))
        self._n += 1

    def flush(self, upto_s: float, to_disk: bool = False) -> None:
        """Write the records stamped up to ``upto_s`` (s; inf: all); ``to_disk`` flushes the file so
        ``mavlogdump.py -f link.tlog.partial`` can follow."""
        r = self._records
        if r:
            upto = math.inf if upto_s == math.inf else codec.tlog_usec(upto_s)
            r.sort()  # nearly sorted already: cheap
            k = len(r)
            if r[-1][0] > upto:
                k = next(i for i, rec in enumerate(r) if rec[0] > upto)
            tl, mi, vm = self.tlog, self.mirror, self.vehicle_mirrors
            for usec, _, data, source in r[:k]:
                if tl is not None:
                    tl.write(usec, data)
                if source is not None:
                    if mi is not None:
                        mi.write(data)
                    if vm:
                        vm[source].write(data)
            del r[:k]
        if to_disk and self.tlog is not None:
            self.tlog.flush()

    def close(self) -> None:
        self.flush(math.inf)
        if self.tlog is not None:
            self.tlog.close()
        if self.mirror is not None:
            self.mirror.close()
        for m in self.vehicle_mirrors:
            m.close()
