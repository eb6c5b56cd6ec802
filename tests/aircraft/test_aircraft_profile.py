"""Airframe profiles: the packaged ones load and are consistent; bad files give one-line errors."""
from __future__ import annotations

import dataclasses
import math

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from aircraft.autopilot import DEFAULT_GAINS
from aircraft.profile import (
    G0_MPS2,
    GAIN_NAMES,
    Profile,
    ProfileError,
    available_profiles,
    load_profile,
    profile_from_dict,
)


def _raw(name: str = "c172p") -> dict:
    return yaml.safe_load(load_profile(name).source and open(load_profile(name).source).read())


def test_packaged_profiles_present_and_load():
    names = available_profiles()
    assert {"c172p", "c182", "f16"} <= set(names)
    for n in names:
        p = load_profile(n)
        assert isinstance(p, Profile) and p.name == n
        assert p.stall_mps < p.v_min_mps <= p.cruise_mps <= p.v_max_mps
        assert p.f_max_mps2 <= min(p.f_lat_max_mps2, p.f_along_max_mps2)
        # The lateral capability is what max bank gives at cruise.
        assert p.f_lat_max_mps2 == pytest.approx(G0_MPS2 * math.tan(p.max_bank_rad), rel=0.02)
        assert 0 < p.f_w_mps2 < p.f_max_mps2 / (3 * math.sqrt(2)), "robust force margin F - 3 sqrt2 F_w must stay > 0"
        assert "TBD" not in p.f_w_rationale and "TBD" not in p.f_max_rationale
        assert set(p.gains) <= set(GAIN_NAMES)


def test_default_and_fast_profiles_match_the_brief():
    c = load_profile("c172p")
    assert c.jsbsim_model == "c172p" and 45 <= c.cruise_mps <= 55
    f = load_profile("f16")
    assert f.jsbsim_model == "f16" and 150 <= f.v_min_mps < f.v_max_mps <= 250
    assert 5000 <= f.default_altitude_m <= 7000


def test_profile_is_frozen_and_turn_limits_derived():
    p = load_profile("c172p")
    with pytest.raises(dataclasses.FrozenInstanceError):
        p.cruise_mps = 1.0  # type: ignore[misc]
    assert p.min_turn_radius_m == pytest.approx(p.cruise_mps**2 / (G0_MPS2 * math.tan(p.max_bank_rad)))
    assert p.max_turn_rate_dps == pytest.approx(math.degrees(p.cruise_mps / p.min_turn_radius_m))


def test_load_by_path(tmp_path):
    data = _raw()
    data["name"] = "mine"
    f = tmp_path / "mine.yaml"
    f.write_text(yaml.safe_dump(data))
    p = load_profile(str(f))
    assert p.name == "mine" and p.source == str(f)


def _err(tmp_path, data, fname="bad.yaml") -> str:
    f = tmp_path / fname
    f.write_text(data if isinstance(data, str) else yaml.safe_dump(data))
    with pytest.raises(ProfileError) as ei:
        load_profile(str(f))
    msg = str(ei.value)
    assert "\n" not in msg and str(f) in msg
    return msg


def test_unknown_key_names_file_key_and_allowed(tmp_path):
    data = _raw()
    data["cruise_speed"] = 50
    msg = _err(tmp_path, data)
    assert "cruise_speed" in msg and "allowed" in msg and "cruise_mps" in msg


