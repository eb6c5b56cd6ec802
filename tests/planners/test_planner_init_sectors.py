"""The initialisation's goal-sector restriction (planners.dmpc.milp_options init_goal_sectors): with no candidate, a
sub-problem is first solved with every step's minimum-speed sector fixed to the one facing the goal. It is
a restriction, so (1) its plan is a point of the whole sub-problem, by HiGHS's own verdict on it as a MIP
start of the whole MILP, (2) it never arrives earlier than the whole sub-problem's optimum, and (3) when it
has no plan the whole sub-problem is solved, so it never makes a feasible start infeasible."""
from __future__ import annotations

from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from harness.scenario import model as sc
from harness.sim.run_worlds import load_profiles, run_one_world
from planners.contract import PlannerSetup, VehicleLimits
from planners.dmpc.milp_options import MilpOptions
from planners.dmpc.plumbing import Other
from planners.dmpc.problem import make_vehicle_model
from planners.dmpc.subproblem import solve_single
from planners.milp.container import Budget

ROOT = Path(__file__).resolve().parents[2]
# a fixed-wing-like vehicle: a speed band 0.45-0.8 m/s, so every step has minimum-speed binaries
LIM = VehicleLimits(v_max_mps=0.8, v_min_mps=0.45, f_max_mps2=0.2, f_w_mps2=0.01)
TOL = 1e-6
N = 14


def _setup() -> PlannerSetup:
    return PlannerSetup(vehicles=("p", "q"), limits={"p": LIM, "q": LIM}, T_s=1.0, horizon=N,
                        separation_L_m=0.6, goal_tolerance_m=0.3, mip_rel_gap=0.0)


def _solve(vm, x0, goal, others, opts, goal_sectors, cand=None):
    return solve_single(vm, x0, goal, 0.3, others, cand, cand is not None, _setup(), opts, 1, TOL,
                        budget=Budget(), mip_rel_gap=0.0, soften=False, goal_sectors=goal_sectors)


@settings(max_examples=25, deadline=None)
@given(heading=st.floats(0.0, 2 * np.pi), goal_off=st.floats(-1.0, 1.0), dist=st.floats(4.0, 7.0),
       cross=st.floats(0.3, 0.7), side=st.sampled_from([-1.0, 1.0]))
def test_goal_sector_plans_are_plans_of_the_whole_sub_problem(heading, goal_off, dist, cross, side):
    vm = make_vehicle_model("p", LIM, 1.0, N)
    e = np.array([np.sin(heading), np.cos(heading)])  # heading clockwise from north, (east, north)
    n = np.array([e[1], -e[0]])
    x0 = np.r_[0.0, 0.0, 0.6 * e]
    goal = dist * (np.cos(goal_off) * e + np.sin(goal_off) * n)
    # q crosses p's straight path at a fraction ``cross`` of the way, from one side, at 0.6 m/s
    meet = cross * dist * e
    t_meet = cross * dist / 0.6
    rq = np.array([meet + side * n * 0.6 * (j - t_meet) for j in range(N + 1)])
    other = Other("q", rq, N, np.full(N + 2, 0.7))
    opts = MilpOptions()
    whole, st_whole = _solve(vm, x0, goal, [other], opts, goal_sectors=False)
    restricted, st_r = _solve(vm, x0, goal, [other], opts, goal_sectors=True)
    if st_whole.infeasible:
        assert st_r.infeasible  # the restriction cannot find what the whole sub-problem has not
        return
    assert not st_r.infeasible  # (3): a feasible sub-problem stays feasible
    assert restricted.arrival >= whole.arrival  # (2)
    if st_r.extra["goal_sectors"]:
        # (1): HiGHS takes the restricted plan as a feasible MIP start of the whole MILP
        _, st_check = _solve(vm, x0, goal, [other], opts.model_copy(update={"strategy": "full"}), goal_sectors=False,
                             cand=restricted)
        assert st_check.extra["start_accepted"] is True
    else:
        assert restricted.arrival == whole.arrival  # the whole sub-problem was solved


def test_cross5_initialises_within_the_goal_sectors_and_falls_back_for_the_last_aircraft():
    """cross5 (seed 7): a1-a4 start within the goal sectors; a5's restriction has no plan and the whole
    sub-problem gives it one; one pass, no aircraft without a plan."""
    scn = sc.load(ROOT / "scenarios/cross5.yaml", ["simulation.duration_s=1"])
    step = run_one_world(scn, "linear", load_profiles(scn)).steps[0]
    assert [(s.vehicle, s.extra["goal_sectors"]) for s in step.stats] == [
        ("a1", True), ("a2", True), ("a3", True), ("a4", True), ("a5", False)]
    assert not any(s.infeasible or s.timed_out for s in step.stats)
    assert all(s.extra["init"] == "sequential" for s in step.stats)


def test_a_goal_sector_pass_that_gets_stuck_gives_the_initialisation_without_them():
    """cross5 with seed 173: the goal-sector pass leaves a4 with no plan; the initialisation then runs as
    with init_goal_sectors off, and starts from the very same plans."""
    def first_step(*overrides):
        scn = sc.load(ROOT / "scenarios/cross5.yaml", ["seed=173", "simulation.duration_s=1", *overrides])
        return run_one_world(scn, "linear", load_profiles(scn)).steps[0]

    with_sectors, without = first_step(), first_step("planner.options.init_goal_sectors=false")
    probes = [s for s in with_sectors.stats if s.extra["init"] == "sequential, goal sectors (probe pass not used)"]
    assert [s.vehicle for s in probes if s.status == "Infeasible"] == ["a4"]
    assert not any(s.infeasible for s in with_sectors.stats)
    assert set(with_sectors.plans) == set(without.plans) == {"a1", "a2", "a3", "a4", "a5"}
    for v, plan in without.plans.items():
        assert np.array_equal(with_sectors.plans[v].positions_m, plan.positions_m)
        assert np.array_equal(with_sectors.plans[v].accels_mps2, plan.accels_mps2)
