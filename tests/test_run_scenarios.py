"""Every scenario in scenarios/ runs end to end (shortened by an override), through the real CLI,
and its report agrees with its own truth.csv recomputed independently."""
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

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = sorted((ROOT / "scenarios").glob("*.yaml"))
SHORT_S = 40.0


def _harness(*args, cwd):
    return subprocess.run([sys.executable, "-m", "harness.cli", *args], capture_output=True, text=True, cwd=cwd)


def _recompute_min_sep(truth_csv: Path, arrived_at: dict) -> float:
    """Minimum inf-norm horizontal separation over common samples, from the CSV alone."""
    by_t = defaultdict(dict)
    with truth_csv.open() as f:
        for r in csv.DictReader(f):
            by_t[r["t_s"]][r["aircraft"]] = (float(r["x_m"]), float(r["y_m"]))
    best = np.inf
    for t, pos in by_t.items():
        for a, b in combinations(sorted(pos), 2):
            d = max(abs(pos[a][0] - pos[b][0]), abs(pos[a][1] - pos[b][1]))
            best = min(best, d)
    return best


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_scenario_runs_shortened(path, tmp_path):
    out = tmp_path / "run"
    p = _harness("run", str(path), "--out", str(out), "--quiet", "--set", f"simulation.duration_s={SHORT_S}",
                 "--set", "outputs.recording=false", "--set", "outputs.plots=false", cwd=tmp_path)
    assert p.returncode == 0, p.stderr[-3000:]
    rep = json.loads((out / "report.json").read_text())
    assert not (out / "PARTIAL").exists()
    resolved = yaml.safe_load((out / "scenario.resolved.yaml").read_text())
    assert resolved["simulation"]["duration_s"] == SHORT_S  # the override reached the run
    for world in ("linear", "jsbsim"):
        w = rep["worlds"][world]
        assert w["verdict"] in ("held", "held_although_assumption_broke", "lost_assumption_broke",
                                "lost_assumptions_held", "diverged", "lost_no_guarantee")
        assert w["sim_time_s"] <= SHORT_S + 0.5
        n_ac = len(resolved["aircraft"])
        if n_ac > 1 and w["min_separation_m"] is not None:
            got = _recompute_min_sep(out / world / "truth.csv", {})
            assert abs(got - w["min_separation_m"]) < 0.01, (world, got, w["min_separation_m"])
    if resolved["planner"]["name"] in ("dmpc", "centralized"):
        # the theorem's world: the robust planners must keep separation there (arrival does not avoid)
        assert rep["worlds"]["linear"]["verdict"] in ("held", "held_although_assumption_broke")