def test_missing_bad_and_inconsistent_values(tmp_path):
    d = _raw()
    del d["stall_mps"]
    assert "stall_mps" in _err(tmp_path, d)
    d = _raw()
    d["v_max_mps"] = "fast"
    assert "v_max_mps" in _err(tmp_path, d)
    d = _raw()
    d["v_min_mps"] = d["v_max_mps"] + 1
    assert "v_min_mps" in _err(tmp_path, d)
    d = _raw()
    d["f_max_mps2"] = d["f_lat_max_mps2"] + 10
    assert "f_max_mps2" in _err(tmp_path, d)
    d = _raw()
    d["max_bank_deg"] = 89
    assert "max_bank_deg" in _err(tmp_path, d)
    d = _raw()
    d["gains"] = {"roll_kpp": 1.0}
    msg = _err(tmp_path, d)
    assert "gains.roll_kpp" in msg and "roll_kp" in msg
    assert "not valid YAML" in _err(tmp_path, "name: [unclosed\n")
    assert "mapping" in _err(tmp_path, "- just\n- a list\n")


def test_unknown_profile_name_lists_known():
    with pytest.raises(ProfileError) as ei:
        load_profile("b52")
    assert "b52" in str(ei.value) and "c172p" in str(ei.value) and "f16" in str(ei.value)
    with pytest.raises(ProfileError):
        load_profile("/nonexistent/dir/x.yaml")


def test_gain_names_match_the_autopilot():
    assert set(GAIN_NAMES) == set(DEFAULT_GAINS)


@settings(max_examples=60, deadline=None)
@given(
    stall=st.floats(1, 300), vmin=st.floats(1, 300), vmax=st.floats(1, 300), cruise=st.floats(1, 300),
)
def test_speed_ordering_is_enforced(stall, vmin, vmax, cruise):
    d = _raw()
    d.update(stall_mps=stall, v_min_mps=vmin, v_max_mps=vmax, cruise_mps=cruise)
    ok = stall < vmin < vmax and vmin <= cruise <= vmax
    if ok:
        p = profile_from_dict(d, "x.yaml")
        assert p.stall_mps < p.v_min_mps < p.v_max_mps
    else:
        with pytest.raises(ProfileError, match="x.yaml"):
            profile_from_dict(d, "x.yaml")


def test_aircraft_never_imports_harness_or_planners():
    import subprocess
    import sys

    code = (
        "import sys\n"
        "for m in ('harness', 'planners'): sys.modules[m] = None\n"
        "import aircraft, aircraft.jsbsim_aircraft, aircraft.autopilot, aircraft.calibration, aircraft.profile\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


@pytest.mark.parametrize("name", ["c172p", "c182", "f16"])
def test_shipped_calibration_matches_the_profile_and_its_autopilot(name):
    # The calibration file beside each profile was measured with the autopilot as configured now (a gain
    # change without recalibrating fails here), and the profile's F_w covers its planner-step calibrations
    # at T = 5 s from calm air to MIL-SPEC severity 2 (the shipped scenarios' air) while keeping the robust
    # force margin.
    from aircraft.autopilot import Autopilot

    prof = load_profile(name)
    path = prof.source.replace(".yaml", ".calibration.yaml")
    entries = yaml.safe_load(open(path).read())["calibrations"]
    gains = {k: float(v) for k, v in Autopilot(prof, 0.025).gains.items()}
    calm = []
    for key, e in entries.items():
        assert {k: float(v) for k, v in e["autopilot_gains"].items()} == pytest.approx(gains), key
        if key.startswith(("T5_sev0_", "T5_sev1_", "T5_sev2_")):
            calm.append(e["flight"]["w_inf"]["max"])
    assert calm, f"{path} has no calm-air T = 5 s calibration"
    assert max(calm) <= prof.f_w_mps2 < prof.f_max_mps2 / (3 * math.sqrt(2))


def test_a_profile_with_a_key_twice_or_not_utf8_is_one_line(tmp_path):
    from aircraft.profile import ProfileError, load_profile

    twice = tmp_path / "twice.yaml"
    twice.write_text("name: c172p\nname: c182\n")
    latin = tmp_path / "latin.yaml"
    latin.write_bytes(b"name: caf\xe9\n")
    for path, why in ((twice, "duplicate key 'name'"), (latin, "not UTF-8")):
        with pytest.raises(ProfileError, match=why):
            load_profile(str(path))
