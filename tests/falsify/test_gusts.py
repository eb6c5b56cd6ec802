"""Discrete 1-cosine gusts: the shape the JSBSim world flies, JSBSim's own gust input carrying it, and a gust
search in the JSBSim world naming the worst gust in words."""
from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
import yaml

from harness.scenario.model import Gust
from harness.worlds.jsbsim_world import gust_north_east

ROOT = Path(__file__).resolve().parents[2]


def test_one_minus_cosine_shape_and_direction():
    g = Gust(aircraft="a", onset_s=10.0, from_deg=270.0, amplitude_mps=8.0, length_s=4.0)  # from the west
    assert gust_north_east([g], 9.99) == (0.0, 0.0)
    n, e = gust_north_east([g], 12.0)  # half-way up: A/2, blowing towards the east
    assert e == pytest.approx(4.0) and n == pytest.approx(0.0, abs=1e-12)
    assert gust_north_east([g], 14.0)[1] == pytest.approx(8.0)  # the peak after length_s
    assert gust_north_east([g], 17.0)[1] == pytest.approx(4.0 * (1 - math.cos(math.pi * 7 / 4)))
    assert gust_north_east([g], 18.01) == (0.0, 0.0)  # gone after 2 length_s
    two = [g, Gust(aircraft="a", onset_s=10.0, from_deg=0.0, amplitude_mps=2.0, length_s=4.0)]
    assert gust_north_east(two, 14.0) == pytest.approx((-2.0, 8.0))  # they add


def test_jsbsim_carries_the_gust_in_its_total_wind():
    from aircraft.jsbsim_aircraft import JSBSimAircraft
    from aircraft.profile import load_profile

    ac = JSBSimAircraft(load_profile("c172p"), origin_lat_deg=38.0, origin_lon_deg=-98.0, ground_alt_m=0.0,
                        start_enu_m=(0.0, 0.0), alt_msl_m=1000.0, heading_deg=0.0, speed_mps=50.0, fdm_hz=120.0,
                        seed=3, wind_ned_mps=(1.0, 0.0, 0.0))
    ac.set_gust_ned(-2.0, 5.0)
    ac.advance(2)
    ft = 0.3048
    assert ac.fdm["atmosphere/total-wind-north-fps"] * ft == pytest.approx(-1.0, abs=1e-9)
    assert ac.fdm["atmosphere/total-wind-east-fps"] * ft == pytest.approx(5.0, abs=1e-9)


@pytest.mark.slow
def test_gust_search_in_jsbsim(tmp_path):
    from harness.cli import main

    data = {"name": "g", "base": str(ROOT / "scenarios" / "headon2.yaml"), "world": "jsbsim", "seed": 0,
            "adversary": {"kind": "gusts", "amplitude_mps": [0.0, 8.0], "length_s": [3.0, 20.0],
                          "onset_s": [20.0, 80.0]},
            "requirement": {"builtin": "assumption"}, "optimizer": {"name": "random", "batch": 2}, "budget": 2}
    f = tmp_path / "s.yaml"
    f.write_text(yaml.safe_dump(data))
    out = tmp_path / "out"
    assert main(["falsify", str(f), "--out", str(out), "--quiet"]) == 0
    trials = [json.loads(line) for line in (out / "trials.jsonl").read_text().splitlines()]
    assert len(trials) == 2
    for t in trials:
        assert {g["aircraft"] for g in t["gusts"]} == {"west", "east"}
        assert all(0 <= g["amplitude_mps"] <= 8 and 20 <= g["onset_s"] <= 80 for g in t["gusts"])
        flown = yaml.safe_load((out / "trials" / t["key"] / "scenario.resolved.yaml").read_text())
        assert flown["simulation"]["turbulence"]["gusts"] == t["gusts"]
        assert t["robustness"] == pytest.approx(t["margins"]["assumption"])
    assert "m/s gust from" in (out / "report.md").read_text()
    assert (out / "worst" / "link.tlog").is_file()
