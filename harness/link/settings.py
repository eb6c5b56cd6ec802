"""Checks of the link's settings (system ids, rates, impairments, signing, mirror), each a one-line error.

:func:`validate_link_settings` runs at scenario load time, before anything runs or is written, and
:class:`~harness.link.network.MavLinkNetwork` calls it again when it starts, so the two can never
disagree. Every message names the key path and the values it accepts.

System ids: the aircraft are ``first_system_id + index``; the harness's ground station defaults to
:data:`DEFAULT_GCS_SYSTEM_ID` = 245 (MAVSDK's ground-station default), not 255, which MAVProxy,
QGroundControl and Mission Planner all use: a ground station watching the live mirror must not look
like the harness's own, or the aircraft could not tell their commands apart.
"""
from __future__ import annotations

import ipaddress
import math
import socket
from pathlib import Path
from typing import Any

# A key file holds 64 hex characters (and perhaps a comment or line ends): read no more than this.
_KEY_FILE_MAX_BYTES = 4096

DEFAULT_GCS_SYSTEM_ID = 245
MAX_SYSTEM_ID = 254  # 255 is the conventional GCS id and 0 is broadcast: never an aircraft's
MAX_RATE_HZ = 1000.0  # a period of at least 1 ms, the finest time_boot_ms resolves
KEY_BYTES = 32
TELEMETRY = ("heartbeat", "sys_status", "global_position_int", "local_position_ned", "attitude", "vfr_hud")
_IMPAIRMENT_PROBABILITIES = ("loss", "reorder", "duplicate", "corrupt")


def _get(obj: Any, name: str, default: Any = None) -> Any:
    """Attribute of a pydantic model or key of a plain mapping (scenario dicts before validation)."""
    if isinstance(obj, dict):
        return obj.get(name, default)
    return getattr(obj, name, default)


def _is_int(x: Any) -> bool:
    return isinstance(x, int) and not isinstance(x, bool)


