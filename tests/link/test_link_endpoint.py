"""The receiver's checks: the ground's check without unpacking agrees with pymavlink's full decode for
any damage to any byte, and the committed dialect carries the XML's plan chunk."""
from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from harness.link import DEFAULT_GCS_SYSTEM_ID, codec
from harness.link import mavlink_dialect as mav2
from harness.link.link_bench import straight_states
from tests.link.test_link import KEY, ORIGIN


@settings(max_examples=300, deadline=None)
@given(st.data())
def test_check_without_unpacking_agrees_with_pymavlink_decode(data):
    """The ground checks messages it does not use without unpacking them: it must accept and reject
    exactly what pymavlink's full decode does, for the same reason, for any damage to any byte."""
    from harness.link.endpoint import VERIFIED, Endpoint

    signed = data.draw(st.booleans(), label="signed")
    key = bytes.fromhex(KEY) if signed else None
    tx = Endpoint(1, 1, 0, data.draw(st.sampled_from([key, bytes(32), None]), label="tx key"))
    s0 = straight_states(ORIGIN, 0, np.array([0.0]))[0]
    msg = data.draw(st.sampled_from([
        lambda m: codec.attitude(m, 1.0, s0), lambda m: codec.vfr_hud(m, s0),
        lambda m: codec.local_position_ned(m, 1.0, s0), lambda m: codec.sys_status(m, 5, 3)]), label="msg")
    pkt = bytearray(tx.encode(1.0, msg(tx.mav)))
    for _ in range(data.draw(st.integers(0, 3), label="n flips")):
        i = data.draw(st.integers(0, len(pkt) - 1), label="byte")
        pkt[i] ^= 1 << data.draw(st.integers(0, 7), label="bit")
    if data.draw(st.booleans(), label="truncate"):
        pkt = pkt[: data.draw(st.integers(0, len(pkt)), label="length")]
    if len(pkt) < 10 or pkt[0] != 0xFD:
        return  # not a MAVLink 2 start byte: the ground always fully decodes those
    outcomes = []
    for full in (True, False):
        rx = Endpoint(DEFAULT_GCS_SYSTEM_ID, 190, 0, key, {1: 0})
        got = rx.decode(2.0, bytes(pkt), full)
        outcomes.append((got is not None, {k: v for k, v in rx.rx.as_dict().items() if v}))
        if full and got is not None:
            assert got is not VERIFIED
    assert outcomes[0] == outcomes[1]


def test_committed_dialect_matches_its_xml():
    """mavlink_dialect.py is generated from harness_link.xml (python -m harness.link.gen_dialect): the
    plan chunk's fields and CRC_EXTRA (what the wire format depends on) must match the XML."""
    from pathlib import Path

    from pymavlink.generator import mavparse

    xml = Path(codec.__file__).with_name("harness_link.xml")
    parsed = mavparse.MAVXML(str(xml), "2.0")
    (msg,) = [m for m in parsed.message if m.name == "HARNESS_PLAN_CHUNK"]
    cls = mav2.MAVLink_harness_plan_chunk_message
    assert cls.id == msg.id == 42950
    assert cls.crc_extra == msg.crc_extra
    assert list(cls.fieldnames) == [f.name for f in msg.fields]
