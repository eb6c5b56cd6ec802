"""The route MILP's back-off (planners/milp/backoff.py): after a MILP that found nothing better, the
vehicle's next MILPs wait 1, 2, 4, ... steps while its sub-problem keeps its shape; the plans flown
meanwhile are anchored plans that passed every check."""
from __future__ import annotations

import collections
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from harness.scenario import model as sc
from harness.sim.run_worlds import run_scenario
from planners.dmpc.subproblem import RESTING, SOLVED_STATUSES
from planners.milp.backoff import MilpBackoff

ROOT = Path(__file__).resolve().parents[2]


def _runs(b: MilpBackoff, steps: range, shape=("s",)) -> list[int]:
    """The steps at which the MILP runs when every run finds nothing and the shape never changes."""
    ran = []
    for k in steps:
        if not b.resting("a", k, shape):
            ran.append(k)
            b.ran("a", k, shape, improved=False)
    return ran


def test_waits_double_up_to_the_cap():
    assert _runs(MilpBackoff(8), range(40)) == [0, 2, 5, 10, 19, 28, 37]  # waits 1, 2, 4, 8, 8, 8
    assert _runs(MilpBackoff(0), range(6)) == list(range(6))  # 0: no waiting


def test_an_improvement_or_a_new_shape_runs_it_at_the_next_step():
    b = MilpBackoff(8)
    b.ran("a", 0, "s", improved=False)
    b.ran("a", 2, "s", improved=False)  # wait 2: steps 3 and 4 rest
    assert b.resting("a", 3, "s") and b.resting("a", 4, "s") and not b.resting("a", 5, "s")
    assert not b.resting("a", 3, "other shape")
    assert not b.resting("b", 3, "s")  # per vehicle
    b.ran("a", 5, "t", improved=False)  # a new shape starts again at a wait of 1
    assert b.resting("a", 6, "t") and not b.resting("a", 7, "t")
    b.ran("a", 7, "t", improved=True)
    assert not b.resting("a", 8, "t")
    b.ran("a", 8, "t", improved=False)
    b.forget("a")
    assert not b.resting("a", 9, "t")


@settings(max_examples=80, deadline=None)
@given(cap=st.integers(0, 12), events=st.lists(st.tuples(st.booleans(), st.integers(0, 2)), min_size=1, max_size=60))
def test_never_waits_longer_than_the_cap(cap, events):
    """Whatever the MILPs find and however the shape changes, no MILP waits more than ``cap`` steps after
    one that found nothing, and none at all after an improvement or a change of shape."""
    b = MilpBackoff(cap)
    last_run, last_shape, last_improved = None, None, True
    for k, (improved, shape) in enumerate(events):
        if b.resting("a", k, shape):
            assert last_run is not None and not last_improved and shape == last_shape
            assert k - last_run <= cap
            continue
        last_run, last_shape, last_improved = k, shape, improved
        b.ran("a", k, shape, improved)


def _long5_start(backoff: int):
    scn = sc.load(str(ROOT / "scenarios" / "long5.yaml"),
                  ["simulation.duration_s=60", f"planner.options.milp_backoff={backoff}"])
    return run_scenario(scn, worlds=("jsbsim",), parallel=False).worlds["jsbsim"]


@pytest.mark.slow  # ~8-10 s: in the full suite, not the fast tier
def test_long5_rests_the_milp_of_the_held_back_aircraft_and_flies_the_same():
    """long5 in the JSBSim world: a4, held behind a crossing, has a few steps of possible gain that the
    orderings never grant; its MILPs rest instead of proving that every step. Here the skipped MILPs are
    ones that would have found nothing, so the flight is the same bit for bit, with fewer MILPs."""
    rest, every = _long5_start(8), _long5_start(0)
    stats = [s for step in rest.steps for s in step.stats]
    resting = [s for s in stats if s.status == RESTING]
    assert resting and {s.vehicle for s in resting} == {"a4"}
    assert all(s.status in SOLVED_STATUSES and not s.fallback and not s.infeasible for s in stats)
    assert all(s.candidate_feasible for s in resting)  # a rest keeps a checked plan

    def milps(w):
        return collections.Counter(s.extra.get("solved_by") for step in w.steps for s in step.stats)["MILP"]

    assert milps(rest) < milps(every)
    assert RESTING not in {s.status for step in every.steps for s in step.stats}
    for v, tr in every.tracks.items():
        np.testing.assert_array_equal(rest.tracks[v].pos_m, tr.pos_m)
