"""Campaign files: validation with one-line errors, grid and sampled expansion, keys, derived seeds, the
scenario generator, and the summary's statistics."""
from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from harness.campaigns import spec as cmp
from harness.campaigns.summary import quantiles, summarize, wilson
from harness.scenario.model import ScenarioError

ROOT = Path(__file__).resolve().parents[2]
HEADON = str(ROOT / "scenarios" / "headon2.yaml")


def write(tmp_path: Path, data: dict, name: str = "c.yaml") -> Path:
    p = tmp_path / name
    p.write_text(yaml.safe_dump(data, sort_keys=False))
    return p


def base(**kw) -> dict:
    return {"name": "t", "base": HEADON, "worlds": "linear", **kw}


def test_grid_expansion_keys_and_overrides(tmp_path):
    plan = cmp.load(write(tmp_path, base(seeds=3, axes={"simulation.turbulence.severity": [0, 2],
                                                         "link.impairments.loss": [0.0, 0.25]},
                                         set={"simulation.duration_s": 60})))
    assert len(plan.runs) == 2 * 2 * 3
    assert [r.key for r in plan.runs[:4]] == ["severity=0,loss=0,rep=0", "severity=0,loss=0,rep=1",
                                             "severity=0,loss=0,rep=2", "severity=0,loss=0.25,rep=0"]
    r = plan.runs[3]
    assert r.axes == {"simulation.turbulence.severity": 0, "link.impairments.loss": 0.25}
    assert r.overrides == ("simulation.duration_s=60", "simulation.turbulence.severity=0",
                           "link.impairments.loss=0.25", f"seed={r.seed}")
    scn = cmp.scenario_for(plan, r)
    assert (scn.seed, scn.link.impairments.loss, scn.simulation.duration_s) == (r.seed, 0.25, 60)


def test_common_seeds_pair_axis_values_and_independent_ones_do_not(tmp_path):
    axes = {"simulation.turbulence.severity": [0, 1]}
    common = cmp.load(write(tmp_path, base(seeds=2, axes=axes)))
    seeds = {r.key: r.seed for r in common.runs}
    assert seeds["severity=0,rep=0"] == seeds["severity=1,rep=0"] != seeds["severity=0,rep=1"]
    indep = cmp.load(write(tmp_path, base(seeds=2, axes=axes, seed_pairing="independent"), "i.yaml"))
    s2 = {r.key: r.seed for r in indep.runs}
    assert len(set(s2.values())) == 4
    # a different campaign seed gives other instances
    other = cmp.load(write(tmp_path, base(seeds=2, axes=axes, seed=1), "o.yaml"))
    assert {r.seed for r in other.runs}.isdisjoint(seeds.values())


def test_seed_derivation_is_fixed():
    # Resuming a sweep relies on a key always deriving the same seed: the derivation must never change.
    assert cmp.derive_seed(0, "rep=0") == 104301731
    assert cmp.derive_seed(7, "severity=2,rep=13") == 1238750161


def test_listed_seeds_are_flown_as_given(tmp_path):
    plan = cmp.load(write(tmp_path, base(seeds=[3, 11])))
    assert [(r.key, r.seed) for r in plan.runs] == [("seed=3", 3), ("seed=11", 11)]


def test_random_sampling_draws_within_ranges_reproducibly(tmp_path):
    data = base(sample=12, axes={"simulation.wind.east_mps": {"uniform": [-4.0, 4.0]},
                                 "simulation.turbulence.severity": [1, 3]})
    a, b = cmp.load(write(tmp_path, data)), cmp.load(write(tmp_path, data, "b.yaml"))
    assert [r.axes for r in a.runs] == [r.axes for r in b.runs]
    east = [r.axes["simulation.wind.east_mps"] for r in a.runs]
    assert len(a.runs) == 12 and all(-4.0 <= e <= 4.0 for e in east) and len(set(east)) == 12
    assert {r.axes["simulation.turbulence.severity"] for r in a.runs} == {1, 3}
    assert a.runs[0].key.startswith("p000,east_mps=")


def test_override_values_survive_yaml():
    # PyYAML reads '1e-05' as a string: the override text must load back to the number itself
    assert cmp.override_text("link.impairments.latency_s", 1e-05) == "link.impairments.latency_s=1.0e-05"
    assert yaml.safe_load(cmp.override_text("a", {"east_mps": 3.0}).split("=", 1)[1]) == {"east_mps": 3.0}


