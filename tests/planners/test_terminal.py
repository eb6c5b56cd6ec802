"""The receding terminal set for routes (planners/dmpc/terminal_sets.py, planners/dmpc/routes/lanes.py, planners/dmpc/routes/route_solve.py):
the ordering condition against the continuations' flight, the sampled check it promises, the lane snap,
the closed-form progress and arrival bounds against the LPs they stand in for, and the route geometry."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from planners.contract import VehicleLimits
from planners.dmpc.problem import Build, Traj, add_vehicle, make_vehicle_model
from planners.dmpc.reach_bounds import arrival_bound, progress_bound
from planners.dmpc.routes.lanes import Lane, Route, offset_lane, on_lane
from planners.dmpc.routes.route_avoidance import FACES8, NORM1
from planners.dmpc.terminal_sets import Ray, conflict_region, exclusion_region, snap_to_lane, speed_range
from planners.milp.container import Budget, LpSession
from planners.model.linear_model import simulate

C172 = VehicleLimits(v_max_mps=56.0 * math.cos(math.pi / 8), f_max_mps2=0.78, f_w_mps2=0.05, v_min_mps=44.0)
T = 5.0


def _vm(name="p", N=30, wind=(0.0, 0.0)):
    return make_vehicle_model(name, C172, T, N, wind=wind)


def _lane(angle_deg: float, origin=(0.0, 0.0), length=50_000.0, final=True) -> Lane:
    d = np.array([math.sin(math.radians(angle_deg)), math.cos(math.radians(angle_deg))])
    return Lane(index=0, origin=np.asarray(origin, float), d=d, length_m=length, rest_m=0.0, final=final)


pair = st.fixed_dictionaries({
    "brg_p": st.floats(0, 360), "brg_q": st.floats(0, 360),
    "qx": st.floats(-20_000, 20_000), "qy": st.floats(-20_000, 20_000),
    "a_star": st.floats(-10_000, 10_000),
    "s_p": st.floats(44.5, 55.0), "s_q": st.floats(44.5, 55.0),
})


def _setup(c):
    vp, vq = _vm("p"), _vm("q")
    lane = _lane(c["brg_p"])
    d_q = np.array([math.sin(math.radians(c["brg_q"])), math.cos(math.radians(c["brg_q"]))])
    ray = Ray(0.0, np.array([c["qx"], c["qy"]]), c["s_q"] * d_q, math.inf)
    beta = 520.0
    nrm, thr = exclusion_region(beta, T, lane.d, speed_range(vp), ray.d, speed_range(vq))
    return vp, lane, ray, beta, nrm, thr


T_CAP = 40_000.0  # s: the longest flight pair simulated (a 2000 km continuation)


def _t_region(q, ray) -> float:
    """When (s) q has flown past every vertex of the conflict region (0 if there is none)."""
    return 0.0 if q.empty else float(np.max(q.vertices[:, 1])) / ray.speed


def _flights(c, lane, ray, q):
    """Relative positions D (n, 2) of the two straight flights, 0.1 s apart, until past the last time the
    conflict region can be met and at least 5000 s (at most T_CAP)."""
    t = np.arange(0.0, min(max(5000.0, _t_region(q, ray) + 200.0), T_CAP), 0.1)  # 12 m apart at 120 m/s
    return (lane.origin + lane.d * (c["a_star"] + c["s_p"] * t[:, None])) - (ray.r + ray.v * t[:, None])


@settings(max_examples=300, deadline=None)
@given(pair)
@pytest.mark.slow  # ~8-10 s: in the full suite, not the fast tier
def test_an_ordering_that_holds_keeps_the_continuations_out_of_E_for_ever(c):
    """'p first' or 'p second' at (a*, s_p): no time at which the two straight flights are inside E; and
    the characterisation is exact: far on the wrong side of both, the flights do meet inside E."""
    vp, lane, ray, beta, nrm, thr = _setup(c)
    q = conflict_region(lane, ray, nrm, thr, math.inf)
    first, second = (1.0, 1.0) if q.empty else q.margins(c["a_star"], c["s_p"])
    D = _flights(c, lane, ray, q)
    if max(first, second) >= 0.0:
        assert not np.all(D @ nrm.T < thr - 15.0, axis=1).any(), (first, second)
    if max(first, second) < -2000.0 and _t_region(q, ray) + 200.0 <= T_CAP:
        assert np.all(D @ nrm.T < thr + 1.0, axis=1).any(), (first, second)


def test_near_parallel_overtaking_meets_inside_E_late():
    """Known answer (found by hypothesis against a too short window): q 10.6 km behind p on a line 0.06
    degrees off, 2 m/s faster: both orderings fail, and the flights do meet inside E, after 5000 s."""
    c = {"brg_p": 0.0, "brg_q": 0.0625, "qx": 0.0, "qy": -10581.0, "a_star": 0.0, "s_p": 49.0, "s_q": 51.0}
    vp, lane, ray, beta, nrm, thr = _setup(c)
    q = conflict_region(lane, ray, nrm, thr, math.inf)
    assert max(q.margins(c["a_star"], c["s_p"])) < -2000.0
    inside = np.all(_flights(c, lane, ray, q) @ nrm.T < thr + 1.0, axis=1)
    assert inside.any() and 4900.0 < 0.1 * np.argmax(inside) < 5400.0


@settings(max_examples=200, deadline=None)
@given(pair, st.floats(0.0, 1.0))
def test_outside_E_every_later_step_has_one_face_at_both_ends(c, phase):
    """The promise the region E makes to the sampled avoidance that will check the continuations' steps."""
    vp, lane, ray, beta, nrm, thr = _setup(c)
    q = conflict_region(lane, ray, nrm, thr, math.inf)
    if not q.empty and max(q.margins(c["a_star"], c["s_p"])) < 0.0:
        return
    t = T * (phase + np.arange(0, 600))
    D = (lane.origin + lane.d * (c["a_star"] + c["s_p"] * t[:, None])) - (ray.r + ray.v * t[:, None])
    held = D @ FACES8.T >= beta * NORM1 - 1e-6
    assert np.all(np.any(held[:-1] & held[1:], axis=1))


