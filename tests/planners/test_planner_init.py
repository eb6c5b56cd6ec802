"""The sequential initialisation with restarts: a greedy pass that leaves a vehicle with no feasible plan
is followed by passes with the stuck vehicles first (and their own HiGHS seeds), so the run starts with
a feasible plan for everyone and the recursive-feasibility argument applies from t = 0."""
from __future__ import annotations

from pathlib import Path

import pytest

from harness.scenario import model as sc
from harness.sim.run_worlds import load_profiles, run_one_world

ROOT = Path(__file__).resolve().parents[2]
# cross5 with this seed, each vehicle's whole sub-problem solved (init_goal_sectors off): the
# scenario-order greedy pass leaves a5 with no feasible plan, and the pass with a5 first leaves a4 with
# none (HiGHS's seed breaks the earlier vehicles' ties). With the goal sectors first (cross5's setting) the
# first pass finds a start for this seed, so the restarts are tested without them.
STUCK_SEED = 3612575918


def _first_step(*overrides: str):
    scn = sc.load(ROOT / "scenarios/cross5.yaml", [f"seed={STUCK_SEED}", "simulation.duration_s=1",
                                                   "planner.options.init_goal_sectors=false", *overrides])
    w = run_one_world(scn, "linear", load_profiles(scn))
    return w.steps[0]


def test_restarts_find_a_feasible_start_where_the_greedy_passes_get_stuck():
    step = _first_step()
    used = [st for st in step.stats if st.extra.get("init") == "sequential"]
    probes = [st for st in step.stats if st.extra.get("init") == "sequential (probe pass not used)"]
    assert sorted(st.vehicle for st in used) == ["a1", "a2", "a3", "a4", "a5"]
    assert not any(st.infeasible or st.timed_out for st in used)
    # the two probes that got stuck: a5 in the scenario's order, then a4 with a5 first
    assert [st.vehicle for st in probes if st.status == "Infeasible"] == ["a5", "a4"]
    assert not any(st.infeasible for st in step.stats)  # probes are work, not failures


@pytest.mark.slow  # ~20 s: the greedy pass, then the start on the routes
def test_one_pass_that_leaves_a5_stuck_still_starts_everyone_on_their_routes():
    # One greedy pass in the scenario's order leaves a5 without a plan that arrives inside the horizon
    # (the first test's probe); a fixed-wing vehicle may instead end its first plan on its final leg, so
    # the start exists and is found without softening anything.
    step = _first_step("planner.options.init_passes=1")
    assert sorted(step.plans) == ["a1", "a2", "a3", "a4", "a5"]
    assert not any(st.infeasible or st.fallback or st.timed_out for st in step.stats)
    assert {st.status for st in step.stats} == {"Optimal"}
