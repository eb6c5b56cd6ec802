"""validate_link_settings: every bad link, signing or mirror setting is one line naming the key path and
what is allowed, at scenario load time, and the network refuses exactly the same settings."""
from __future__ import annotations

import math

import numpy as np
import pytest
from pydantic import ValidationError

from harness.link import DEFAULT_GCS_SYSTEM_ID, MavLinkNetwork, validate_link_settings
from harness.scenario.model import Link
from tests.link.test_link import KEY, ORIGIN


def _bad_settings(tmp_path):
    """(settings as a scenario file gives them, aircraft count, tick_hz, key path, part of the message)."""
    missing = str(tmp_path / "no-such-key")
    short = tmp_path / "short.hex"
    short.write_text("ab" * 16)
    binary = tmp_path / "binary.key"
    binary.write_bytes(bytes(range(200, 232)))
    return [
        ({"signing": {"key_hex": "ab" * 16}}, None, None, "link.signing.key_hex", "16 bytes; expected 64 hex"),
        ({"signing": {"key_hex": "zz" * 32}}, None, None, "link.signing.key_hex", "not hexadecimal; expected 64 hex"),
        ({"signing": {"key_hex": KEY + "00"}}, None, None, "link.signing.key_hex", "33 bytes"),
        ({"signing": {"key_hex": ""}}, None, None, "link.signing.key_hex", "0 bytes"),
        ({"signing": {"key_file": missing}}, None, None, "link.signing.key_file", "cannot read"),
        ({"signing": {"key_file": str(short)}}, None, None, "link.signing.key_file", "16 bytes"),
        ({"signing": {"key_file": str(binary)}}, None, None, "link.signing.key_file", "expected 64 hex"),
        ({"signing": {"key_file": ""}}, None, None, "link.signing.key_file", "expected the path"),
        ({"signing": {"key_hex": KEY, "key_file": str(short)}}, None, None, "link.signing", "not both"),
        ({"mirror": "tcp:127.0.0.1:14550"}, None, None, "link.mirror", "expected udpout:HOST:PORT"),
        ({"mirror": "udpout:127.0.0.1"}, None, None, "link.mirror", "expected udpout:HOST:PORT"),
        ({"mirror": "udpout::14550"}, None, None, "link.mirror", "expected udpout:HOST:PORT"),
        ({"mirror": "udpout:127.0.0.1:port"}, None, None, "link.mirror", "expected 1..65535"),
        ({"mirror": "udpout:127.0.0.1:70000"}, None, None, "link.mirror", "expected 1..65535"),
        ({"mirror": "udpout:no-such-host.invalid:14550"}, None, None, "link.mirror", "cannot resolve host"),
        ({"mirror": ""}, None, None, "link.mirror", "expected udpout:HOST:PORT"),
        ({"gcs_system_id": 2}, 3, None, "link.gcs_system_id", "collides with the aircraft system ids 1..3"),
        ({"gcs_system_id": 0}, None, None, "link.gcs_system_id", "expected an integer 1..255"),
        ({"first_system_id": 250}, 10, None, "link.first_system_id", "expected first_system_id <= 245"),
        ({"rates": {"attitude_hz": math.inf}}, None, None, "link.rates.attitude_hz", "expected a number 0..1000"),
        ({"rates": {"attitude_hz": math.nan}}, None, None, "link.rates.attitude_hz", "expected a number"),
        ({"rates": {"global_position_int_hz": 50.0}}, None, 40.0, "link.rates.global_position_int_hz", "0..40 Hz"),
        ({"rates": {"vfr_hud_hz": -1.0}}, None, None, "link.rates.vfr_hud_hz", "0 turns it off"),
        ({"impairments": {"latency_s": math.inf}}, None, None, "link.impairments.latency_s", "finite number of seconds"),
        ({"impairments": {"jitter_s": math.nan}}, None, None, "link.impairments.jitter_s", "finite number of seconds"),
        ({"impairments": {"loss": 1.5}}, None, None, "link.impairments.loss", "probability 0..1"),
        ({"impairments": {"corrupt": math.nan}}, None, None, "link.impairments.corrupt", "probability 0..1"),
    ]


def test_every_bad_setting_is_one_line_with_its_key_path_and_allowed_values(tmp_path):
    cases = _bad_settings(tmp_path)
    for settings, n, tick_hz, path, text in cases:
        with pytest.raises(ValueError) as ei:
            validate_link_settings(settings, aircraft_count=n, tick_hz=tick_hz)
        msg = str(ei.value)
        assert msg.startswith(path) and text in msg, (settings, msg)
        assert "\n" not in msg
    assert len(cases) == 27


def test_the_schema_model_is_checked_the_same_way_and_good_settings_pass(tmp_path):
    kf = tmp_path / "key.hex"
    kf.write_text(KEY + "\n")
    good = [Link(), Link(signing={"key_hex": KEY}), Link(signing={"key_file": str(kf)}),
            Link(mirror="udpout:127.0.0.1:14550"), Link(mirror="udpout:localhost:14550"),
            Link(gcs_system_id=255, first_system_id=1), Link(rates={"attitude_hz": 40.0}),
            Link(impairments={"loss": 1.0, "latency_s": 2.0})]
    for link in good:
        assert validate_link_settings(link, aircraft_count=5, tick_hz=40.0) is None
    assert validate_link_settings({}, aircraft_count=1) is None  # every default is usable
    # The schema lets these through (a key or a mirror is any string): the link check does not.
    for link, path in ((Link(signing={"key_hex": "abcd"}), "link.signing.key_hex"),
                       (Link(signing={"key_file": str(tmp_path / "nope")}), "link.signing.key_file"),
                       (Link(mirror="udp:1.2.3.4:5"), "link.mirror")):
        with pytest.raises(ValueError, match=f"^{path}"):
            validate_link_settings(link)


# The cases the schema itself refuses (bounded fields: a 33-byte key's length, ids, rates, impairments);
# they never reach the link. Every other case must reach it and be refused there.
SCHEMA_REFUSES = {2, 17, 19, 20, 22, 23, 24, 25, 26}


def test_the_network_refuses_what_validation_refuses(tmp_path):
    compared = 0
    for i, (settings, n, tick_hz, path, _text) in enumerate(_bad_settings(tmp_path)):
        if i in SCHEMA_REFUSES:
            with pytest.raises(ValidationError) as ev:
                Link(**settings)
            assert [".".join(map(str, e["loc"])) for e in ev.value.errors()] == [path.removeprefix("link.")]
            continue
        if tick_hz is not None:
            continue  # the network does not know the autopilot rate
        cfg = Link(**settings)
        with pytest.raises(ValueError) as ei:
            validate_link_settings(cfg, aircraft_count=n or 1)
        with pytest.raises(ValueError) as en:
            MavLinkNetwork(cfg, [f"A{i}" for i in range(n or 1)], ORIGIN, np.random.default_rng(0), None)
        assert str(en.value) == str(ei.value)
        compared += 1
    assert compared == 27 - len(SCHEMA_REFUSES) - 1


def test_default_gcs_system_id_is_not_mavproxys():
    assert DEFAULT_GCS_SYSTEM_ID == 245 and DEFAULT_GCS_SYSTEM_ID != 255
    validate_link_settings({"gcs_system_id": DEFAULT_GCS_SYSTEM_ID}, aircraft_count=244)
    with pytest.raises(ValueError, match="collides"):
        validate_link_settings({"gcs_system_id": DEFAULT_GCS_SYSTEM_ID}, aircraft_count=245)