def test_conflict_region_of_a_crossing_is_the_box_around_the_crossing_point():
    """Known answer: perpendicular lanes through the origin, equal speeds, no expansion sideways."""
    lane = _lane(90.0, origin=(-10_000.0, 0.0))  # east, crosses the origin at a = 10 km
    ray = Ray(0.0, np.array([0.0, -10_000.0]), np.array([0.0, 50.0]), math.inf)  # north, there at nu = 10 km
    nrm, thr = FACES8, 500.0 * NORM1  # E = the octagon of the eight faces at 500 m, no expansion
    q = conflict_region(lane, ray, nrm, thr, math.inf)
    assert not q.empty
    a, nu = q.vertices[:, 0], q.vertices[:, 1]
    assert np.isclose(a.min(), 9500.0) and np.isclose(a.max(), 10500.0)
    assert np.isclose(nu.min(), 9500.0) and np.isclose(nu.max(), 10500.0)
    # at equal speeds p goes first iff it is at least the box's width (1000 m) nearer the crossing than q,
    # second iff at least as far behind, neither in between
    assert q.margins(1001.0, 50.0)[0] >= 0.0 and q.margins(999.0, 50.0)[0] < 0.0
    assert q.margins(-1001.0, 50.0)[1] >= 0.0 and q.margins(-999.0, 50.0)[1] < 0.0
    assert max(q.margins(0.0, 50.0)) < 0.0
    # faster than q, p may be nearer by less: at 60 m/s it is at the crossing's far edge (10.5 km) when q
    # reaches its near edge (9.5 km, after 190 s): a* + 60 * 190 >= 10500
    assert q.margins(10500.0 - 60.0 * 190.0 + 1.0, 60.0)[0] >= 0.0
    assert q.margins(10500.0 - 60.0 * 190.0 - 1.0, 60.0)[0] < 0.0


