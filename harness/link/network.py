"""The MAVLink 2 ground link: N aircraft and one ground station exchanging real pymavlink bytes.

Topology: each aircraft has its own point-to-point link to the ground (as with one telemetry radio per
aircraft), so two channels per aircraft: ``vehicle_to_ground`` (telemetry, plan echoes) and
``ground_to_vehicle`` (GCS heartbeat, setpoints, plans). Every MAVLink endpoint is its own pymavlink
``MAVLink`` object with its own sequence numbers, parser state and signing state: one per aircraft
(system id ``first_system_id + index``, component AUTOPILOT1) and, on the ground, one per link (system id
``gcs_system_id``, component MISSIONPLANNER, signing link id = the aircraft's index).

Plan exchange (what DMPC needs): the ground sends each aircraft its plan as the standard
SET_POSITION_TARGET_LOCAL_NED (the plan's reference now: position, velocity, acceleration) plus the
whole plan as HARNESS_PLAN_CHUNK messages (our dialect, see harness_link.xml for why). When an aircraft
has decoded a complete, newer plan it flies it and broadcasts it back on its telemetry link: the plans
the planner "hears" are therefore the plans the aircraft are really flying, with both links' losses
and delays in them. A plan that never arrives leaves the aircraft on its previous plan, whose time base
gives the predicted continuation (Plan.reference extrapolates past its end).

The ground's picture of the fleet comes only from decoded bytes: GLOBAL_POSITION_INT (1e-7 deg, mm,
cm/s) converted to local ENU with pymap3d and dead-reckoned to the query time, as a GCS map does.

Coordination (what the arrival planner's consensus needs): each aircraft broadcasts its agreed arrival
time as the standard NAMED_VALUE_FLOAT (name ``COORD_NAME``, value in s of mission time, time_boot_ms =
when it was sent) on its telemetry link. The ground routes it as a MAVLink router does a broadcast
message: the same bytes, signature included, go out on every other aircraft's link, so a value crosses
two radio hops with both links' losses and delays. Each aircraft decodes what reaches it; which senders
it listens to is the planner's (directed) communication graph. Why this message: it is the common set's
one-named-scalar-with-a-timestamp, which every ground station already shows and graphs (MAVProxy
``graph``, QGroundControl's MAVLink inspector, ``mavlogdump.py --types NAMED_VALUE_FLOAT``); its 18-byte
payload costs little at 1 Hz; the sender is the header's (signed) source system, and the send time is
the time stamp the consensus's delay compensation needs (seed 001 eq. 12). A dialect message would add
only a receiver field, which a broadcast on a shared graph does not need, and no GCS would display it.
float32 resolves a mission time of 1000 s to 0.06 ms.

The .tlog is the ground station's: packets received from the aircraft (stamped on arrival) and
packets the ground sent (stamped on sending), in time order. The live mirror sends the same stream.
"""
from __future__ import annotations

import hashlib
import math
from pathlib import Path
from typing import Sequence

import numpy as np

from planners.base import Plan, VehicleState

from . import codec
from . import mavlink_dialect as mav2
from .tlog import TlogWriter, UdpMirror, WallClockPacer
from .transport import ChannelImpairments, InProcessTransport, LinkModel, Transport

V2G = "vehicle_to_ground"
G2V = "ground_to_vehicle"
GCS_COMPONENT = mav2.MAV_COMP_ID_MISSIONPLANNER
VEHICLE_COMPONENT = mav2.MAV_COMP_ID_AUTOPILOT1
GCS_HEARTBEAT_PERIOD_US = 1_000_000  # a GCS sends HEARTBEAT at 1 Hz on every link
# The aircraft's echo of a plan is the ground's acknowledgement: until it is heard, the ground sends
# the plan's chunks again every PLAN_RETRY_S (s), as a stop-and-wait ARQ. One second is longer than a
# round trip on a telemetry radio and short against a planner step of several seconds.
PLAN_RETRY_S = 1.0
# Messages the ground unpacks; it checks CRC and signature of every other one without unpacking it.
_GROUND_DECODES = frozenset((mav2.MAVLINK_MSG_ID_HEARTBEAT, mav2.MAVLINK_MSG_ID_GLOBAL_POSITION_INT,
                             mav2.MAVLINK_MSG_ID_HARNESS_PLAN_CHUNK, mav2.MAVLINK_MSG_ID_NAMED_VALUE_FLOAT))