@pytest.mark.parametrize("data, words", [
    (base(axes={"simulation.turbulence.severity": [0, 9]}), "run severity=9,rep=0: simulation.turbulence.severity"),
    (base(colour="red"), "colour: unknown key; allowed: name"),
    (base(base="nope.yaml"), "base: no scenario file"),
    (base(axes={"simulation.wind.east_mps": {"uniform": [0, 3]}}), "needs 'sample: COUNT'"),
    (base(axes={"seed": [1, 2]}), "seed is not an axis"),
    (base(axes={"planner.T_s": [5.0]}, set={"planner.T_s": 4.0}), "both an axis and in 'set'"),
    (base(seeds=0), "seeds"),
    (base(axes={"simulation.turbulence.severity": [1, 1]}), "repeats a value"),
    (base(axes={"planner.horizn": [1]}), "planner.horizn: unknown key; allowed: name, T_s"),
    (base(worlds="mars"), "worlds"),
    ({"name": "g", "base": {"generator": "nosuch"}}, "unknown generator 'nosuch'; known: paper_crossing"),
    ({"name": "g", "base": {"generator": "paper_crossing", "params": {"team_size": 1}}}, "team_size"),
])
def test_bad_campaign_is_one_line(tmp_path, data, words):
    p = write(tmp_path, data)
    with pytest.raises(ScenarioError) as ei:
        cmp.load(p)
    msg = str(ei.value)
    assert "\n" not in msg and words in msg and str(p) in msg