def test_a_vehicle_leaving_at_its_goal_clears_the_region_beyond():
    lane = _lane(90.0, origin=(-10_000.0, 0.0))
    far = Ray(0.0, np.array([0.0, -10_000.0]), np.array([0.0, 50.0]), math.inf)
    gone = Ray(0.0, np.array([0.0, -10_000.0]), np.array([0.0, 50.0]), 5000.0)  # leaves 5 km before the crossing
    nrm, thr = FACES8, 500.0 * NORM1
    assert not conflict_region(lane, far, nrm, thr, math.inf).empty
    assert conflict_region(lane, gone, nrm, thr, math.inf).empty
    assert conflict_region(lane, far, nrm, thr, 5000.0).empty  # p leaves before it gets there


def test_parallel_lanes_in_trail_are_ordered_by_speed():
    """Same line, same direction, q 3 km ahead: p behind holds only while p is not faster (a recession ray)."""
    lane = _lane(0.0)
    ray = Ray(0.0, np.array([0.0, 3000.0]), np.array([0.0, 50.0]), math.inf)
    q = conflict_region(lane, ray, FACES8, 500.0 * NORM1, math.inf)
    assert len(q.rays) >= 1
    assert q.margins(0.0, 49.0)[1] >= 0.0
    assert q.margins(0.0, 51.0)[1] < 0.0


def test_snap_puts_the_terminal_state_on_the_lane_exactly():
    vm = _vm()
    lane = _lane(30.0)
    rng = np.random.default_rng(3)
    x0 = np.array([5.0, 2.0, 25.0, 43.0])
    us = rng.uniform(-0.3, 0.3, (vm.N, 2))
    tr = Traj(simulate(x0, us, T), us)
    sn = snap_to_lane(vm, tr, lane)
    assert abs(lane.cross(sn.xs[-1, :2])) < 1e-6 and abs(lane.n @ sn.xs[-1, 2:]) < 1e-9
    assert np.allclose(sn.us[:-2], us[:-2])  # only the last two inputs change


def _lp_max_along(vm, x0, lane: Lane, H: int) -> float | None:
    """The LP optimum the progress bound stands in for: dynamics, speed and force polygons, the terminal
    on the lane (minimum speed relaxed, as any LP relaxation does)."""
    bd = Build(tol=1e-6)
    vv = add_vehicle(bd, vm, x0, np.zeros(2), 300.0, H, jmax=0, input_weight=0.0, open_terminal=True)
    m = bd.milp
    for c in range(m.n_cols):
        m.cost[c] = 0.0
    rx, rv = vv.xcols[H, :2], vv.xcols[H, 2:]
    nO = float(lane.n @ lane.origin)
    m.add_row(rx, lane.n, lo=nO, hi=nO)
    m.add_row(rv, lane.n, lo=0.0, hi=0.0)
    m.cost[int(rx[0])] = -lane.d[0]
    m.cost[int(rx[1])] = -lane.d[1]
    lp = LpSession(m, Budget(lp_iterations=50_000))
    x, _ = lp.solve({}, {})
    return None if x is None else float(lane.d @ x[rx] - lane.d @ lane.origin)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.floats(0, 360), st.floats(0, 360), st.floats(44.0, 55.0), st.floats(-400, 400))
def test_progress_bound_is_never_below_the_lp_and_close_to_it(brg_lane, brg_v, speed, cross):
    vm = _vm(N=20)
    lane = _lane(brg_lane)
    v = speed * np.array([math.sin(math.radians(brg_v)), math.cos(math.radians(brg_v))])
    x0 = np.concatenate([lane.origin - cross * lane.n, v])
    lp = _lp_max_along(vm, x0, lane, vm.N)
    ub = progress_bound(vm, x0, lane, vm.N)
    if lp is not None:
        assert ub >= lp - 1e-4
        if abs(((brg_v - brg_lane + 180) % 360) - 180) < 20:
            assert ub - lp < 0.02 * vm.N * vm.T_s * C172.v_max_mps  # along the lane already: tight to 2 %


