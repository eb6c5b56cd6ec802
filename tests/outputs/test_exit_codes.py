"""harness run's exit status is the verdict, so CI can gate on a run: 0 held, 3 lost, 4 held although an
assumption broke, 5 diverged; --exit-zero keeps 0. Real runs of the linear twin, in this process."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from harness.cli import EXIT_CODES, _build_parser, main, verdict_status

ROOT = Path(__file__).resolve().parents[2]
HEADON = str(ROOT / "scenarios/headon2.yaml")
# GoStraight flies both aircraft nose to nose along the line: separation is lost near t = 70 s.
STRAIGHT = ["--trust-planner", "tests.user_planners", "--set", "planner.name=tests.user_planners:GoStraight",
            "--set", "planner.options={}", "--set", "simulation.duration_s=80", "--world", "linear", "--quiet",
            "--set", "outputs.recording=false", "--set", "outputs.plots=false"]


def _report(verdicts: dict[str, str]) -> dict:
    return {"worlds": {w: {"verdict": v} for w, v in verdicts.items()}}


@pytest.mark.parametrize("verdicts, status", [
    ({"linear": "held", "jsbsim": "held"}, 0),
    ({"linear": "held", "jsbsim": "held_although_assumption_broke"}, 4),
    ({"linear": "held", "jsbsim": "lost_assumption_broke"}, 3),
    ({"linear": "lost_assumptions_held"}, 3),
    ({"linear": "lost_no_guarantee", "jsbsim": "diverged"}, 3),
    ({"linear": "held_although_assumption_broke", "jsbsim": "diverged"}, 5),
])
def test_the_worst_world_sets_the_status(verdicts, status):
    assert verdict_status(_report(verdicts)) == status


def test_a_lost_run_exits_3_and_exit_zero_keeps_0(tmp_path, capsys):
    assert main(["run", HEADON, "--out", str(tmp_path / "a"), *STRAIGHT]) == 3
    rep = json.loads((tmp_path / "a" / "report.json").read_text())
    assert rep["worlds"]["linear"]["verdict"].startswith("lost")
    assert main(["run", HEADON, "--out", str(tmp_path / "b"), "--exit-zero", *STRAIGHT]) == 0
    assert "Separation was lost" in capsys.readouterr().out  # the verdict is printed either way


def test_the_codes_are_in_the_help():
    run = next(a for a in _build_parser()._actions if a.dest == "cmd").choices["run"]
    text = run.format_help()
    for line in EXIT_CODES.splitlines():
        assert line in text