def test_cli_bad_campaign_exits_2_with_one_line(tmp_path):
    p = write(tmp_path, base(axes={"simulation.turbulence.severity": [0, 9]}))
    proc = subprocess.run([sys.executable, "-m", "harness.cli", "sweep", str(p), "--out", str(tmp_path / "o")],
                          capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and proc.stderr.startswith("harness sweep: ")
    assert "severity" in proc.stderr and not (tmp_path / "o").exists()


def test_paper_crossing_generator(tmp_path):
    plan = cmp.load(write(tmp_path, {"name": "g", "base": {"generator": "paper_crossing"}, "seeds": 2,
                                     "axes": {"generator.team_size": [3, 5]}, "worlds": "linear"}))
    scns = {r.key: cmp.scenario_for(plan, r) for r in plan.runs}
    s = scns["team_size=5,rep=1"]
    assert [a.id for a in s.aircraft] == ["v1", "v2", "v3", "v4", "v5"]
    assert all(a.start.x_m == -4000.0 and a.goal.x_m == 4000.0 and abs(a.goal.y_m) <= 4000.0 for a in s.aircraft)
    assert [a.start.y_m for a in s.aircraft] == [4000.0, 2000.0, 0.0, -2000.0, -4000.0]
    # the goals are the instance's randomness: same seed same goals, other seed other goals
    again = cmp.scenario_for(plan, plan.runs[3])
    assert again == s
    assert [a.goal.y_m for a in scns["team_size=5,rep=0"].aircraft] != [a.goal.y_m for a in s.aircraft]
    # the horizon reaches the farthest possible goal (the planner refuses one it cannot reach)
    assert s.planner.horizon * s.planner.T_s * 50.0 >= math.hypot(8000, 8000)


def test_wilson_interval_known_values():
    lo, hi = wilson(0, 10)
    assert lo == 0.0 and hi == pytest.approx(0.27753, abs=1e-5)
    lo, hi = wilson(5, 10)
    assert (lo, hi) == (pytest.approx(0.23659, abs=1e-5), pytest.approx(0.76341, abs=1e-5))
    assert wilson(20, 20)[1] == 1.0 and wilson(20, 20)[0] == pytest.approx(0.83887, abs=1e-5)
    assert wilson(0, 0) is None


def test_wilson_interval_holds_its_rate_and_the_rates_figure_draws_every_group():
    """The interval contains k/n for every k <= n (at k = 0 or n only rounding could put an end past it: 0 of 3
    gave a lower end of 1e-17, a negative error bar, and the sweep ended in an error after all its runs)."""
    from harness.campaigns.summary_report import rates_figure

    for n in range(1, 301):
        for k in range(n + 1):
            lo, hi = wilson(k, n)
            assert 0.0 <= lo <= k / n <= hi <= 1.0, (k, n)

    def group(value, held, n):
        return {"value": value, "failed": 0, "worlds": {"jsbsim": {
            "n": n, "verdicts": {"held": held, "held_although_assumption_broke": n - held},
            "held_rate": held / n, "held_wilson95": list(wilson(held, n))}}}

    summary = {"worlds": ["jsbsim"], "axes": ["simulation.turbulence.severity"],
               "marginals": {"simulation.turbulence.severity": [group(0, 3, 3), group(3, 0, 3), group(4, 10, 10)]}}
    png = rates_figure(summary)
    assert png is not None and png[:8] == b"\x89PNG\r\n\x1a\n"


def test_quantiles_skip_missing_values():
    q = quantiles([None, 3.0, 1.0, float("nan"), 2.0])
    assert q == {"min": 1.0, "p05": 1.1, "p50": 2.0, "p95": 2.9, "max": 3.0}
    assert quantiles([None]) is None


def test_summary_groups_rates_and_worst(tmp_path):
    plan = cmp.load(write(tmp_path, base(seeds=2, axes={"simulation.turbulence.severity": [0, 3]})))

    def rec(key, verdict, sep, ratio, failure=None):
        r = next(r for r in plan.runs if r.key == key)
        w = {"verdict": verdict, "min_separation_m": sep, "max_ratio": ratio, "steps_exceeding": int(ratio > 1),
             "infeasible": 0, "timeouts": 0, "work": 10, "arrived": 2, "aircraft": 2, "step_time_mean_s": 0.1,
             "step_time_max_s": 0.2, "wall_s": 1.0, "covering_f_w_mps2": 0.05 * ratio,
             "covering_bound_feasible": (ratio < 5) if ratio > 1 else None}
        return {"key": key, "axes": r.axes, "seed": r.seed, "separation_L_m": 500.0, "failure": failure,
                "worlds": {} if failure else {"linear": w}, "wall_s": 1.0}

    recs = [rec("severity=0,rep=0", "held", 700.0, 0.9), rec("severity=0,rep=1", "held", 650.0, 0.8),
            rec("severity=3,rep=0", "lost_assumption_broke", 450.0, 4.0), rec("severity=3,rep=1", "x", 0, 0, "boom")]
    s = summarize(plan, recs, str(tmp_path))
    assert (s["runs_total"], s["runs_done"], s["runs_failed"], s["runs_pending"]) == (4, 4, 1, 0)
    g0, g3 = s["groups"]
    assert g0["axes"] == {"simulation.turbulence.severity": 0}
    assert g0["worlds"]["linear"]["held"] == 2 and g0["worlds"]["linear"]["held_rate"] == 1.0
    assert g3["n"] == 2 and g3["failed"] == 1 and g3["worlds"]["linear"]["n"] == 1
    assert g3["worlds"]["linear"]["verdicts"] == {"lost_assumption_broke": 1}
    assert g3["worlds"]["linear"]["margin_over_L_m"]["min"] == -50.0
    # the counterfactual: the covering bound's spread, and the runs that needed more than F_w
    assert g0["worlds"]["linear"]["covering_f_w_mps2"]["max"] == pytest.approx(0.045)
    assert g0["worlds"]["linear"]["runs_needing_larger_f_w"] == 0
    assert (g3["worlds"]["linear"]["runs_needing_larger_f_w"], g3["worlds"]["linear"]["runs_feasible_with_covering_f_w"]) == (1, 1)
    assert s["worst"]["linear"][0]["key"] == "severity=3,rep=0"
    assert s["failures"] == [{"key": "severity=3,rep=1", "failure": "boom"}]
    assert [m["value"] for m in s["marginals"]["simulation.turbulence.severity"]] == [0, 3]


@pytest.mark.parametrize("extra, why", [
    ({"seeds": 1_000_000_000}, "1,000,000,000 runs"),
    ({"sample": 1_000_000_000, "axes": {"simulation.wind.speed_mps": {"uniform": [0, 5]}}}, "1,000,000,000 runs"),
    ({"axes": {f"simulation.duration_s_{i}": list(range(10)) for i in range(10)}}, "10,000,000,000 runs"),
])
def test_a_huge_campaign_is_refused_before_it_is_expanded(tmp_path, extra, why):
    p = tmp_path / "huge.yaml"
    p.write_text(yaml.safe_dump({"name": "huge", "base": str(ROOT / "scenarios" / "headon2.yaml"), **extra}))
    with pytest.raises(cmp.CampaignError, match=f"{why}.*--max-runs"):
        cmp.load(p)  # a billion RunSpecs would exhaust memory first: refused from the count alone
    assert cmp.run_count(cmp.parse(yaml.safe_load(p.read_text()), p)) > cmp.MAX_RUNS


@pytest.mark.parametrize("extra, where", [
    ({"seeds": "5"}, "seeds"), ({"seeds": [True]}, "seeds"), ({"name": "a\x00b"}, "name"),
    ({"seed": 1.5}, "seed"), ({"axes": {"simulation.wind.speed_mps": {"uniform": [float("-inf"), float("inf")]}},
                              "sample": 3}, "axes"),
])
def test_loose_types_in_a_campaign_are_refused(tmp_path, extra, where):
    p = tmp_path / "loose.yaml"
    p.write_text(yaml.safe_dump({"name": "loose", "base": str(ROOT / "scenarios" / "headon2.yaml"), **extra}))
    with pytest.raises(cmp.CampaignError, match=rf"{p}: {where}"):
        cmp.load(p)