COORD_NAME = "ARR_T"  # NAMED_VALUE_FLOAT name of the agreed arrival time (s); at most 10 characters
VERIFIED = object()  # _Endpoint.decode: accepted, not unpacked
_TELEMETRY = ("heartbeat", "sys_status", "global_position_int", "local_position_ned", "attitude", "vfr_hud")


def load_signing_key(signing) -> bytes | None:
    """The 32-byte secret key from ``harness.scenario.Signing`` (key_hex or a file holding hex)."""
    if signing.key_hex and signing.key_file:
        raise ValueError("link.signing: set key_hex or key_file, not both")
    if signing.key_file:
        p = Path(signing.key_file).expanduser()
        try:
            text = p.read_text().strip()
        except OSError as exc:
            raise ValueError(f"link.signing.key_file {str(p)!r}: cannot read ({exc.strerror})") from None
        return _key_from_hex(text, f"link.signing.key_file {str(p)!r}")
    if signing.key_hex:
        return _key_from_hex(signing.key_hex.strip(), "link.signing.key_hex")
    return None


def _key_from_hex(text: str, where: str) -> bytes:
    try:
        key = bytes.fromhex(text)
    except ValueError:
        raise ValueError(f"{where}: not hexadecimal (expected 64 hex characters)") from None
    if len(key) != 32:
        raise ValueError(f"{where}: {len(key)} bytes; a MAVLink 2 key is 32 bytes (64 hex characters)")
    return key


def _name(m) -> str:
    """A MAVLink char[] field as text (pymavlink gives str or bytes, NUL-padded)."""
    n = m.name
    if isinstance(n, (bytes, bytearray)):
        n = n.decode("ascii", "replace")
    return n.rstrip("\x00")


class RxCounters:
    """What one receiver saw on one channel (as a real ground station or autopilot would count it)."""

    __slots__ = ("received", "crc_failures", "rejected_unsigned", "rejected_wrong_key", "rejected_replayed",
                 "other_errors", "unknown_msgid", "out_of_order", "seq_gaps", "duplicate_seq", "not_for_me",
                 "_last_seq")

    def __init__(self) -> None:
        self.received = 0
        self.crc_failures = 0
        self.rejected_unsigned = 0
        self.rejected_wrong_key = 0
        self.rejected_replayed = 0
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

    def as_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.__slots__ if not k.startswith("_")}


class _Endpoint:
    """One pymavlink MAVLink object plus its receive bookkeeping."""

    __slots__ = ("mav", "rx", "key")

    def __init__(self, system_id: int, component_id: int, link_id: int, key: bytes | None) -> None:
        self.mav = mav2.MAVLink(None, system_id, component_id)
        self.rx = RxCounters()
        self.key = key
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
        (rejected, counted by reason). Both ways apply the same checks in pymavlink's order: header
        and length, the X.25 CRC with the message's CRC_EXTRA, then the MAVLink 2 signature.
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
        s = self.mav.signing
        if stream_key is not None:
            if old_ts is None:
                s.stream_timestamps.pop(stream_key, None)
            else:
                s.stream_timestamps[stream_key] = old_ts


class _Vehicle:
    """The aircraft side of one link."""

    __slots__ = ("index", "aircraft_id", "sysid", "ep", "sched_period_us", "sched_next_us", "next_due_us",
                 "plan", "plan_id", "assembler", "setpoint", "armed", "mode_override",
                 "plans_decoded", "plan_stale_calls", "plan_missing_calls", "last_gcs_heartbeat_s",
                 "coord_inbox", "coord_sent", "coord_received")

    def __init__(self, index: int, aircraft_id: str, sysid: int, key: bytes | None, periods_us: list[int]) -> None:
        self.index = index
        self.aircraft_id = aircraft_id
        self.sysid = sysid
        self.ep = _Endpoint(sysid, VEHICLE_COMPONENT, index, key)
        self.sched_period_us = periods_us  # 0 = message off
        self.sched_next_us = [0 if p > 0 else math.inf for p in periods_us]
        self.next_due_us = min(self.sched_next_us)
        self.plan: Plan | None = None
        self.plan_id: int | None = None
        self.assembler = codec.PlanAssembler(aircraft_id)
        self.setpoint: codec.Setpoint | None = None
        self.armed = True
        self.mode_override: str | None = None
        self.plans_decoded = 0
        self.plan_stale_calls = 0
        self.plan_missing_calls = 0
        self.last_gcs_heartbeat_s: float | None = None
        self.coord_inbox: list[tuple[float, str, str, float]] = []  # (t_sent, sender, self, value), not yet taken
        self.coord_sent = 0
        self.coord_received = 0


