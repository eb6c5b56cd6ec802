"""The requirements' robustness against hand computation (rtamt's STL and the built-ins), and the linear
twin flying exactly the disturbance sequence an adversary gives it, at the world's own bound."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from harness.falsify.requirements import builtin_margins, robustness, signals
from harness.falsify.search_spec import Requirement
from harness.scenario.model import ScenarioError, load
from harness.worlds.linear_world import LinearWorld
from planners.contract import VehicleLimits

ROOT = Path(__file__).resolve().parents[2]


def _truth(tmp_path: Path) -> Path:
    """Two aircraft closing head-on along x at 100 m/s relative, 1000 m apart at t = 0, 10 Hz for 8 s."""
    rows = ["t_s,aircraft,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps"]
    for n in range(81):
        t = n / 10
        rows.append(f"{t:.3f},a,{50 * t:.3f},0.000,1000.000,50.000,0.000,0.000")
        rows.append(f"{t:.3f},b,{1000 - 50 * t:.3f},30.000,1010.000,-50.000,0.000,0.000")
    d = tmp_path / "run" / "linear"
    d.mkdir(parents=True)
    (d / "truth.csv").write_text("\n".join(rows) + "\n")
    (tmp_path / "run" / "report.json").write_text(json.dumps({"separation_L_m": 500.0, "worlds": {"linear": {
        "min_separation_m": 600.0, "disturbance_audit": {"max_ratio": 0.5}, "arrivals": {}}}}))
    return tmp_path / "run"


def test_stl_robustness_is_the_hand_computed_margin(tmp_path):
    run = _truth(tmp_path)
    scn = load(ROOT / "scenarios" / "headon2.yaml", ["aircraft.0.id=a", "aircraft.1.id=b"])
    sig = signals(run / "linear" / "truth.csv", ("a", "b"))
    hsep = np.maximum(np.abs(1000 - 100 * sig["time"]), 30.0)
    assert np.allclose(sig["sep"], hsep) and np.allclose(sig["vsep_a_b"], 10.0)
    for formula, expect in [("always (sep >= L)", float(hsep.min()) - 500.0),  # 200 m at t = 8 s
                            ("always[0:2] (sep >= L)", 800.0 - 500.0),
                            ("eventually (sep <= L)", 500.0 - float(hsep.min())),
                            ("always (speed_a <= vmax_a)", 56.0 - 50.0)]:
        rob, _ = robustness(Requirement(stl=formula), run, "linear", scn)
        assert rob == pytest.approx(expect, abs=1e-6), formula


def test_builtin_margins():
    rep = {"separation_L_m": 500.0, "worlds": {"linear": {
        "min_separation_m": 487.5, "disturbance_audit": {"max_ratio": 1.25},
        "arrivals": {"a": {"reached": True, "t_s": 100.0}, "b": {"reached": True, "t_s": 112.0}}}}}
    m = builtin_margins(rep, "linear", 30.0)
    assert m == {"separation": -12.5, "assumption": pytest.approx(-0.25), "arrival_spread": 18.0}
    rep["worlds"]["linear"]["arrivals"]["b"] = {"reached": False, "t_s": None}
    rep["worlds"]["linear"]["disturbance_audit"]["max_ratio"] = None  # infinite: the planner assumed 0
    m = builtin_margins(rep, "linear", 30.0)
    assert m["arrival_spread"] == -30.0 and m["assumption"] is None


def test_twin_flies_the_given_sequence_at_the_world_bound():
    lim = {"a": VehicleLimits(v_max_mps=56.0, f_max_mps2=0.78, f_w_mps2=0.0, v_min_mps=44.0)}
    seq = {"a": [[1.0, -0.5], [0.25, 0.0]]}
    w = LinearWorld({"a": np.array([0.0, 0.0, 50.0, 0.0])}, {"a": 1000.0}, lim, "sequence", 1.0,
                    np.random.default_rng(0), 10.0, 1, bound_mps2=0.04, sequence=seq)
    from planners.contract import PlannerOutput

    for k in range(3):
        w.advance_to(k * 50, ["a"])
        w.command(k * 5.0, PlannerOutput(plans={}), ["a"])
    assert np.allclose(w.w_log["a"], [[0.04, -0.02], [0.01, 0.0], [0.0, 0.0]])


@pytest.mark.parametrize("override, expect", [
    ("simulation.linear_disturbance.sequence={west: [[1.5, 0]]}", "fraction of the bound in [-1, 1]"),
    ("simulation.linear_disturbance.sequence={nope: [[0, 0]]}", "unknown aircraft 'nope'"),
])
def test_bad_sequence_is_refused(override, expect):
    with pytest.raises(ScenarioError, match=expect.replace("[", r"\[").replace("]", r"\]")):
        load(ROOT / "scenarios" / "headon2.yaml", ["simulation.linear_disturbance.mode=sequence", override])
