"""One seed drives every random choice: the same scenario and seed give the same result; another seed does not."""
from pathlib import Path

import numpy as np

from harness import scenario as sc
from harness.report import build_report, truth_csv
from harness.run import load_profiles, run_scenario, vehicle_limits

ROOT = Path(__file__).resolve().parents[1]
OVERRIDES = ["planner.name=tests.user_planners:GoStraight", "simulation.duration_s=20",
             "simulation.turbulence.severity=3", "link.impairments.loss=0.2", "link.impairments.latency_s=0.3",
             "link.impairments.jitter_s=0.1"]

WALL_CLOCK_KEYS = {"wall_time_s", "step_time_s", "subproblem_time_s", "timing", "tlog"}


def _strip(x):
    if isinstance(x, dict):
        return {k: _strip(v) for k, v in x.items() if k not in WALL_CLOCK_KEYS}
    if isinstance(x, list):
        return [_strip(v) for v in x]
    return x


def _run(seed, tmp):
    scn = sc.load(ROOT / "scenarios/headon2.yaml", OVERRIDES + [f"seed={seed}"])
    res = run_scenario(scn, run_dir=tmp)
    rep = build_report(res, vehicle_limits(load_profiles(scn)))
    return res, _strip(rep)


def test_same_seed_same_report_other_seed_differs(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    (tmp_path / "c").mkdir()
    r1, rep1 = _run(4, tmp_path / "a")
    r2, rep2 = _run(4, tmp_path / "b")
    assert rep1 == rep2
    for w in ("linear", "jsbsim"):
        assert truth_csv(r1.worlds[w]) == truth_csv(r2.worlds[w])
    assert (tmp_path / "a" / "link.tlog").read_bytes() == (tmp_path / "b" / "link.tlog").read_bytes()
    r3, rep3 = _run(5, tmp_path / "c")
    # turbulence, link impairments and the linear disturbance all follow the seed
    assert truth_csv(r3.worlds["jsbsim"]) != truth_csv(r1.worlds["jsbsim"])
    assert truth_csv(r3.worlds["linear"]) != truth_csv(r1.worlds["linear"])
    assert rep3["worlds"]["jsbsim"]["link"]["vehicle_to_ground"]["total"]["lost"] != \
        rep1["worlds"]["jsbsim"]["link"]["vehicle_to_ground"]["total"]["lost"]