def _finite_number(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def validate_link_settings(link: Any, aircraft_count: int | None = None, tick_hz: float | None = None) -> None:
    """Raise ValueError (one line: key path, what is wrong, the allowed values) for any bad setting.

    link: ``harness.scenario.model.Link`` (or a mapping with its keys). aircraft_count: checks the aircraft
    system ids against the GCS's and 254; tick_hz: the autopilot rate (Hz), which no telemetry rate may
    exceed (a message is sent at most once per tick). Reads the key file if one is named; resolves
    the mirror's host. Returns None when everything is usable.
    """
    gcs = _get(link, "gcs_system_id", DEFAULT_GCS_SYSTEM_ID)
    first = _get(link, "first_system_id", 1)
    if not _is_int(gcs) or not 1 <= gcs <= 255:
        raise ValueError(f"link.gcs_system_id={gcs!r}: expected an integer 1..255 (default {DEFAULT_GCS_SYSTEM_ID})")
    if not _is_int(first) or not 1 <= first <= MAX_SYSTEM_ID:
        raise ValueError(f"link.first_system_id={first!r}: expected an integer 1..{MAX_SYSTEM_ID}")
    if aircraft_count is not None:
        last = first + aircraft_count - 1
        if last > MAX_SYSTEM_ID:
            raise ValueError(f"link.first_system_id={first}: {aircraft_count} aircraft need system ids up to {last}; "
                             f"expected first_system_id <= {MAX_SYSTEM_ID - aircraft_count + 1}")
        if first <= gcs <= last:
            raise ValueError(f"link.gcs_system_id={gcs}: collides with the aircraft system ids {first}..{last}; "
                             f"expected a value outside {first}..{last}")
    _check_rates(_get(link, "rates"), tick_hz)
    _check_impairments(_get(link, "impairments"))
    load_signing_key(_get(link, "signing"))
    mirror = _get(link, "mirror")
    if mirror is not None:
        resolve_udpout(mirror, "link.mirror")
    watcher = _get(link, "watcher")
    if watcher is not None:
        control, telemetry = _get(watcher, "control", False), _get(watcher, "telemetry")
        if not isinstance(control, bool):
            raise ValueError(f"link.watcher.control={control!r}: expected true or false (default false)")
        if telemetry is not None and not isinstance(telemetry, bool):
            raise ValueError(f"link.watcher.telemetry={telemetry!r}: expected true, false or null (null: with a mirror)")
        ports = _get(watcher, "ports")
        if ports is not None:
            _, port = resolve_udpout(ports, "link.watcher.ports")
            last = port + (aircraft_count or 1) - 1
            if last > 65535:
                raise ValueError(f"link.watcher.ports={ports!r}: aircraft i listen on port + i, up to {last}; "
                                 f"expected a port <= {65536 - (aircraft_count or 1)}")


def _check_rates(rates: Any, tick_hz: float | None) -> None:
    if rates is None:
        return
    top = MAX_RATE_HZ if tick_hz is None else min(MAX_RATE_HZ, float(tick_hz))
    for name in TELEMETRY:
        hz = _get(rates, f"{name}_hz")
        if hz is None:
            continue
        if not _finite_number(hz) or not 0.0 <= hz <= top:
            why = " (the autopilot rate: one message per tick at most)" if tick_hz is not None else ""
            raise ValueError(f"link.rates.{name}_hz={hz!r}: expected a number 0..{top:g} Hz{why}; 0 turns it off")


def _check_impairments(imp: Any) -> None:
    if imp is None:
        return
    for name in ("latency_s", "jitter_s"):
        x = _get(imp, name, 0.0)
        if not _finite_number(x) or x < 0.0:
            raise ValueError(f"link.impairments.{name}={x!r}: expected a finite number of seconds >= 0")
    for name in _IMPAIRMENT_PROBABILITIES:
        x = _get(imp, name, 0.0)
        if not _finite_number(x) or not 0.0 <= x <= 1.0:
            raise ValueError(f"link.impairments.{name}={x!r}: expected a probability 0..1")


def load_signing_key(signing: Any) -> bytes | None:
    """The 32-byte secret key of ``link.signing`` (key_hex, or key_file: a file holding the hex), or None
    when signing is off. Raises ValueError with the key path for a missing, unreadable or bad key."""
    if signing is None:
        return None
    key_hex, key_file = _get(signing, "key_hex"), _get(signing, "key_file")
    if key_hex is not None and key_file is not None:
        raise ValueError("link.signing: set key_hex or key_file, not both")
    if key_file is not None:
        if not isinstance(key_file, str) or not key_file.strip():
            raise ValueError(f"link.signing.key_file={key_file!r}: expected the path of a file holding 64 hex characters")
        p = Path(key_file).expanduser()
        try:
            if p.exists() and not p.is_file():  # a device or a FIFO (/dev/zero, /dev/stdin) would be read for ever
                raise ValueError(f"link.signing.key_file {str(p)!r}: not a regular file; expected a file holding "
                                 "64 hex characters")
            with p.open("rb") as fh:
                raw = fh.read(_KEY_FILE_MAX_BYTES + 1)
            if len(raw) > _KEY_FILE_MAX_BYTES:
                raise ValueError(f"link.signing.key_file {str(p)!r}: over {_KEY_FILE_MAX_BYTES} bytes; expected "
                                 "64 hex characters")
            text = raw.decode("ascii").strip()
        except OSError as exc:
            raise ValueError(f"link.signing.key_file {str(p)!r}: cannot read ({exc.strerror}); "
                             "expected a file holding 64 hex characters") from None
        except UnicodeDecodeError:
            raise ValueError(f"link.signing.key_file {str(p)!r}: not text; expected 64 hex characters") from None
        return _key_from_hex(text, f"link.signing.key_file {str(p)!r}")
    if key_hex is not None:
        if not isinstance(key_hex, str):
            raise ValueError(f"link.signing.key_hex={key_hex!r}: expected a string of 64 hex characters")
        return _key_from_hex(key_hex.strip(), "link.signing.key_hex")
    return None


def _key_from_hex(text: str, where: str) -> bytes:
    try:
        key = bytes.fromhex(text)
    except ValueError:
        raise ValueError(f"{where}: not hexadecimal; expected 64 hex characters (a 32-byte MAVLink 2 key)") from None
    if len(key) != KEY_BYTES:
        raise ValueError(f"{where}: {len(key)} bytes; expected 64 hex characters (a 32-byte MAVLink 2 key)")
    return key


def parse_udpout(spec: Any, where: str = "link.mirror") -> tuple[str, int]:
    """``udpout:HOST:PORT`` -> (host, port); anything else is a one-line error naming ``where``."""
    if not isinstance(spec, str):
        raise ValueError(f"{where}={spec!r}: expected udpout:HOST:PORT (e.g. udpout:127.0.0.1:14550)")
    parts = spec.split(":")
    if len(parts) != 3 or parts[0] != "udpout" or not parts[1]:
        raise ValueError(f"{where}={spec!r}: expected udpout:HOST:PORT (e.g. udpout:127.0.0.1:14550)")
    try:
        port = int(parts[2])
    except ValueError:
        raise ValueError(f"{where}={spec!r}: port {parts[2]!r} is not a number; expected 1..65535") from None
    if not 0 < port < 65536:
        raise ValueError(f"{where}={spec!r}: port {port} out of range; expected 1..65535")
    return parts[1], port


def resolve_udpout(spec: Any, where: str = "link.mirror") -> tuple[str, int]:
    """The (IPv4 address, port) a ``udpout:HOST:PORT`` spec sends to; one-line error if unresolvable."""
    host, port = parse_udpout(spec, where)
    try:
        addr = socket.getaddrinfo(host, port, socket.AF_INET, socket.SOCK_DGRAM)[0][4]
    except (socket.gaierror, UnicodeError) as exc:
        raise ValueError(f"{where}={spec!r}: cannot resolve host {host!r} ({exc}); expected an IPv4 address or name") from None
    return addr[0], addr[1]


def is_loopback(address: str) -> bool:
    return ipaddress.ip_address(address).is_loopback
