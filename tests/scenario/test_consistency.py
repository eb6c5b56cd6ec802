"""Physics and consistency at the door: each meaningless scenario is one line naming its key path, and the
shipped scenarios pass."""
from __future__ import annotations

from pathlib import Path

import pytest

from harness.cli import main
from harness.scenario.model import ScenarioError, load
from harness.scenario.preflight import preflight

ROOT = Path(__file__).resolve().parents[2]
HEADON = ROOT / "scenarios" / "headon2.yaml"


@pytest.mark.parametrize("overrides, where, why", [
    (["aircraft.1.start.x_m=-3400"], "aircraft.0.start", "100 m from east"),
    (["aircraft.1.start.x_m=-3500", "aircraft.1.altitude_m=1200"], "aircraft.0.start", "0 m from east"),
    (["aircraft.0.goal.x_m=-3400"], "aircraft.0.goal", "within planner.goal_tolerance_m=300"),
    (["aircraft.0.join_s=1000"], "aircraft.0.join_s=1000", "simulation.duration_s=250"),
    (["planner.T_s=300"], "planner.T_s=300", "never step"),
    (["aircraft.0.altitude_m=8000"], "aircraft.0.altitude_m=8000", "service ceiling (4100 m MSL)"),
    (["origin.alt_m=999"], "aircraft.0.altitude_m=1000", "1 m above the ground"),
    (["simulation.wind.north_mps=50"], "simulation.wind", "50.0 m/s steady wind"),
    (["link.rates.global_position_int_hz=0"], "link.rates.global_position_int_hz=0", "GLOBAL_POSITION_INT"),
])
def test_a_meaningless_scenario_is_refused_with_its_key_path(overrides, where, why):
    scn = load(HEADON, overrides)
    with pytest.raises(ScenarioError) as err:
        preflight(scn, str(HEADON))
    msg = str(err.value)
    assert msg.startswith(f"{HEADON}: {where}") and why in msg and "\n" not in msg, msg


def test_starts_apart_in_height_are_separated():
    scn = load(HEADON, ["aircraft.1.start.x_m=-3100", "aircraft.1.altitude_m=1400"])  # 400 m above: > H = 300
    preflight(scn, str(HEADON))


@pytest.mark.parametrize("name", sorted(p.stem for p in (ROOT / "scenarios").glob("*.yaml")))
def test_the_shipped_scenarios_are_consistent(name):
    path = ROOT / "scenarios" / f"{name}.yaml"
    preflight(load(path), str(path))


def test_the_dry_run_says_it_in_one_line_and_exits_2(capsys, tmp_path):
    rc = main(["run", str(HEADON), "--dry-run", "--set", "aircraft.1.start.x_m=-3300", "--set",
               f"outputs.dir={tmp_path}"])
    err = capsys.readouterr().err
    assert rc == 2 and "aircraft.0.start: 200 m from east" in err and len(err.strip().splitlines()) == 1
    assert not any(tmp_path.iterdir())
