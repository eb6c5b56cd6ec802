"""harness falsify end to end on the linear twin (real HiGHS, real nevergrad, real rtamt): the nominal MPC
is falsified and its worst case replays from the command the search wrote; a resumed search tells the
optimizer the logged results and asks the same points; the robust DMPC holds against the adversary
inside its bound."""
from __future__ import annotations

import json
import shlex
from pathlib import Path

import pytest
import yaml

from harness.cli import main

ROOT = Path(__file__).resolve().parents[2]


def _search(tmp_path: Path, **changes) -> Path:
    data = {"name": "t", "base": str(ROOT / "scenarios" / "headon2.yaml"), "world": "linear", "seed": 4,
            "adversary": {"kind": "twin_disturbance", "hold_steps": 2}, "requirement": {"builtin": "separation"},
            "optimizer": {"name": "NGOpt", "batch": 2}, "budget": 4, **changes}
    f = tmp_path / "search.yaml"
    f.write_text(yaml.safe_dump(data))
    return f


def _trials(out: Path) -> list[dict]:
    return [json.loads(line) for line in (out / "trials.jsonl").read_text().splitlines()]


@pytest.mark.slow
def test_nominal_mpc_is_falsified_and_its_worst_case_replays(tmp_path):
    # the planner assumes no disturbance; the air's adversary has 0.15 m/s^2 per axis
    f = _search(tmp_path, set={"planner.disturbance_bound_mps2": 0.0}, seed_pairing="scenario",
                adversary={"kind": "twin_disturbance", "hold_steps": 2, "bound_mps2": 0.15})
    out = tmp_path / "out"
    assert main(["falsify", str(f), "--out", str(out), "--quiet"]) == 0
    trials = _trials(out)
    assert [t["key"] for t in trials] == ["s00001", "s00002", "s00003", "s00004"]
    worst = min(trials, key=lambda t: t["loss"])
    assert worst["falsified"] and worst["robustness"] < 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["falsified"] and summary["worst"]["key"] == worst["key"]
    assert "FALSIFIED" in (out / "report.md").read_text()
    assert (out / "worst" / "recording.rrd").is_file() and (out / "convergence.png").is_file()
    # the command the search wrote replays the worst case: the same closest approach
    cmd = shlex.split((out / "worst" / "REPLAY").read_text())
    assert cmd[0] == "harness"
    assert main(cmd[1:] + ["--quiet"]) in (0, 3)  # 3: harness run's status for a run that lost separation
    rep = json.loads((Path(cmd[cmd.index("--out") + 1]) / "report.json").read_text())
    assert rep["worlds"]["linear"]["min_separation_m"] - 500.0 == pytest.approx(worst["robustness"], abs=1e-9)
    assert summary["worst"]["robustness_replayed"] == pytest.approx(worst["robustness"], abs=1e-9)

    # a search killed after two evaluations: resumed, it asks the same points and gets the same results
    lines = (out / "trials.jsonl").read_text().splitlines(keepends=True)
    (out / "trials.jsonl").write_text("".join(lines[:2]) + lines[2][:40])  # a torn third line
    assert main(["falsify", str(f), "--out", str(out), "--quiet", "--resume"]) == 0
    again = _trials(out)
    assert [(t["key"], t["robustness"], t["adversary"]) for t in again] == \
           [(t["key"], t["robustness"], t["adversary"]) for t in trials]


@pytest.mark.slow
def test_robust_dmpc_is_not_falsified_by_the_adversary_inside_its_bound(tmp_path):
    f = _search(tmp_path, baseline="random", budget=3)  # planner and adversary both at the c172p's F_w
    out = tmp_path / "out"
    assert main(["falsify", str(f), "--out", str(out), "--quiet"]) == 0
    trials = _trials(out)
    assert len(trials) == 6 and {t["arm"] for t in trials} == {"search", "random"}
    for t in trials:
        assert t["robustness"] >= 0.0, t["key"]
        assert t["margins"]["assumption"] >= -1e-6  # the disturbance stayed inside the planner's bound
        assert t["worlds"]["linear"]["infeasible"] == 0
    assert not json.loads((out / "summary.json").read_text())["falsified"]
