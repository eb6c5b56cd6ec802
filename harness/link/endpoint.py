"""One MAVLink endpoint: a pymavlink ``MAVLink`` object and the checks a receiver applies to each packet.

The checks are pymavlink's, in its order (header and length, the X.25 CRC with the message's
CRC_EXTRA, the MAVLink 2 signature with its replay window), plus one pymavlink leaves to the
application: the *link id* in a signature must be the link its source sends on. The ground signs what
it sends to aircraft i with link id i, and aircraft i signs with link id i, so a signed packet
recorded on one aircraft's link and replayed on another's is rejected (``rejected_wrong_link``)
although its key and timestamp are good; packets the ground routes between aircraft keep their
sender's link id, which is the sender's own link, and are accepted.
"""
from __future__ import annotations

import hashlib
from collections.abc import Mapping

from harness.link import codec
from harness.link import mavlink_dialect as mav2

VERIFIED = object()  # Endpoint.decode: accepted, not unpacked


class RxCounters:
    """What one receiver saw on one channel (as a real ground station or autopilot would count it)."""

    __slots__ = ("received", "crc_failures", "rejected_unsigned", "rejected_wrong_key", "rejected_replayed",
                 "rejected_wrong_link", "rejected_sysid", "other_errors", "unknown_msgid", "out_of_order", "seq_gaps",
                 "duplicate_seq", "not_for_me", "_last_seq")

    def __init__(self) -> None:
        self.received = 0
        self.crc_failures = 0
        self.rejected_unsigned = 0
        self.rejected_wrong_key = 0
        self.rejected_replayed = 0
        self.rejected_wrong_link = 0  # signed on another aircraft's link: copied from there
        self.rejected_sysid = 0  # a command from a system other than the configured GCS (SYSID_MYGCS)
        self.other_errors = 0  # bad header, length or flags (not produced by the link model's bit errors)
        self.unknown_msgid = 0
        self.out_of_order = 0
        self.seq_gaps = 0  # packets missing by sequence number, as MAVProxy's link stats infer loss
        self.duplicate_seq = 0
        self.not_for_me = 0
        self._last_seq: dict[tuple[int, int], int] = {}

    def seq(self, src: tuple[int, int], seq: int) -> None:
        last = self._last_seq.get(src)
        if last is None:
            self._last_seq[src] = seq
            return
        d = (seq - last) & 0xFF
        if d == 0:
            self.duplicate_seq += 1
        elif d >= 128:
            self.out_of_order += 1
        else:
            self.seq_gaps += d - 1
            self._last_seq[src] = seq

    def errors(self) -> int:
        """Packets rejected by CRC, signature or framing (SYS_STATUS.errors_comm)."""
        return (self.crc_failures + self.rejected_unsigned + self.rejected_wrong_key + self.rejected_replayed
                + self.rejected_wrong_link + self.other_errors)

    def as_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.__slots__ if not k.startswith("_")}


