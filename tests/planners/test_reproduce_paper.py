"""tools/reproduce_paper.py end to end on a tiny run: the records, the summary and the trajectory file."""
from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np

from harness.sim.linear_twin import min_separation_exact

ROOT = Path(__file__).resolve().parents[2]


def load_tool():
    spec = importlib.util.spec_from_file_location("reproduce_paper", ROOT / "tools" / "reproduce_paper.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_reproduce_paper_small_run(tmp_path):
    tool = load_tool()
    out = tmp_path / "results.json"
    rc = tool.main(["--teams", "2-3", "--instances", "1", "--seed", "7", "--out", str(out)])
    assert rc == 0
    doc = json.loads(out.read_text())
    for k in ("T_s", "V_mps", "F_mps2", "L_m", "seed", "horizon"):
        assert k in doc["parameters"]
    recs = doc["records"]
    assert {(r["team_size"], r["planner"]) for r in recs} == {(2, "dmpc"), (2, "centralized"), (3, "dmpc"),
                                                              (3, "centralized")}
    keys = {"instance", "team_size", "planner", "step2_time_s", "arrival_steps", "min_separation", "reached_all",
            "infeasible", "fallbacks"}
    for r in recs:
        assert keys <= set(r)
        assert r["reached_all"] and r["infeasible"] == 0 and r["min_separation"] >= doc["parameters"]["L_m"]
        assert r["fallbacks"] == 0 and r["candidate_infeasible"] == 0 and r["timeouts"] == 0
    # the trajectory file lets anyone recompute the separation exactly
    npz = np.load(tmp_path / "results_trajectories.npz", allow_pickle=False)
    r = next(x for x in recs if x["team_size"] == 3 and x["planner"] == "dmpc")
    rows = {v: npz[f"{r['trajectory_prefix']}/{v}"] for v in r["arrival_steps"]}
    assert all(a.shape[1] == 7 for a in rows.values())
    T = doc["parameters"]["T_s"]
    best = np.inf
    names = list(rows)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            n = min(len(rows[a]), len(rows[b]))
            for k in range(n - 1):
                m, _ = min_separation_exact(rows[a][k, 1:5], rows[a][k, 5:7], rows[b][k, 1:5], rows[b][k, 5:7], T)
                best = min(best, m)
            best = min(best, float(np.max(np.abs(rows[a][n - 1, 1:3] - rows[b][n - 1, 1:3]))))
    assert np.isclose(best, r["min_separation"])
    # consecutive rows follow the exact ZOH motion
    x = rows["v1"]
    pred = x[:-1, 1:3] + x[:-1, 3:5] * T + 0.5 * x[:-1, 5:7] * T**2
    assert np.allclose(pred, x[1:, 1:3])


def test_worst_case_disturbance_needs_no_fallback(tmp_path):
    """Worst-case vertices put the realised separation exactly on the tightened bound: every sub-problem
    must still solve (no fallback, no infeasibility) and the run must say so in its exit code."""
    tool = load_tool()
    out = tmp_path / "wc.json"
    rc = tool.main(["--teams", "4", "--instances", "2", "--seed", "0", "--centralized-max", "0",
                    "--disturbance", "worst_case", "--out", str(out)])
    doc = json.loads(out.read_text())
    assert doc["parameters"]["disturbance"] == "worst_case"
    t = doc["summary"]["totals"]
    assert (t["fallbacks"], t["infeasible"], t["candidate_infeasible"], t["separation_losses"]) == (0, 0, 0, 0)
    assert all(r["reached_all"] for r in doc["records"])
    assert rc == 0


def test_path_length_is_the_arc_length_of_the_zoh_motion():
    tool = load_tool()
    from tools.paper_summary import path_length_m

    # constant velocity (3, 4) m/s for 2 steps of 1 s: 10 m
    cv = np.array([[0.0, 0, 0, 3, 4, 0, 0], [1.0, 3, 4, 3, 4, 0, 0], [2.0, 6, 8, 3, 4, 0, 0]])
    assert np.isclose(path_length_m(cv), 10.0)
    # from rest at 2 m/s^2 along x for 3 s, then arrival: a t^2 / 2 = 9 m
    acc = np.array([[0.0, 0, 0, 0, 0, 2, 0], [3.0, 9, 0, 6, 0, 0, 0]])
    assert np.isclose(path_length_m(acc), 9.0)
    # a speed that passes through zero (reversal): the path counts both ways, 2 x (2^2 / 2 / 1) = 4 m
    rev = np.array([[0.0, 0, 0, 2, 0, -1, 0], [4.0, 0, 0, -2, 0, 0, 0]])
    assert np.isclose(path_length_m(rev), 4.0)
    assert path_length_m(cv[:1]) == 0.0
    # a turn (v across a): against a polyline through 200,001 points of the parabola
    turn = np.array([[0.0, 0, 0, 1, 0, 0, 1], [2.0, 2, 2, 1, 2, 0, 0]])
    tt = np.linspace(0.0, 2.0, 200_001)
    pts = np.column_stack([tt, 0.5 * tt**2])
    assert np.isclose(path_length_m(turn), np.sum(np.hypot(*np.diff(pts, axis=0).T)), rtol=1e-8)
    assert tool.path_length_m is path_length_m


def test_compare_paths_against_a_reference():
    load_tool()
    from tools.paper_summary import compare_paths

    base = dict(team_size=2, instance=0, planner="dmpc", x0={"a": [0]}, goals={"a": [1]})
    ref = [dict(base, arrival_steps={"a": 5, "b": 6}, path_m={"a": 10.0, "b": 20.0})]
    rec = [dict(base, arrival_steps={"a": 5, "b": None}, path_m={"a": 10.5, "b": 25.0}),
           dict(base, planner="centralized", arrival_steps={"a": 5}, path_m={"a": 99.0})]
    got = compare_paths(rec, ref)["2"]
    assert got["n_vehicles"] == 1  # b did not arrive here; the centralized record is not compared
    assert np.isclose(got["mean_extra_pct"], 5.0) and np.isclose(got["max_extra_pct"], 5.0)
    assert np.isclose(got["mean_extra_m"], 0.5)
    other = [dict(base, instance=1, arrival_steps={"a": 5}, path_m={"a": 1.0})]
    assert compare_paths(other, ref) == {}  # no reference for that instance