@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.floats(0, 360), st.floats(2000.0, 9000.0), st.floats(-200, 200))
def test_arrival_bound_is_never_later_than_the_earliest_lp_arrival(brg, dist, cross):
    from planners.dmpc.anchored import own_arrival_bound

    vm = _vm(N=30)
    lane = _lane(brg)
    goal = lane.origin + dist * lane.d
    x0 = np.concatenate([lane.origin - cross * lane.n, 51.0 * lane.d])
    jb = arrival_bound(vm, x0, goal, 300.0, lane, vm.N)
    # j_from=1: the LP scan from the first step, not started at the closed-form bound under test
    got = own_arrival_bound(vm, x0, goal, 300.0, vm.N + 1, 1e-6, Budget(lp_iterations=50_000), j_from=1)
    j_lp = int(got[0])
    if j_lp <= vm.N:
        assert jb is not None and jb <= j_lp


def test_route_lanes_offsets_and_cost_to_go():
    r = Route.through(np.zeros(2), np.array([[0.0, 10_000.0], [10_000.0, 10_000.0]]))
    assert [l.final for l in r.lanes] == [False, True]
    assert np.isclose(r.length_m, 20_000.0)
    first = r.lanes[0]
    assert np.isclose(first.remaining_m(2000.0), 18_000.0)
    assert np.isclose(first.remaining_m(12_000.0), 12_000.0)  # past the leg's end costs as much as short of it
    opts = r.options(0, 400.0, 2)
    assert [(l.index, l.offset) for l in opts] == [(0, 0), (0, 1), (0, 2), (0, -1), (0, -2), (1, 0)]
    right = offset_lane(first, 1, 400.0)
    assert np.isclose(first.cross(right.origin), -400.0)  # to the right of a northbound leg: east
    assert on_lane(right, np.array([400.0, 5000.0]), np.array([0.0, 50.0]), 1e-9)
    with pytest.raises(ValueError, match="goal is at the start"):
        Route.through(np.zeros(2), np.zeros((1, 2)))


@pytest.mark.parametrize("n", [4, 8, 12])
def test_unit_polygon_vertices_in_closed_form(n):
    from planners.dmpc.reach_bounds import unit_vertices
    from planners.model.linear_model import polygon, polygon_vertices

    assert np.allclose(unit_vertices(n), polygon_vertices(polygon(n), 1.0))


def test_an_ordering_with_one_side_left_caps_the_progress():
    """Known answer: p east toward a crossing q (north, 50 m/s) reaches 10 km before p does; p cannot go
    first from where it can be (a* <= -2 km, at most 55 m/s), so it goes second: at 44 m/s it must not be
    past the box's near edge (9.5 km) before q has left its far edge (nu = 10.5 km, after 210 s):
    a* <= 9500 - 210 * 44 = 260 m."""
    from planners.dmpc.routes.route_solve import ordering_caps
    from planners.dmpc.routes.route_subproblem import Schedule

    lane = _lane(90.0, origin=(-10_000.0, 0.0))
    ray = Ray(0.0, np.array([0.0, -10_000.0]), np.array([0.0, 50.0]), math.inf)
    q = conflict_region(lane, ray, FACES8, 500.0 * NORM1, math.inf)
    sc = [Schedule(0, "q", q, (None, None))]
    assert np.isclose(ordering_caps((lane,), sc, [-2000.0], 44.0, 55.0, 1e-6)[0], 260.0)
    assert ordering_caps((lane,), sc, [1000.0], 44.0, 55.0, 1e-6)[0] == np.inf  # first possible from 50 m: no cap
