"""MAVLink 2 signing on the link: every packet signed, unsigned, forged and replayed commands rejected
and counted, a forged future timestamp never locks the genuine ground out, keys from hex or a file."""
from __future__ import annotations

import numpy as np
import pytest

from harness.link import DEFAULT_GCS_SYSTEM_ID, G2V, codec
from harness.link import mavlink_dialect as mav2
from harness.link.link_bench import straight_plan
from planners.contract import Plan
from tests.link.test_link import KEY, fly, make, tlog_packets


def _foreign_chunk_bytes(key: bytes | None, t_s: float, plan_id: int, sysid: int = 1, timestamp=None,
                         src: int = DEFAULT_GCS_SYSTEM_ID) -> bytes:
    """A plan chunk from another transmitter claiming to be system ``src`` (by default the GCS)."""
    m = mav2.MAVLink(None, src, mav2.MAV_COMP_ID_MISSIONPLANNER)
    if key is not None:
        m.signing.secret_key = key
        m.signing.sign_outgoing = True
        m.signing.link_id = 0
        m.signing.timestamp = codec.signing_timestamp(t_s) if timestamp is None else timestamp
    bogus = Plan("A1", t_s, 1.0, np.full((2, 2), 9999.0), np.zeros((2, 2)), np.zeros((1, 2)))
    (msg,) = codec.plan_chunks(m, bogus, plan_id, sysid, sysid)
    return codec.pack(m, msg)


def test_signing_rejects_unsigned_wrong_key_and_replayed_commands(tmp_path):
    key = bytes.fromhex(KEY)
    net = make(tmp_path, ids=("A1",), signing={"key_hex": KEY})
    fly(net, ("A1",), 6.0)  # plans at 0 and 5 s
    good = net.vehicle_plan("A1")
    assert good is not None and good.t0_s == pytest.approx(5.0)

    # Every packet on the wire is signed.
    assert all(p[2] & 0x01 for _, p in tlog_packets(tmp_path / "link.tlog.partial"))

    net.inject(6.0, "A1", _foreign_chunk_bytes(None, 6.0, 500))  # unsigned
    net.inject(6.0, "A1", _foreign_chunk_bytes(bytes(32), 6.0, 501))  # wrong key
    # Wrong key with a timestamp far in the future: must not lock out the genuine ground afterwards.
    net.inject(6.0, "A1", _foreign_chunk_bytes(b"\x01" * 32, 6.0, 502, timestamp=codec.signing_timestamp(1e6)))
    # Replay: a genuine signed plan chunk recorded earlier on the uplink, sent again.
    m = mav2.MAVLink(None)
    replay = next(p for _, p in tlog_packets(tmp_path / "link.tlog.partial")
                  if m.decode(bytearray(p)).get_type() == "HARNESS_PLAN_CHUNK" and p[5] == DEFAULT_GCS_SYSTEM_ID)
    net.inject(6.0, "A1", replay)
    net.advance(6.0)
    assert net.vehicle_plan("A1") is good  # nothing forged or replayed was flown
    c = net.stats()[G2V]["A1"]
    assert (c["rejected_unsigned"], c["rejected_wrong_key"], c["rejected_replayed"]) == (1, 2, 1)
    assert net.stats()["signing"]["commands_rejected"] == {
        "rejected_unsigned": 1, "rejected_wrong_key": 2, "rejected_replayed": 1, "rejected_wrong_link": 0,
        "rejected_sysid": 0}

    # The genuine ground is still heard after the forged future timestamp.
    net.send_plans(7.0, {"A1": straight_plan("A1", 0, 7.0)})
    net.advance(7.0)
    assert net.vehicle_plan("A1").t0_s == pytest.approx(7.0)

    # And the check can fail the other way: a correctly signed packet with a fresh timestamp is accepted.
    net.inject(8.0, "A1", _foreign_chunk_bytes(key, 8.0, 600))
    net.advance(8.0)
    assert net.vehicle_plan("A1").positions_m[0, 0] == pytest.approx(9999.0)
    net.close()
    assert (tmp_path / "link.tlog").exists() and not (tmp_path / "link.tlog.partial").exists()


def test_unsigned_network_accepts_unsigned_commands_from_the_gcs_id_only():
    net = make(ids=("A1",))
    # MAVProxy's and QGroundControl's system id: not the configured GCS, so not obeyed (SYSID_MYGCS).
    net.inject(0.0, "A1", _foreign_chunk_bytes(None, 0.0, 5, src=255))
    net.advance(0.0)
    assert net.vehicle_plan("A1") is None
    assert net.stats()[G2V]["A1"]["rejected_sysid"] == 1
    assert net.stats()["signing"]["commands_rejected"]["rejected_sysid"] == 1
    net.inject(0.1, "A1", _foreign_chunk_bytes(None, 0.1, 6))
    net.advance(0.1)
    assert net.vehicle_plan("A1") is not None and net.vehicle_plan("A1").positions_m[0, 0] == pytest.approx(9999.0)
    assert net.stats()[G2V]["A1"]["rejected_sysid"] == 1


def test_key_file_and_bad_keys(tmp_path):
    kf = tmp_path / "key.hex"
    kf.write_text(KEY + "\n")
    net = make(ids=("A1",), signing={"key_file": str(kf)})
    assert net.stats()["signing"]["enabled"]
    for signing, msg in (({"key_hex": "zz" * 32}, "not hexadecimal"), ({"key_hex": "ab" * 16}, "16 bytes"),
                         ({"key_file": str(tmp_path / "nope")}, "cannot read"),
                         ({"key_hex": KEY, "key_file": str(kf)}, "not both")):
        with pytest.raises(ValueError, match=msg) as ei:
            make(ids=("A1",), signing=signing)
        assert "\n" not in str(ei.value)


def test_a_key_file_that_is_a_device_or_huge_is_refused_at_once(tmp_path):
    from harness.link.settings import load_signing_key

    big = tmp_path / "big.key"
    big.write_text(KEY + "\n" + "#" * 10_000)
    for where, why in (("/dev/zero", "not a regular file"), (str(big), "over 4096 bytes")):
        with pytest.raises(ValueError, match=why):
            load_signing_key({"key_file": where})
