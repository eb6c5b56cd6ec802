"""A feasible start on random geometry: found whenever the planner can find one, refused before flight with
its reason otherwise (planners/dmpc/start_diagnosis.py, harness/sim/start_check.py, harness run)."""
from __future__ import annotations

import json

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from harness.cli import main
from harness.scenario.model import load
from harness.sim.run_worlds import derive_seeds, load_profiles, planner_setup, vehicle_limits
from harness.sim.start_check import check_start, first_input
from planners.dmpc.decentralized import DMPCPlanner
from planners.dmpc.start_diagnosis import escape_status

# Two c172p head-on 1.6 km apart, closing at 100 m/s: the force left after the robust margins (0.57 m/s^2)
# moves each about 70 m sideways before they meet, far from the 500 m box: no start exists. (Goals beyond
# the 20-step horizon's reach: the route formulation from the first step.)
HEADON_CLOSE = {
    "name": "headon-close", "seed": 3, "origin": {"lat_deg": 38.0, "lon_deg": -98.0, "alt_m": 0.0},
    "aircraft": [
        {"id": "west", "profile": "c172p", "start": {"x_m": -800.0, "y_m": 0.0}, "heading_deg": 90,
         "speed_mps": 50.0, "altitude_m": 1000.0, "goal": {"x_m": 7000.0, "y_m": 0.0}},
        {"id": "east", "profile": "c172p", "start": {"x_m": 800.0, "y_m": 0.0}, "heading_deg": 270,
         "speed_mps": 50.0, "altitude_m": 1000.0, "goal": {"x_m": -7000.0, "y_m": 0.0}},
    ],
    "planner": {"name": "dmpc", "T_s": 5.0, "horizon": 20, "separation_L_m": 500.0, "goal_tolerance_m": 300.0},
    "simulation": {"duration_s": 60.0},
}


def _write(tmp_path, doc: dict, name: str = "s.yaml"):
    p = tmp_path / name
    p.write_text(yaml.safe_dump(doc, sort_keys=False))
    return p


def _planner_and_start(path):
    scn = load(str(path), [], ())
    profiles = load_profiles(scn)
    setup = planner_setup(scn, vehicle_limits(profiles), derive_seeds(scn.seed, len(scn.aircraft)).planner)
    inp = first_input(scn, profiles)
    x = {v: s.as_vector() for v, s in inp.states.items()}
    return DMPCPlanner(setup), x, {v: np.asarray(g, float) for v, g in inp.goals.items()}


def test_pair_certificate_proves_and_clears(tmp_path):
    """The pair's relaxed problem (any terminal state) is proven infeasible head-on at 1.6 km, and has a
    plan when one of them starts 2 km to the side: the certificate can go either way."""
    planner, x, goals = _planner_and_start(_write(tmp_path, HEADON_CLOSE))
    assert escape_status(planner, ["west", "east"], x, goals) == "infeasible"
    far = dict(x)
    far["west"] = x["west"] + np.array([0.0, 2000.0, 0.0, 0.0])
    assert escape_status(planner, ["west", "east"], far, goals) == "feasible"


def test_cli_refuses_a_start_that_does_not_exist(tmp_path, capsys):
    """harness run: exit 2, one message naming both vehicles, the binding constraint and a fix, nothing
    written."""
    path = _write(tmp_path, HEADON_CLOSE)
    out = tmp_path / "run"
    assert main(["run", str(path), "--world", "linear", "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert "no feasible start at t = 0 for west, east" in err
    assert "cannot be kept apart" in err and "proven" in err
    assert "further back along its heading" in err and "--allow-infeasible-start" in err
    assert not out.exists()


@pytest.mark.slow
def test_allow_infeasible_start_flies_and_says_the_guarantee_never_began(tmp_path):
    path = _write(tmp_path, HEADON_CLOSE)
    out = tmp_path / "run"
    main(["run", str(path), "--world", "linear", "--out", str(out), "--quiet", "--allow-infeasible-start"])
    rep = json.loads((out / "report.json").read_text())
    lin = rep["worlds"]["linear"]
    assert lin["verdict"] != "held"
    assert any(b["assumption"] == "a feasible start" for b in lin["broken_assumptions"])
    assert any(line.startswith("The guarantee never began") for line in lin["explanation"])


def _crossing(seed: int) -> dict:
    from tools.bench_feasible_start import crossing_doc

    doc = crossing_doc(seed, (3, 3), (6.0, 9.0), 2.0, 0.0)
    doc["simulation"]["duration_s"] = 200.0
    return doc


@pytest.mark.slow
@settings(max_examples=6, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(seed=st.integers(min_value=0, max_value=10_000))
def test_random_crossing_starts_or_is_refused_with_a_reason(tmp_path, seed):
    """Three aircraft (c172p/c182) on random short crossings in the linear twin: either the start is
    feasible, and then the twin keeps L with no infeasible sub-problem, or the start is refused with a
    diagnosis (binding constraint and fix)."""
    from harness.analysis.world_analysis import analyse, context_for
    from harness.sim.run_worlds import run_one_world

    path = _write(tmp_path, _crossing(seed), f"c{seed}.yaml")
    scn = load(str(path), [], ())
    chk = check_start(scn)
    event("refused" if not chk.feasible else "flown")
    if not chk.feasible:
        assert chk.info is not None and chk.info["binding"] and chk.info["fix"] and chk.info["message"]
        assert set(chk.vehicles) <= {a.id for a in scn.aircraft}
        return
    profiles = load_profiles(scn)
    world = run_one_world(scn, "linear", profiles)
    assert sum(1 for s in world.steps for x in s.stats if x.infeasible) == 0
    wa = analyse(world, context_for(scn, vehicle_limits(profiles)))
    assert wa.min_separation_m is None or wa.min_separation_m >= scn.planner.separation_L_m * (1 - 1e-9)
