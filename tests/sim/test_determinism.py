"""One seed drives every random choice: the same scenario and seed give the same report.json, byte for
byte apart from its ``timing`` section (the only wall-clock figures), and the same truth and tlog;
another seed does not."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
OVERRIDES = ["planner.name=tests.user_planners:GoStraight", "simulation.duration_s=20",
             "simulation.turbulence.severity=3", "link.impairments.loss=0.2", "link.impairments.latency_s=0.3",
             "link.impairments.jitter_s=0.1", "outputs.recording=false", "outputs.plots=false"]


def _run(seed: int, out: Path) -> dict:
    args = [sys.executable, "-m", "harness.cli", "run", "--exit-zero", str(ROOT / "scenarios/headon2.yaml"), "--quiet", "--out", str(out),
            "--trust-planner", "tests.user_planners"]
    for o in OVERRIDES + [f"seed={seed}"]:
        args += ["--set", o]
    p = subprocess.run(args, capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 0, p.stderr[-2000:]
    rep = json.loads((out / "report.json").read_text())
    # wall-clock figures live in "timing" only (the phases of the run among them), never elsewhere
    assert set(rep["timing"]["phases_s"]) == {"worlds", "analysis", "counterfactual", "recording", "plots"}
    del rep["timing"]
    return rep


def test_same_seed_same_report_other_seed_differs(tmp_path):
    rep1, rep2, rep3 = _run(4, tmp_path / "a"), _run(4, tmp_path / "b"), _run(5, tmp_path / "c")
    assert json.dumps(rep1, sort_keys=True) == json.dumps(rep2, sort_keys=True)
    for w in ("linear", "jsbsim"):
        assert (tmp_path / "a" / w / "truth.csv").read_bytes() == (tmp_path / "b" / w / "truth.csv").read_bytes()
        # turbulence, link impairments and the linear disturbance all follow the seed
        assert (tmp_path / "c" / w / "truth.csv").read_bytes() != (tmp_path / "a" / w / "truth.csv").read_bytes()
    assert (tmp_path / "a" / "link.tlog").read_bytes() == (tmp_path / "b" / "link.tlog").read_bytes()
    assert rep3["worlds"]["jsbsim"]["link"]["vehicle_to_ground"]["total"]["lost"] != \
        rep1["worlds"]["jsbsim"]["link"]["vehicle_to_ground"]["total"]["lost"]


@pytest.mark.slow
def test_same_report_under_a_cpu_hog_with_budgets_that_bind(tmp_path):
    """Work budgets, not the clock, stop the solves: with budgets small enough to bind, a run on a loaded
    machine gives the report of a run on a quiet one."""
    import subprocess as sp

    def run(out: Path) -> dict:
        # one branch-and-bound node per solve, optimal arrival asked for: the budget stops solves early
        args = [sys.executable, "-m", "harness.cli", "run", "--exit-zero", str(ROOT / "scenarios/paper4.yaml"), "--quiet", "--out", str(out),
                "--world", "linear", "--set", "simulation.duration_s=40", "--set", "planner.options.strategy=full",
                "--set", "planner.mip_rel_gap=0", "--set", "planner.options.mip_max_nodes=1",
                "--set", "planner.options.init_mip_max_nodes=1", "--set", "planner.options.mip_abs_gap=0.99",
                "--set", "outputs.recording=false", "--set", "outputs.plots=false"]
        p = sp.run(args, capture_output=True, text=True, cwd=ROOT)
        assert p.returncode == 0, p.stderr[-2000:]
        rep = json.loads((out / "report.json").read_text())
        del rep["timing"]
        return rep

    quiet = run(tmp_path / "quiet")
    hogs = [sp.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(3)]
    try:
        loaded = run(tmp_path / "loaded")
    finally:
        for h in hogs:
            h.kill()
    assert quiet["worlds"]["linear"]["planner_health"]["timeouts"] > 0  # the budget binds
    assert json.dumps(quiet, sort_keys=True) == json.dumps(loaded, sort_keys=True)
    assert (tmp_path / "quiet/linear/truth.csv").read_bytes() == (tmp_path / "loaded/linear/truth.csv").read_bytes()
