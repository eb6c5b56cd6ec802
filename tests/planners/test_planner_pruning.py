"""Reachability pruning never makes a feasible sub-problem infeasible: a realised separation exactly on
the tightened bound (what worst-case disturbances produce) keeps its face, with and without pruning and
with and without a candidate; and HiGHS's verdict on the MIP start is reported as it is."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from planners.contract import PlannerSetup, VehicleLimits
from planners.dmpc.milp_options import MilpOptions
from planners.dmpc.plumbing import Other, check_all
from planners.dmpc.problem import make_vehicle_model
from planners.dmpc.subproblem import SOLVED_STATUSES, solve_single
from planners.milp.container import Budget, Milp

LIM = VehicleLimits(v_max_mps=0.8, f_max_mps2=0.2, f_w_mps2=0.02)
TOL = 1e-6  # the check tolerance of these problems (1e-6 of a length scale of 1 m)
N = 12


def _setup():
    return PlannerSetup(vehicles=("p", "q"), limits={"p": LIM, "q": LIM}, T_s=1.0, horizon=N,
                        separation_L_m=0.6, goal_tolerance_m=0.3, mip_rel_gap=0.0)


def _problem(x: float, Lb: float):
    """p at rest at (x, 0), goal 3 m behind it; q exactly Lb ahead in floating point (x + Lb - x may
    round below Lb), flying away. Only the face 'q ahead of p' can hold at step 0."""
    vm = make_vehicle_model("p", LIM, 1.0, N)
    x0 = np.array([x, 0.0, 0.0, 0.0])
    goal = np.array([x - 3.0, 0.0])
    rq = np.array([[x + Lb + 0.3 * j, 0.0] for j in range(N + 1)])
    other = Other("q", rq, N, np.full(N + 2, Lb))
    return vm, x0, goal, other


def _solve(vm, x0, goal, others, cand, opts):
    return solve_single(vm, x0, goal, 0.3, others, cand, cand is not None, _setup(), opts, 1, TOL)


def _check_not_pruned_away(x: float, Lb: float, opts: MilpOptions):
    vm, x0, goal, other = _problem(x, Lb)
    alone, st0 = _solve(vm, x0, goal, [], None, opts)
    assert st0.status == "Optimal" and not st0.infeasible
    # the plan flown alone stays behind q: the numeric check accepts it against q
    assert not check_all(vm, alone, goal, 0.3, [other], TOL)
    tr, st = _solve(vm, x0, goal, [other], alone, opts)
    assert st.status in SOLVED_STATUSES, st.status
    assert not st.fallback and not st.infeasible
    if opts.strategy == "full":  # (the anchored path proves the candidate optimal without a MILP here)
        assert st.extra["start_accepted"] is True
    assert tr.arrival == alone.arrival
    # without a candidate (initial solve, goal change) the same problem is no false infeasibility
    tr2, st2 = _solve(vm, x0, goal, [other], None, opts)
    assert st2.status == "Optimal" and not st2.infeasible and not st2.fallback
    assert not check_all(vm, tr2, goal, 0.3, [other], TOL)


@pytest.mark.parametrize("strategy", ["full", "anchored"])
def test_separation_equal_to_the_bound_keeps_its_face(strategy):
    assert 0.3 - (0.3 + 0.6) > -0.6  # the rounding this case is built on: q is 1 ulp short of Lb ahead
    _check_not_pruned_away(0.3, 0.6, MilpOptions(strategy=strategy))


@pytest.mark.parametrize("strategy", ["full", "anchored"])
def test_separation_equal_to_the_bound_without_pruning(strategy):
    _check_not_pruned_away(0.3, 0.6, MilpOptions(prune=False, strategy=strategy))


@settings(max_examples=25, deadline=None, derandomize=True)
@given(x=st.floats(-50.0, 50.0), Lb=st.floats(0.6, 1.2))
def test_separation_on_the_bound_is_never_infeasible(x, Lb):
    _check_not_pruned_away(x, Lb, MilpOptions(strategy="full"))


def _tiny_milp() -> Milp:
    """min x + y, x + y >= 1.5, x integer in [0, 3], y continuous in [0, 0.2]: optimum x = 2, y = 0."""
    m = Milp()
    m.add_vars(1, 0.0, 3.0, cost=1.0, integer=True)
    m.add_vars(1, 0.0, 0.2, cost=1.0)
    m.add_row([0, 1], [1.0, 1.0], lo=1.5)
    return m


def test_start_accepted_only_when_highs_takes_it_as_incumbent():
    m = _tiny_milp()
    assert m.solve(Budget(), 0.0).start_accepted is None
    good = m.solve(Budget(), 0.0, start=np.array([2.0, 0.0]))
    assert good.start_accepted is True and good.objective == 2.0
    # infeasible start (row violated by 0.5): HiGHS only uses it as a hint, it is not accepted
    bad = m.solve(Budget(), 0.0, start=np.array([1.0, 0.0]))
    assert bad.start_accepted is False
    assert bad.x is not None and bad.objective == 2.0