class Endpoint:
    """One pymavlink MAVLink object plus its receive bookkeeping.

    link_id: the signing link id this endpoint signs with. source_links: {source system id: the link
    id its signed packets must carry}; other sources' packets must carry ``default_link`` (None: not
    checked).
    """

    __slots__ = ("mav", "rx", "key", "source_links", "default_link")

    def __init__(self, system_id: int, component_id: int, link_id: int, key: bytes | None,
                 source_links: Mapping[int, int] | None = None, default_link: int | None = None) -> None:
        self.mav = mav2.MAVLink(None, system_id, component_id)
        self.rx = RxCounters()
        self.key = key
        self.source_links = dict(source_links or {})
        self.default_link = default_link
        if key is not None:
            s = self.mav.signing
            s.secret_key = key
            s.link_id = link_id
            s.sign_outgoing = True
            s.allow_unsigned_callback = None  # reject every unsigned packet

    def encode(self, t_s: float, msg) -> bytes:
        if self.key is not None:
            # Signing timestamps follow simulated time (deterministic) and never go backwards.
            s = self.mav.signing
            ts = codec.signing_timestamp(t_s)
            if ts > s.timestamp:
                s.timestamp = ts
        return codec.pack(self.mav, msg)

    def decode(self, t_s: float, data: bytes, full: bool = True):
        """Check one received packet and, if ``full``, decode it.

        Returns the accepted message (full), :data:`VERIFIED` (accepted, not unpacked) or None
        (rejected, counted by reason). Both ways apply the same checks in the same order.
        """
        rx = self.rx
        stream_key = old_ts = None
        if self.key is not None:
            s = self.mav.signing
            ts = codec.signing_timestamp(t_s)
            if ts > s.timestamp:
                s.timestamp = ts
            if len(data) > 22 and data[0] == 0xFD and data[2] & 0x01:
                stream_key = (data[-13], data[5], data[6])
                old_ts = s.stream_timestamps.get(stream_key)
        if full:
            # One delivery is one whole packet (datagram semantics, as mavutil's UDP links parse each
            # datagram), so the packet goes straight to pymavlink's decode.
            try:
                m = self.mav.decode(bytearray(data))
            except mav2.MAVError as exc:
                self._count_error(str(exc.message), data, stream_key, old_ts)
                return None
            if m._type.startswith("UNKNOWN_"):
                rx.unknown_msgid += 1  # pymavlink skips CRC and signature for ids it does not know
                return None
            h = m._header
            src, seq = (h.srcSystem, h.srcComponent), h.seq
            result = m
        else:
            reason = self._verify(data)
            if reason is not None:
                if reason == "unknown":
                    rx.unknown_msgid += 1
                else:
                    self._count_error(reason, data, stream_key, old_ts)
                return None
            src, seq = (data[5], data[6]), data[4]
            result = VERIFIED
        if stream_key is not None and self.source_links.get(src[0], self.default_link) not in (None, stream_key[0]):
            rx.rejected_wrong_link += 1
            self._restore_stream(stream_key, old_ts)
            return None
        rx.received += 1
        rx.seq(src, seq)
        return result

    def _verify(self, data: bytes) -> str | None:
        """pymavlink's acceptance checks for a MAVLink 2 packet without unpacking its payload (the
        ground does not use every message it receives, but must still reject what a GCS would);
        returns None if accepted, else the reason pymavlink would give."""
        n = len(data)
        if n < 12:
            return "Unable to unpack MAVLink header"
        signed = data[2] & 0x01
        siglen = 13 if signed else 0
        if data[1] != n - 12 - siglen:
            return "invalid MAVLink message length"
        cls = mav2.mavlink_map.get(data[7] | data[8] << 8 | data[9] << 16)
        if cls is None:
            return "unknown"
        end = n - siglen - 2
        crc = data[end] | data[end + 1] << 8
        if crc != mav2.x25crc(data[1:end] + bytes((cls.crc_extra,))).crc:
            return "invalid MAVLink CRC"
        if self.key is not None:
            if not signed or not self.mav.check_signature(bytearray(data), data[5], data[6]):
                return "Invalid signature"
        return None

    def _count_error(self, reason: str, data: bytes, stream_key, old_ts) -> None:
        rx = self.rx
        if reason.startswith("invalid MAVLink CRC"):
            rx.crc_failures += 1
        elif reason == "Invalid signature":
            self._classify_signature_failure(data, stream_key, old_ts)
        else:
            rx.other_errors += 1

    def _classify_signature_failure(self, data: bytes, stream_key, old_ts) -> None:
        rx = self.rx
        if not (data[2] & 0x01):
            rx.rejected_unsigned += 1
            return
        sig_ok = hashlib.sha256(self.key + data[:-6]).digest()[:6] == data[-6:]
        if sig_ok:
            rx.rejected_replayed += 1  # right key, timestamp not newer than the stream's: a replay
            return
        rx.rejected_wrong_key += 1
        # pymavlink records a packet's timestamp for its stream before checking the hash, so a forged
        # packet with a future timestamp would make every genuine packet after it look like a replay.
        # Undo that: a packet that failed authentication must not change the receiver's state.
        self._restore_stream(stream_key, old_ts)

    def _restore_stream(self, stream_key, old_ts) -> None:
        if stream_key is None:
            return
        s = self.mav.signing
        if old_ts is None:
            s.stream_timestamps.pop(stream_key, None)
        else:
            s.stream_timestamps[stream_key] = old_ts
