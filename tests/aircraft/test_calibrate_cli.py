"""`harness calibrate` (harness/airframe_calibration.py) and its stand-alone tool on real JSBSim: the file it writes
next to the profile, determinism per seed, the margins it prints, bad input."""
from __future__ import annotations

import argparse
import importlib.util
import shutil
from pathlib import Path

import pytest
import yaml

import aircraft.profile as profile_mod
from aircraft.profile import load_profile
from harness import airframe_calibration as cal

QUICK = ["--max-steps", "4", "--random-steps", "2"]


@pytest.fixture
def profile_copy(tmp_path):
    dst = tmp_path / "c172p.yaml"
    shutil.copy(load_profile("c172p").source, dst)
    return dst


def test_writes_one_entry_per_condition_in_the_current_directory_and_is_deterministic(profile_copy, tmp_path,
                                                                                      monkeypatch, capsys):
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)  # not beside the profile: that file may be tracked, or in site-packages
    assert cal.main([str(profile_copy), *QUICK]) == 0
    out = capsys.readouterr().out
    path = work / "c172p.calibration.yaml"
    assert not profile_copy.with_name("c172p.calibration.yaml").exists()
    assert "next: to fly with F_w" in out and "planner.disturbance_bound_mps2=" in out
    assert f"to adopt it: set the values you adopt (v_min_mps, v_max_mps, f_max_mps2, f_w_mps2) with their rationale in {profile_copy}" in out
    assert "my_" not in out  # an own profile file is edited in place; only a packaged one is copied first
    first = path.read_text()
    data = yaml.safe_load(first)["calibrations"]
    (key,) = data
    entry = data[key]
    rec = entry["recommended"]
    assert entry["command"].startswith("harness calibrate ") and "--max-steps 4" in entry["command"]
    assert entry["flight"]["n_steps"] == 4 and entry["flight"]["diverged"] is None
    assert 0 < rec["f_w_mps2"] < rec["f_w_limit_mps2"] and rec["holds"]
    assert rec["force_margin_mps2"] == pytest.approx(3 * 2**0.5 * rec["f_w_mps2"], rel=1e-5)
    assert "3 sqrt2 F_w" in out and "recommended (band" in out and f"quantile {rec['quantile']:g}" in out
    assert entry["autopilot_gains"]["preview_s"] > 0  # the file says which autopilot measured it
    # Same conditions and seed: the same file, byte for byte (no wall-clock time in it).
    assert cal.main([str(profile_copy), *QUICK]) == 0
    assert path.read_text() == first
    # Other conditions sit beside the first entry.
    assert cal.main([str(profile_copy), *QUICK, "--turbulence", "2", "--windspeed", "5"]) == 0
    both = yaml.safe_load(path.read_text())["calibrations"]
    assert set(both) == {key, next(k for k in both if "sev2" in k)} and both[key] == entry


def test_no_write_and_out(profile_copy, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert cal.main([str(profile_copy), *QUICK, "--no-write"]) == 0
    assert not (tmp_path / "c172p.calibration.yaml").exists()
    out = tmp_path / "elsewhere.yaml"
    assert cal.main([str(profile_copy), *QUICK, "--out", str(out)]) == 0
    assert "calibrations" in yaml.safe_load(out.read_text())


def test_bad_input_is_one_line_and_exit_2(capsys):
    assert cal.main(["no_such_profile", "--no-write"]) == 2
    err = capsys.readouterr().err
    assert "unknown profile" in err and len(err.strip().splitlines()) == 1
    assert cal.main(["c172p", "--quantile", "0", "--no-write"]) == 2
    assert "--quantile" in capsys.readouterr().err
    assert cal.main(["c172p", "--turbulence", "9", "--no-write", *QUICK]) == 2


def test_sub_command_parser():
    p = argparse.ArgumentParser()
    sub = p.add_subparsers(dest="cmd")
    cal.add_parser(sub)
    a = p.parse_args(["calibrate", "c172p", "--turbulence", "3", "--windspeed", "7.7", "--T", "1", "--seed", "4"])
    assert (a.cmd, a.profile, a.turbulence, a.windspeed, a.T, a.seed) == ("calibrate", "c172p", 3, 7.7, 1.0, 4)
    assert cal.condition_key(a) == "T1_sev3_ws7.7_wind0_0_Fprofile_seed4_replan"


def test_tool_is_a_thin_wrapper(capsys):
    path = Path(__file__).resolve().parents[2] / "tools" / "calibrate_airframe.py"
    spec = importlib.util.spec_from_file_location("calibrate_airframe", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    assert mod.main is cal.main


def test_calibration_files_are_not_profiles(tmp_path, monkeypatch):
    shutil.copy(load_profile("c172p").source, tmp_path / "c172p.yaml")
    (tmp_path / "c172p.calibration.yaml").write_text("calibrations: {}\n")
    monkeypatch.setattr(profile_mod, "PROFILE_DIR", tmp_path)
    assert profile_mod.available_profiles() == ["c172p"]
