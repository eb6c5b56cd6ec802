"""The Python API: harness.run with a planner class defined here, read back as DataFrames; the output check."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import harness
import planners
from planners import Plan, PlannerInput, PlannerOutput, PlannerOutputError, PlannerSetup

ROOT = Path(__file__).resolve().parents[2]
HEADON = ROOT / "scenarios" / "headon2.yaml"


class HoldCourse:
    """Flies each aircraft's measured velocity on, unaccelerated: no avoidance, no claim."""

    capabilities = planners.Capabilities(claims_separation=False)

    def __init__(self, setup: PlannerSetup) -> None:
        self.setup = setup

    def step(self, inp: PlannerInput) -> PlannerOutput:
        n, T = self.setup.horizon, self.setup.T_s
        plans = {}
        for v in inp.active:
            s = inp.states[v]
            t = T * np.arange(n + 1)[:, None]
            plans[v] = Plan(v, inp.t_s, T, s.position_m + t * s.velocity_mps,
                            np.repeat(s.velocity_mps[None], n + 1, 0), np.zeros((n, 2)))
        return PlannerOutput(plans)


def test_a_planner_class_flies_from_code_and_its_tables_hold_what_it_planned():
    res = harness.run(HEADON, planner=HoldCourse, worlds="linear", overrides=["simulation.duration_s=90"])
    lin = res["linear"]
    # Head-on, nobody turns: the pair closes to (nearly) zero, and a planner without a claim gets that verdict.
    assert lin.verdict == "lost_no_guarantee"
    assert lin.min_separation_m < 50.0
    plans = lin.plans
    assert set(plans["aircraft"]) == set(res.scenario.ordered_ids())
    # the straight plans, row by row: x_j = x_0 + j T v_0 (exact, the planner wrote it so)
    first = plans[(plans["step"] == 0)]
    for _, g in first.groupby("aircraft"):
        dx = np.diff(g["x_m"].to_numpy())
        assert np.allclose(dx, g["vx_mps"].to_numpy()[0] * res.scenario.planner.T_s)
    last = first.sort_values("j").groupby("aircraft").tail(1)
    assert len(last) == 2 and last["ax_mps2"].isna().all() and (last["j"] == res.scenario.planner.horizon).all()
    truth = lin.truth
    assert list(truth.columns[:3]) == ["t_s", "aircraft", "x_m"]
    assert truth["t_s"].max() == pytest.approx(90.0)
    # the planner planned every step: the report must not say it never ran
    assert not any("never produced a plan" in s for s in lin.explanation)
    assert res.report["planner"]["name"].endswith("test_python_api:HoldCourse")
    assert res.run_dir is None and not res.held


def test_the_api_report_is_the_command_line_report(tmp_path):
    out = tmp_path / "run"
    res = harness.run(HEADON, worlds="linear", out=out, overrides=["simulation.duration_s=40"])
    mem = harness.run(HEADON, worlds="linear", overrides=["simulation.duration_s=40"])
    on_disk = json.loads((out / "report.json").read_text())
    on_disk.pop("timing")
    from harness.outputs.report import json_ready

    assert json_ready(res.report)["worlds"] == on_disk["worlds"]
    assert json_ready(mem.report)["worlds"] == on_disk["worlds"]
    assert mem.report["worlds"]["linear"]["min_separation_m"] == on_disk["worlds"]["linear"]["min_separation_m"]
    assert mem["linear"].events["kind"].tolist() == [e["kind"] for e in on_disk["worlds"]["linear"]["events"]]


class NaNPlanner(HoldCourse):
    def step(self, inp: PlannerInput) -> PlannerOutput:
        out = super().step(inp)
        v = inp.active[-1]
        out.plans[v].accels_mps2[3, 1] = np.nan  # changed after the Plan checked itself
        return out


def test_a_bad_plan_is_named_by_planner_step_vehicle_and_field():
    with pytest.raises(PlannerOutputError) as err:
        harness.run(HEADON, planner=NaNPlanner, worlds="linear", overrides=["simulation.duration_s=20"])
    msg = str(err.value)
    assert "NaNPlanner" in msg and "step 0" in msg and "accels_mps2" in msg and "non-finite" in msg


def test_a_plan_of_the_wrong_shape_fails_where_it_is_made():
    with pytest.raises(ValueError, match=r"positions_m has shape \(3, 2\); expected \(N \+ 1, 2\) = \(5, 2\)"):
        Plan("a", 0.0, 1.0, np.zeros((3, 2)), np.zeros((5, 2)), np.zeros((4, 2)))


def test_version_and_bad_input():
    assert harness.__version__ and harness.__version__ != "0+unknown"
    with pytest.raises(harness.ScenarioError, match="worlds"):
        harness.run(HEADON, worlds=("linear", "mars"))