class _GroundLink:
    """The ground side of one link."""

    __slots__ = ("ep", "fix", "heard", "heard_id", "assembler", "plans_heard", "heard_stale_calls",
                 "last_heartbeat", "plan_id_sent", "plans_sent", "plan_sent", "retry_at_s", "plan_retries",
                 "coord", "coord_heard", "coord_forwarded")

    def __init__(self, gcs_sysid: int, index: int, aircraft_id: str, key: bytes | None) -> None:
        self.ep = _Endpoint(gcs_sysid, GCS_COMPONENT, index, key)
        self.fix: codec.Fix | None = None
        self.heard: Plan | None = None
        self.heard_id: int | None = None
        self.assembler = codec.PlanAssembler(aircraft_id)
        self.plans_heard = 0
        self.heard_stale_calls = 0
        self.last_heartbeat = None
        self.plan_id_sent: int | None = None
        self.plans_sent = 0
        self.plan_sent: Plan | None = None
        self.retry_at_s = math.inf  # next retransmission of the unacknowledged plan
        self.plan_retries = 0
        self.coord: tuple[float, float] | None = None  # newest (t_sent, value) heard from this aircraft
        self.coord_heard = 0
        self.coord_forwarded = 0


class MavLinkNetwork:
    """Ground station + aircraft over real MAVLink 2 bytes, in simulated time.

    cfg: harness.scenario.Link. aircraft_ids: in scenario order (index i gets system id
    cfg.first_system_id + i). origin: harness.scenario.Origin of the local ENU frame. rng: the link's
    Generator (one child stream per channel is spawned from it). tlog_path: where to write the tlog
    (None: no tlog). mirror: ``udpout:HOST:PORT`` for a live ground station (overrides cfg.mirror).
    realtime: hold simulated time to the wall clock in :meth:`advance`.
    transport: another medium than the default in-process one (its channels are 2*i: aircraft i to
    ground, 2*i+1: ground to aircraft i).
    """

    def __init__(self, cfg, aircraft_ids: Sequence[str], origin, rng: np.random.Generator,
                 tlog_path: Path | None, mirror: str | None = None, realtime: bool = False,
                 transport: Transport | None = None) -> None:
        ids = list(aircraft_ids)
        if not ids:
            raise ValueError("MavLinkNetwork: no aircraft")
        if len(set(ids)) != len(ids):
            raise ValueError(f"MavLinkNetwork: duplicate aircraft ids in {ids}")
        last = cfg.first_system_id + len(ids) - 1
        if last > 254:
            raise ValueError(f"link.first_system_id={cfg.first_system_id}: {len(ids)} aircraft need system ids up to {last} (max 254)")
        if cfg.first_system_id <= cfg.gcs_system_id <= last:
            raise ValueError(f"link.gcs_system_id={cfg.gcs_system_id} collides with the aircraft system ids "
                             f"{cfg.first_system_id}..{last}")
        self.cfg = cfg
        self.ids = tuple(ids)
        self._origin = (float(origin.lat_deg), float(origin.lon_deg), float(origin.alt_m))
        self._key = load_signing_key(cfg.signing)
        rates = cfg.rates
        periods = []
        for name in _TELEMETRY:
            hz = float(getattr(rates, f"{name}_hz"))
            periods.append(int(round(1e6 / hz)) if hz > 0 else 0)
        self._vehicles = {aid: _Vehicle(i, aid, cfg.first_system_id + i, self._key, list(periods))
                          for i, aid in enumerate(ids)}
        self._by_index = [self._vehicles[aid] for aid in ids]
        self._by_sysid = {v.sysid: aid for aid, v in self._vehicles.items()}
        self._ground = [_GroundLink(cfg.gcs_system_id, i, aid, self._key) for i, aid in enumerate(ids)]
        imp = cfg.impairments
        ch_imp = ChannelImpairments(imp.latency_s, imp.jitter_s, imp.loss, imp.reorder, imp.duplicate, imp.corrupt)
        self._model: LinkModel | None = None
        if transport is None:
            self._model = LinkModel([ch_imp] * (2 * len(ids)), rng.spawn(2 * len(ids)))
            transport = InProcessTransport(self._model)
        self._transport = transport
        self._tlog = TlogWriter(Path(tlog_path)) if tlog_path is not None else None
        mirror = mirror if mirror is not None else cfg.mirror
        self._mirror = UdpMirror(mirror) if mirror else None
        self._pacer = WallClockPacer() if (realtime or cfg.realtime) else None
        self._records: list[tuple[int, int, bytes]] = []  # (usec, n, bytes), flushed in time order
        self._nrec = 0
        self._next_gcs_hb_us = 0
        self._retry_at_s = math.inf
        self._t_last_s = 0.0
        self._closed = False
        self._planner_steps = 0
        self._used_predicted = {aid: 0 for aid in ids}
        self._stale_states = {aid: 0 for aid in ids}
        self._injected = 0
        self._in_flight_at_close = 0

    # ---- aircraft side ---------------------------------------------------------------------------

    def vehicle_tick(self, t_s: float, aircraft_id: str, state) -> None:
        """Encode and send the telemetry of ``aircraft_id`` due at t_s (s) from its AircraftState.

        Cheap when nothing is due: one integer comparison. Rates come from cfg.rates; a message is sent
        at the first tick at or after its due time, and the next due time advances by whole periods so
        the mean rate is exact whatever the autopilot rate.
        """
        try:
            v = self._vehicles[aircraft_id]
        except KeyError:
            raise ValueError(f"vehicle_tick: unknown aircraft {aircraft_id!r}; known: {', '.join(self.ids)}") from None
        t_us = int(round(t_s * 1e6))
        if t_us < v.next_due_us:
            return
        ep = v.ep
        nxt = v.sched_next_us
        per = v.sched_period_us
        ch = 2 * v.index
        for k in range(6):
            if t_us < nxt[k]:
                continue
            if k == 0:
                msg = codec.heartbeat(ep.mav, v.armed, v.mode_override or ("GUIDED" if v.plan is not None else "CRUISE"))
            elif k == 1:
                g = ep.rx
                seen = g.received + g.seq_gaps
                drop = int(round(10000 * g.seq_gaps / seen)) if seen else 0
                msg = codec.sys_status(ep.mav, drop, g.crc_failures + g.rejected_unsigned
                                       + g.rejected_wrong_key + g.rejected_replayed + g.other_errors)
            elif k == 2:
                msg = codec.global_position_int(ep.mav, t_s, state)
            elif k == 3:
                msg = codec.local_position_ned(ep.mav, t_s, state)
            elif k == 4:
                msg = codec.attitude(ep.mav, t_s, state)
            else:
                msg = codec.vfr_hud(ep.mav, state)
            self._transport.send(t_s, ch, ep.encode(t_s, msg))
            n = nxt[k] + per[k]
            if n <= t_us:  # the caller ticks slower than this rate: skip, never burst
                n = t_us + per[k] - (t_us - nxt[k]) % per[k]
            nxt[k] = n
        v.next_due_us = min(nxt)

    def set_vehicle_status(self, aircraft_id: str, mode: str | None = None, armed: bool | None = None) -> None:
        """Override what the aircraft's HEARTBEAT reports (mode: one of codec.MODE_NUMBERS; None = automatic:
        GUIDED once it has a plan, CRUISE before)."""
        v = self._vehicles[aircraft_id]
        if mode is not None and mode not in codec.MODE_NUMBERS:
            raise ValueError(f"mode {mode!r}: known modes are {', '.join(codec.MODE_NUMBERS)}")
        v.mode_override = mode
        if armed is not None:
            v.armed = bool(armed)

    def vehicle_plan(self, aircraft_id: str) -> Plan | None:
        """The newest plan this aircraft has decoded (what its autopilot tracks); None before the first."""
        v = self._vehicles[aircraft_id]
        sent = self._ground[v.index].plan_id_sent
        if sent is not None and v.plan_id != sent:
            if v.plan is None:
                v.plan_missing_calls += 1
            else:
                v.plan_stale_calls += 1
        return v.plan

    def vehicle_setpoint(self, aircraft_id: str) -> codec.Setpoint | None:
        """The newest SET_POSITION_TARGET_LOCAL_NED this aircraft decoded (ENU, SI)."""
        return self._vehicles[aircraft_id].setpoint

    def _vehicle_receive(self, t_s: float, v: _Vehicle, data: bytes) -> None:
        m = v.ep.decode(t_s, data)
        if m is not None:
            t = m._type
            if t == "HARNESS_PLAN_CHUNK":
                if m.target_system != v.sysid or m.plan_system != v.sysid:
                    v.ep.rx.not_for_me += 1
                    return
                done = v.assembler.add(m)
                if done is None:
                    return
                pid, plan = done
                if codec.plan_id_newer(pid, v.plan_id):
                    v.plan, v.plan_id = plan, pid
                    v.plans_decoded += 1
                elif pid != v.plan_id:
                    return  # an old plan arriving late: never fly backwards
                # Publish the plan now being flown (the plan exchange DMPC needs, and the ground's
                # acknowledgement); a retransmission of the current plan means the echo was lost.
                for msg in codec.plan_chunks(v.ep.mav, v.plan, pid, v.sysid, 0):
                    self._transport.send(t_s, 2 * v.index, v.ep.encode(t_s, msg))
            elif t == "SET_POSITION_TARGET_LOCAL_NED":
                if m.target_system != v.sysid:
                    v.ep.rx.not_for_me += 1
                    return
                sp = codec.decode_setpoint(m)
                if v.setpoint is None or sp.t_s >= v.setpoint.t_s:
                    v.setpoint = sp
            elif t == "HEARTBEAT":
                if m.type == mav2.MAV_TYPE_GCS:
                    v.last_gcs_heartbeat_s = t_s
            elif t == "NAMED_VALUE_FLOAT":
                sender = self._by_sysid.get(m._header.srcSystem)
                if _name(m) != COORD_NAME or sender is None or sender == v.aircraft_id:
                    v.ep.rx.not_for_me += 1
                    return
                v.coord_received += 1
                v.coord_inbox.append((m.time_boot_ms * 1e-3, sender, v.aircraft_id, float(m.value)))

    def send_coordination(self, t_s: float, values: dict[str, float]) -> None:
        """Each aircraft in ``values`` broadcasts its coordination value (s of mission time) at t_s (s)."""
        for aid, value in values.items():
            v = self._vehicles.get(aid)
            if v is None:
                raise ValueError(f"send_coordination: unknown aircraft {aid!r}; known: {', '.join(self.ids)}")
            msg = v.ep.mav.named_value_float_encode(codec.time_boot_ms(t_s), COORD_NAME.encode(), float(value))
            v.coord_sent += 1
            self._transport.send(t_s, 2 * v.index, v.ep.encode(t_s, msg))

    def take_coordination(self) -> list[tuple[float, str, str, float]]:
        """Every coordination message the aircraft decoded since the last call, as (t_sent_s, sender,
        receiver, value), in scenario order of the receivers."""
        out = []
        for v in self._by_index:
            out.extend(v.coord_inbox)
            v.coord_inbox = []
        return out

    def ground_coordination(self) -> dict[str, tuple[float, float]]:
        """Newest coordination value the ground heard from each aircraft: {aircraft: (t_sent_s, value)}."""
        return {aid: g.coord for aid, g in zip(self.ids, self._ground) if g.coord is not None}

    # ---- ground side -----------------------------------------------------------------------------

    def send_plans(self, t_s: float, plans: dict[str, Plan]) -> None:
        """Send each aircraft its plan: a setpoint (the plan's reference at t_s) and the whole plan.

        All plans are checked before any is sent, so a bad plan raises without a partial send.
        """
        batch = []
        for aid, plan in plans.items():
            v = self._vehicles.get(aid)
            if v is None:
                raise ValueError(f"send_plans: unknown aircraft {aid!r}; known: {', '.join(self.ids)}")
            g = self._ground[v.index]
            pid = 0 if g.plan_id_sent is None else (g.plan_id_sent + 1) & 0xFFFF
            msgs = [codec.setpoint(g.ep.mav, t_s, v.sysid, plan)]
            msgs += codec.plan_chunks(g.ep.mav, plan, pid, v.sysid, v.sysid)
            batch.append((v, g, pid, plan, msgs))
        for v, g, pid, plan, msgs in batch:
            g.plan_id_sent, g.plan_sent = pid, plan
            g.plans_sent += 1
            g.retry_at_s = t_s + PLAN_RETRY_S
            self._retry_at_s = min(self._retry_at_s, g.retry_at_s)
            for msg in msgs:
                self._ground_send(t_s, v.index, g.ep.encode(t_s, msg))

    def _retransmit_plans(self, t_s: float) -> None:
        nxt = math.inf
        for g, v in zip(self._ground, self._by_index):
            if g.heard_id == g.plan_id_sent:
                g.retry_at_s = math.inf
                continue
            if t_s >= g.retry_at_s:
                g.plan_retries += 1
                for msg in codec.plan_chunks(g.ep.mav, g.plan_sent, g.plan_id_sent, v.sysid, v.sysid):
                    self._ground_send(t_s, v.index, g.ep.encode(t_s, msg))
                g.retry_at_s = t_s + PLAN_RETRY_S
            nxt = min(nxt, g.retry_at_s)
        self._retry_at_s = nxt

    def inject(self, t_s: float, aircraft_id: str, data: bytes, direction: str = G2V) -> None:
        """Put foreign bytes on one channel (a third transmitter: tests, attack scenarios); they go
        through the link model but not into the tlog, which holds only what the ground sent and got."""
        v = self._vehicles[aircraft_id]
        if direction not in (G2V, V2G):
            raise ValueError(f"inject: direction must be {G2V!r} or {V2G!r}")
        self._injected += 1
        self._transport.send(t_s, 2 * v.index + (1 if direction == G2V else 0), bytes(data))

    def _ground_send(self, t_s: float, index: int, data: bytes) -> None:
        self._record(t_s, data)
        self._transport.send(t_s, 2 * index + 1, data)

    def _ground_receive(self, t_s: float, index: int, data: bytes) -> None:
        g = self._ground[index]
        v = self._by_index[index]
        self._record(t_s, data)  # every byte the ground got, corrupt ones too (mavlogdump shows them as BAD_DATA)
        full = len(data) < 10 or data[0] != 0xFD or (data[7] | data[8] << 8 | data[9] << 16) in _GROUND_DECODES
        m = g.ep.decode(t_s, data, full)
        if m is None or m is VERIFIED:
            return
        if m._header.srcSystem != v.sysid:
            g.ep.rx.not_for_me += 1
            return
        if True:
            t = m._type
            if t == "GLOBAL_POSITION_INT":
                fix_t = m.time_boot_ms * 1e-3
                if g.fix is None or fix_t > g.fix.t_s:  # late or duplicated fixes never replace newer ones
                    g.fix = codec.decode_global_position_int(m, *self._origin)
            elif t == "HARNESS_PLAN_CHUNK":
                if m.plan_system != v.sysid:
                    return
                done = g.assembler.add(m)
                if done is not None and codec.plan_id_newer(done[0], g.heard_id):
                    g.heard_id, g.heard = done
                    g.plans_heard += 1
            elif t == "HEARTBEAT":
                g.last_heartbeat = (t_s, m.base_mode, m.custom_mode)
            elif t == "NAMED_VALUE_FLOAT" and _name(m) == COORD_NAME:
                g.coord_heard += 1
                t_sent = m.time_boot_ms * 1e-3
                if g.coord is None or t_sent >= g.coord[0]:
                    g.coord = (t_sent, float(m.value))
                # Routed like any broadcast: unchanged bytes on every other link (not in the tlog,
                # which already holds the packet as received).
                for j in range(len(self._ground)):
                    if j != index:
                        g.coord_forwarded += 1
                        self._transport.send(t_s, 2 * j + 1, data)

    def ground_states(self, t_s: float) -> dict[str, VehicleState]:
        """The ground's estimate (local ENU, 2-D) from decoded telemetry, dead-reckoned from the newest
        fix to t_s (s). Aircraft never heard are absent; VehicleState.t_s is t_s."""
        out = {}
        for aid, g in zip(self.ids, self._ground):
            f = g.fix
            if f is None:
                continue
            out[aid] = VehicleState(f.pos_m + f.vel_mps * (t_s - f.t_s), f.vel_mps.copy(), t_s)
        return out

    def ground_fix_times(self) -> dict[str, float]:
        """Time of validity (s) of the newest decoded position fix per aircraft (for staleness checks)."""
        return {aid: g.fix.t_s for aid, g in zip(self.ids, self._ground) if g.fix is not None}

    def ground_altitudes(self) -> dict[str, float]:
        """Newest decoded altitude per aircraft, m MSL."""
        return {aid: g.fix.alt_msl_m for aid, g in zip(self.ids, self._ground) if g.fix is not None}

    def heard_plans(self) -> dict[str, Plan]:
        """Newest plan heard back from each aircraft (what it is flying), for PlannerInput.plans."""
        out = {}
        for aid, g in zip(self.ids, self._ground):
            if g.heard is None:
                continue
            if g.heard_id != g.plan_id_sent:
                g.heard_stale_calls += 1
            out[aid] = g.heard
        return out

    def note_planner_inputs(self, t_s: float, used_predicted: Sequence[str], stale_states: Sequence[str]) -> None:
        """Count, per planner step, the aircraft whose plan (or state) the planner took from an older
        message's prediction because the newest had not arrived."""
        unknown = sorted((set(used_predicted) | set(stale_states)) - set(self.ids))
        if unknown:
            raise ValueError(f"note_planner_inputs: unknown aircraft {', '.join(map(repr, unknown))}; known: {', '.join(self.ids)}")
        self._planner_steps += 1
        for aid in used_predicted:
            self._used_predicted[aid] += 1
        for aid in stale_states:
            self._stale_states[aid] += 1

    # ---- time --------------------------------------------------------------------------------------

    def advance(self, t_s: float) -> None:
        """Deliver every packet due by t_s (s) and run both ends' receive logic; GCS heartbeats at 1 Hz."""
        t_us = int(round(t_s * 1e6))
        second = t_us >= self._next_gcs_hb_us
        if second:
            for g, v in zip(self._ground, self._by_index):
                hb = g.ep.mav.heartbeat_encode(mav2.MAV_TYPE_GCS, mav2.MAV_AUTOPILOT_INVALID, 0, 0, mav2.MAV_STATE_ACTIVE)
                self._ground_send(t_s, v.index, g.ep.encode(t_s, hb))
            self._next_gcs_hb_us += GCS_HEARTBEAT_PERIOD_US * (1 + (t_us - self._next_gcs_hb_us) // GCS_HEARTBEAT_PERIOD_US)
        self._deliver(t_s)
        if t_s >= self._retry_at_s:  # after the deliveries: an echo arriving now cancels the retry
            self._retransmit_plans(t_s)
            self._deliver(t_s)  # on a zero-latency link the retry lands in this tick
        self._flush_records(codec.tlog_usec(t_s))
        if second and self._tlog is not None:
            self._tlog.flush()  # once per simulated second: `mavlogdump.py -f link.tlog.partial` can follow
        self._t_last_s = t_s
        if self._pacer is not None:
            self._pacer.pace(t_s)

    def _deliver(self, t_s: float) -> None:
        """Run both ends' receive logic on every packet due by t_s (replies sent meanwhile included)."""
        tr = self._transport
        while (d := tr.deliver_due(t_s)) is not None:
            i, up = divmod(d[3], 2)
            if up:
                self._vehicle_receive(d[0], self._by_index[i], d[4])
            else:
                self._ground_receive(d[0], i, d[4])

    def _record(self, t_s: float, data: bytes) -> None:
        if self._tlog is None and self._mirror is None:
            return
        self._records.append((codec.tlog_usec(t_s), self._nrec, data))
        self._nrec += 1

    def _flush_records(self, upto_usec: float) -> None:
        """Write the buffered records stamped up to ``upto_usec`` in time order (a plan sent at t is
        recorded before the telemetry that arrived just before t is delivered, so order them here)."""
        r = self._records
        if not r:
            return
        r.sort()  # nearly sorted already: cheap
        k = len(r)
        if r[-1][0] > upto_usec:
            k = next(i for i, rec in enumerate(r) if rec[0] > upto_usec)
        tl, mi = self._tlog, self._mirror
        for usec, _, data in r[:k]:
            if tl is not None:
                tl.write(usec, data)
            if mi is not None:
                mi.write(data)
        del r[:k]

    # ---- report --------------------------------------------------------------------------------------

    def stats(self) -> dict:
        """The report's link section (stable keys). Per direction and aircraft: the link model's truth
        (sent, lost, corrupted, duplicated, reordered, latency) and the receiver's counts (received,
        CRC failures, signature rejections, out of order, gaps by sequence number)."""
        out: dict = {V2G: {}, G2V: {}}
        totals = {V2G: {}, G2V: {}}
        lat_all = {V2G: [], G2V: []}
        for i, aid in enumerate(self.ids):
            v, g = self._by_index[i], self._ground[i]
            for direction, ch, rx in ((V2G, 2 * i, g.ep.rx), (G2V, 2 * i + 1, v.ep.rx)):
                d = rx.as_dict()
                if self._model is not None:
                    c = self._model.counters(ch)
                    d.update(sent=c.sent, lost=c.lost, corrupted=c.corrupted, duplicated=c.duplicated,
                             reordered=c.reordered, bytes_sent=c.bytes_sent)
                    lats = self._model.latencies(ch)
                    d["latency_s"] = _latency_stats(lats)
                    lat_all[direction].extend(lats)
                out[direction][aid] = d
                for k, val in d.items():
                    if isinstance(val, int):
                        totals[direction][k] = totals[direction].get(k, 0) + val
        for direction in (V2G, G2V):
            totals[direction]["latency_s"] = _latency_stats(lat_all[direction])
            out[direction]["total"] = totals[direction]
        rej = {k: totals[V2G].get(k, 0) + totals[G2V].get(k, 0)
               for k in ("rejected_unsigned", "rejected_wrong_key", "rejected_replayed")}
        out["signing"] = {"enabled": self._key is not None, **rej,
                          "commands_rejected": {k: totals[G2V].get(k, 0) for k in rej}}
        out["plans"] = {
            aid: {"sent": g.plans_sent, "decoded_by_vehicle": v.plans_decoded, "heard_back": g.plans_heard,
                  "vehicle_plan_stale_calls": v.plan_stale_calls, "vehicle_plan_missing_calls": v.plan_missing_calls,
                  "heard_plan_stale_calls": g.heard_stale_calls, "retransmissions": g.plan_retries}
            for aid, v, g in zip(self.ids, self._by_index, self._ground)
        }
        out["coordination"] = {
            aid: {"sent": v.coord_sent, "heard_by_ground": g.coord_heard, "forwarded_by_ground": g.coord_forwarded,
                  "received_from_others": v.coord_received}
            for aid, v, g in zip(self.ids, self._by_index, self._ground)
        }
        out["planner_inputs"] = {"steps": self._planner_steps, "used_predicted_plans": dict(self._used_predicted),
                                 "stale_states": dict(self._stale_states)}
        imp = self.cfg.impairments
        out["impairments"] = {k: getattr(imp, k) for k in ("latency_s", "jitter_s", "loss", "reorder", "duplicate", "corrupt")}
        out["system_ids"] = {"aircraft": {aid: v.sysid for aid, v in self._vehicles.items()},
                             "gcs": self.cfg.gcs_system_id}
        out["injected"] = self._injected
        out["in_flight_at_close"] = self._in_flight_at_close
        if self._tlog is not None:
            out["tlog"] = {"path": str(self._tlog.path), "packets": self._tlog.records, "bytes": self._tlog.bytes}
        if self._mirror is not None:
            out["mirror"] = {"spec": self._mirror.spec, "datagrams": self._mirror.datagrams,
                             "send_errors": self._mirror.errors}
        return out

    def close(self) -> None:
        """Write out what is buffered, then close the tlog (atomic rename) and the mirror. Packets still
        in flight are not delivered (counted as in_flight_at_close). Idempotent."""
        if self._closed:
            return
        self._closed = True
        self._in_flight_at_close = len(self._transport.flush())
        self._flush_records(math.inf)
        if self._tlog is not None:
            self._tlog.close()
        if self._mirror is not None:
            self._mirror.close()

    def __enter__(self) -> "MavLinkNetwork":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _latency_stats(lats: list[float]) -> dict:
    if not lats:
        return {"n": 0, "mean": None, "p95": None, "max": None}
    a = np.asarray(lats)
    return {"n": int(a.size), "mean": float(a.mean()), "p95": float(np.percentile(a, 95)), "max": float(a.max())}
