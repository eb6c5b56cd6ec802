"""The closed-form own-envelope bound that the DMPC's own-dynamics LPs start from: never later than the
earliest arrival the LPs find (it only skips LPs that would be infeasible), and tighter than the reach
boxes when the goal lies off the axes (where the skipped LPs come from)."""
from __future__ import annotations

import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from planners.contract import VehicleLimits
from planners.dmpc.anchored import own_arrival_bound
from planners.dmpc.problem import make_vehicle_model
from planners.dmpc.reach_bounds import earliest_arrival, goal_arrival_bound
from planners.milp.container import Budget

C172 = VehicleLimits(v_max_mps=56.0 * math.cos(math.pi / 8), f_max_mps2=0.78, f_w_mps2=0.05, v_min_mps=44.0)
PAPER = VehicleLimits(v_max_mps=0.8, f_max_mps2=0.2, f_w_mps2=0.02)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(brg=st.floats(0, 360), dist=st.floats(500.0, 9000.0), vel_brg=st.floats(0, 360), speed=st.floats(40.0, 54.0),
       wind=st.tuples(st.floats(-5, 5), st.floats(-5, 5)), H=st.integers(2, 31))
def test_the_bound_never_exceeds_the_earliest_lp_arrival(brg, dist, vel_brg, speed, wind, H):
    vm = make_vehicle_model("p", C172, 5.0, 30, wind=wind)
    b, vb = math.radians(brg), math.radians(vel_brg)
    goal = dist * np.array([math.sin(b), math.cos(b)])
    x0 = np.array([0.0, 0.0, speed * math.sin(vb) + wind[0], speed * math.cos(vb) + wind[1]])
    jb = goal_arrival_bound(vm, x0, goal, 300.0, H - 1)
    j_lp, _, stopped = own_arrival_bound(vm, x0, goal, 300.0, H, 1e-6, Budget(lp_iterations=50_000), j_from=1)
    assert not stopped
    if jb is None:
        assert j_lp == H  # every step before H excluded: the LPs find none either
    else:
        assert jb <= j_lp
    # the default (the bound first, then the LPs) gives the LP scan's answer
    assert own_arrival_bound(vm, x0, goal, 300.0, H, 1e-6, Budget(lp_iterations=50_000))[0] == j_lp


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(goal=st.tuples(st.floats(-4, 4), st.floats(-4, 4)), v=st.tuples(st.floats(-0.5, 0.5), st.floats(-0.5, 0.5)),
       H=st.integers(2, 21))
def test_the_bound_holds_on_the_paper_vehicles(goal, v, H):
    vm = make_vehicle_model("p", PAPER, 1.0, 20)
    x0 = np.array([0.0, 0.0, *v])
    jb = goal_arrival_bound(vm, x0, np.array(goal), 0.3, H - 1)
    j_lp = own_arrival_bound(vm, x0, np.array(goal), 0.3, H, 1e-6, Budget(), j_from=1)[0]
    assert (j_lp == H) if jb is None else (jb <= j_lp)


def test_off_the_axes_it_excludes_steps_the_reach_boxes_allow():
    """A goal at 45 degrees: per axis the reach boxes allow arriving as soon as the distance along each
    axis is covered at the axis extent of the speed polygon; along the diagonal the polygon is no faster,
    so the bound starts later, and the LPs it skips were infeasible."""
    vm = make_vehicle_model("p", C172, 5.0, 30)
    d = np.array([1.0, 1.0]) / math.sqrt(2.0)
    x0 = np.array([0.0, 0.0, *(50.0 * d)])
    goal = 6000.0 * d
    j_box = earliest_arrival(vm, x0, goal, 300.0, 30)
    jb = goal_arrival_bound(vm, x0, goal, 300.0, 30)
    j_lp = own_arrival_bound(vm, x0, goal, 300.0, 31, 1e-6, Budget(), j_from=1)[0]
    assert j_box < jb <= j_lp
