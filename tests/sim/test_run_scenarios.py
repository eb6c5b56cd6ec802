"""Every scenario in scenarios/ runs end to end (shortened by an override), through the real CLI; its
report agrees with its own truth.csv recomputed independently, and its verdicts follow from its figures."""
import csv
import json
import subprocess
import sys
from collections import defaultdict
from itertools import combinations
from pathlib import Path

import numpy as np
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = sorted((ROOT / "scenarios").glob("*.yaml"))
SHORT_S = 40.0


def _harness(*args, cwd):
    return subprocess.run([sys.executable, "-m", "harness.cli", *args], capture_output=True, text=True, cwd=cwd)


def _recompute(truth_csv: Path) -> tuple[float, float]:
    """From the CSV alone: the minimum inf-norm horizontal separation over common samples, and the
    largest horizontal speed (m/s) of any aircraft."""
    by_t = defaultdict(dict)
    vmax = 0.0
    with truth_csv.open() as f:
        for r in csv.DictReader(f):
            by_t[r["t_s"]][r["aircraft"]] = (float(r["x_m"]), float(r["y_m"]))
            vmax = max(vmax, float(np.hypot(float(r["vx_mps"]), float(r["vy_mps"]))))
    best = np.inf
    for _t, pos in by_t.items():
        for a, b in combinations(sorted(pos), 2):
            best = min(best, max(abs(pos[a][0] - pos[b][0]), abs(pos[a][1] - pos[b][1])))
    return best, vmax


def _consistent(w: dict, L: float, claims: bool) -> None:
    """The verdict follows from the report's own figures (the verdict is a function of the analysis)."""
    broken = w["broken_assumptions"]
    ms = w["min_separation_m"]
    if w["diverged"]:
        assert w["verdict"] == "diverged"
        return
    held = ms is None or ms >= L
    if held:
        assert w["verdict"] == ("held_although_assumption_broke" if broken else "held"), (w["verdict"], ms, broken)
    elif not claims:
        assert w["verdict"] == "lost_no_guarantee"
    else:
        assert w["verdict"] == ("lost_assumption_broke" if broken else "lost_assumptions_held")
    names = {b["assumption"] for b in broken}
    assert ("disturbance bound F_w" in names) == (w["disturbance_audit"]["steps_exceeding"] > 0)
    assert ("sub-problem feasibility" in names) == (w["planner_health"]["infeasible"] > 0)
    for b in broken:
        assert b["sentence"] and (b["first_t_s"] is not None or b["assumption"] == "the planner ran")


@pytest.mark.slow
@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_scenario_runs_shortened(path, tmp_path):
    out = tmp_path / "run"
    p = _harness("run", "--exit-zero", str(path), "--out", str(out), "--quiet", "--set", f"simulation.duration_s={SHORT_S}",
                 "--set", "outputs.recording=false", "--set", "outputs.plots=false", cwd=tmp_path)
    assert p.returncode == 0, p.stderr[-3000:]
    rep = json.loads((out / "report.json").read_text())
    assert not (out / "PARTIAL").exists()
    resolved = yaml.safe_load((out / "scenario.resolved.yaml").read_text())
    assert resolved["simulation"]["duration_s"] == SHORT_S  # the override reached the run
    L = rep["separation_L_m"]
    claims = resolved["planner"]["name"] in ("dmpc", "centralized")
    for world in ("linear", "jsbsim"):
        w = rep["worlds"][world]
        _consistent(w, L, claims)
        assert w["sim_time_s"] <= SHORT_S + 1e-9
        if len(resolved["aircraft"]) > 1 and w["min_separation_m"] is not None:
            sampled, vmax = _recompute(out / world / "truth.csv")
            reported_sampled = min(p["min_separation_sampled_m"] for p in w["pairs"] if p["min_separation_sampled_m"] is not None)
            assert abs(sampled - reported_sampled) < 0.01, (world, sampled, reported_sampled)  # CSV rounding: 1 mm
            # continuous time: never above the samples, never below what closing at twice the top speed for
            # half a truth period allows
            dt = 1.0 / resolved["simulation"]["truth_hz"]
            assert sampled - 2 * vmax * dt / 2 - 0.01 <= w["min_separation_m"] <= sampled + 0.01, (world, w["min_separation_m"])
    if claims:
        # the theorem's world: the robust planners keep separation with every assumption holding
        lin = rep["worlds"]["linear"]
        assert lin["verdict"] == "held", lin["explanation"]
        h = lin["planner_health"]
        assert h["infeasible"] == h["candidate_infeasible"] == h["fallbacks"] == 0
