"""Scenario schema: every scenario loads, overrides apply, bad input gives a one-line error and exit 2."""
import subprocess
import sys
from pathlib import Path

import pytest

from harness.scenario import model as sc

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = sorted((ROOT / "scenarios").glob("*.yaml"))


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_every_scenario_loads_and_round_trips(path):
    s = sc.load(path)
    again = sc.parse(__import__("yaml").safe_load(sc.dump(s)))
    assert again == s


def test_override_changes_value_and_is_typed():
    s = sc.load(ROOT / "scenarios/cross5.yaml", ["planner.T_s=2.5", "aircraft.1.altitude_m=1200"])
    assert s.planner.T_s == 2.5
    assert s.aircraft[1].altitude_m == 1200.0


@pytest.mark.parametrize(
    "override, expected",
    [
        ("planner.bogus=1", "planner.bogus: unknown key; allowed: name, T_s"),
        ("planner.order=fastest", "planner.order: bad value 'fastest'"),
        ("simulation.autopilot_hz=50", "does not divide simulation.fdm_hz"),
        ("planner.options.init=magic", "planner.options.init"),
        ("planner.options.polygon_sides=oops", "planner.options.polygon_sides"),
        ("planner.options.bogus=1", "planner.options.bogus: unknown option; allowed: init"),
        ("simulation.truth_hz=5", "simulation.truth_hz"),
        ("aircraft.0.altitude_m=-5", "aircraft.0.altitude_m"),
        ("planner.T_s=0.0013", "not a whole number of FDM ticks"),
        ("simulation.turbulence.severity=9", "simulation.turbulence.severity"),
    ],
)
def test_bad_values_name_the_key(override, expected):
    with pytest.raises(sc.ScenarioError) as exc:
        sc.load(ROOT / "scenarios/cross5.yaml", [override])
    msg = str(exc.value)
    assert expected in msg
    assert "\n" not in msg
    assert msg.startswith(str(ROOT / "scenarios/cross5.yaml"))


def test_duplicate_ids_rejected(tmp_path):
    raw = sc.load_raw(ROOT / "scenarios/headon2.yaml")
    raw["aircraft"][1]["id"] = raw["aircraft"][0]["id"]
    with pytest.raises(sc.ScenarioError, match="duplicate aircraft ids"):
        sc.parse(raw, "x.yaml")


def test_cli_bad_input_exits_2_with_one_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\norigin: {lat_deg: 0, lon_deg: 0}\naircraft: []\n")
    for args in (["run", str(bad)], ["run", str(tmp_path / "missing.yaml")],
                 ["run", str(ROOT / "scenarios/cross5.yaml"), "--set", "planner.nonsense=1"]):
        p = subprocess.run([sys.executable, "-m", "harness.cli", *args], capture_output=True, text=True, cwd=tmp_path)
        assert p.returncode == 2, p.stderr
        assert "Traceback" not in p.stderr
        assert len(p.stderr.strip().splitlines()) == 1, p.stderr


def test_planner_defaults_are_written_to_the_resolved_scenario():
    """options: {} used to hide every default (e.g. the initialising solve's budget)."""
    import yaml

    s = sc.load(ROOT / "scenarios/cross5.yaml")
    dumped = yaml.safe_load(sc.dump(s))
    opts = dumped["planner"]["options"]
    assert opts["init"] == "sequential" and "polygon_sides" in opts and len(opts) >= 10
    assert sc.parse(dumped) == s  # the resolved scenario re-loads to the same one


def test_planner_disturbance_bound_replaces_every_profiles_f_w():
    from harness.sim.run_worlds import load_profiles, vehicle_limits

    scn = sc.load(ROOT / "scenarios/cross5.yaml", ["planner.disturbance_bound_mps2=0.09"])
    lim = vehicle_limits(load_profiles(scn))
    assert {v: l.f_w_mps2 for v, l in lim.items()} == {a.id: 0.09 for a in scn.aircraft}
    default = vehicle_limits(load_profiles(sc.load(ROOT / "scenarios/cross5.yaml")))
    assert {l.f_w_mps2 for l in default.values()} == {0.05}  # the c172p profile's calibrated bound


def test_a_disturbance_bound_that_leaves_no_force_is_one_line_and_writes_nothing(tmp_path):
    out = tmp_path / "run"
    p = subprocess.run([sys.executable, "-m", "harness.cli", "run", str(ROOT / "scenarios/cross5.yaml"), "--out", str(out),
                        "--set", "planner.disturbance_bound_mps2=0.2"], capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1, p.stderr
    assert "planner.disturbance_bound_mps2=0.2" in p.stderr and "F_w < 0.1838" in p.stderr
    assert not out.exists()


def test_a_scenario_with_thousands_of_aircraft_is_refused_while_it_is_parsed(tmp_path):
    import copy

    import yaml

    data = yaml.safe_load((ROOT / "scenarios" / "headon2.yaml").read_text())
    one = data["aircraft"][0]
    data["aircraft"] = [copy.deepcopy({**one, "id": f"a{i}"}) for i in range(5000)]

    class NoAliases(yaml.SafeDumper):
        def ignore_aliases(self, data):
            return True

    p = tmp_path / "many.yaml"
    p.write_text(yaml.dump(data, Dumper=NoAliases))
    with pytest.raises(sc.ScenarioError, match=r"aircraft: more than 64 items"):
        sc.load(p)
