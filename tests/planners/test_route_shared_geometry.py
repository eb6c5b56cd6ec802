"""What a route sub-problem computes once and shares: orderings' memo and its one conflict_regions call
per lane (planners/dmpc/routes/route_subproblem.py), the progress bounds of parallel lanes (planners/dmpc/reach_bounds.py),
the vertex bookkeeping of planners/dmpc/terminal_sets.py and the pair margins of planners/dmpc/plumbing.py. Each shared
result must be exactly what the computation for one lane, one other vehicle or one step on its own gives,
so the plans do not change with the sharing."""
from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from planners.contract import PlannerSetup, VehicleLimits
from planners.dmpc.plumbing import Other, pair_bounds, pair_separation
from planners.dmpc.problem import make_vehicle_model
from planners.dmpc.reach_bounds import progress_bounds
from planners.dmpc.routes.lanes import Lane, offset_lane
from planners.dmpc.routes.route_avoidance import FACES8
from planners.dmpc.routes.route_subproblem import RouteOther, Schedule, orderings
from planners.dmpc.terminal_sets import (
    Ray,
    _first_of_each,
    conflict_region,
    conflict_regions,
    exclusion_region,
    lane_end,
    speed_range,
)

C172 = VehicleLimits(v_max_mps=56.0 * math.cos(math.pi / 8), f_max_mps2=0.78, f_w_mps2=0.05, v_min_mps=44.0)
T = 5.0


def _unit(brg_deg: float) -> np.ndarray:
    return np.array([math.sin(math.radians(brg_deg)), math.cos(math.radians(brg_deg))])


def _lanes(brg: float, brg_next: float, offset_m: float) -> tuple[Lane, ...]:
    """A leg, its four offset lanes (as planners/dmpc/routes/lanes.py:Route.options makes them) and a next leg."""
    leg = Lane(index=0, origin=np.array([-30_000.0, 0.0]), d=_unit(brg), length_m=60_000.0, rest_m=40_000.0,
               final=False)
    nxt = Lane(index=1, origin=leg.end, d=_unit(brg_next), length_m=40_000.0, rest_m=0.0, final=True)
    return (leg, *(offset_lane(leg, k, offset_m) for k in (1, 2, -1, -2)), nxt)


@settings(max_examples=40, deadline=None)
@given(st.floats(0, 360), st.floats(0, 360), st.floats(300.0, 3000.0), st.floats(-2000, 2000),
       st.floats(-2000, 2000), st.floats(40.0, 56.0), st.floats(0, 360))
def test_progress_bounds_of_parallel_lanes_are_each_lanes_own(brg, brg_next, offset_m, x, y, speed, brg_v):
    vm = make_vehicle_model("p", C172, T, 20)
    lanes = _lanes(brg, brg_next, offset_m)
    x0 = np.concatenate([[x, y], speed * _unit(brg_v)])
    together = progress_bounds(vm, x0, lanes, vm.N)
    alone = [progress_bounds(vm, x0, (lane,), vm.N)[0] for lane in lanes]
    assert together == alone
    # and they differ between the offsets (an along/cross mix-up between lanes would make them equal)
    assert len(set(together[:5])) > 1


@settings(max_examples=30, deadline=None)
@given(st.floats(0, 360), st.floats(0, 360), st.lists(
    st.tuples(st.floats(5_000, 55_000), st.floats(3_000, 15_000), st.sampled_from([-1.0, 1.0]),
              st.floats(30.0, 90.0), st.floats(44.5, 55.0), st.sampled_from([math.inf, 5_000.0, 60_000.0])),
    min_size=2, max_size=4))
def test_orderings_with_a_shared_memo_are_those_of_each_lane_alone(brg, brg_next, others_spec):
    names = ["p"] + [f"q{i}" for i in range(len(others_spec))]
    vms = {n: make_vehicle_model(n, C172, T, 20) for n in names}
    setup = PlannerSetup(vehicles=tuple(names), limits={n: C172 for n in names}, T_s=T, horizon=20,
                         separation_L_m=500.0, goal_tolerance_m=200.0)
    lanes = _lanes(brg, brg_next, 1500.0)
    leg = lanes[0]
    others = []
    for k, (n, (u, w, side, cross_deg, s, leave)) in enumerate(zip(names[1:], others_spec)):
        # u along the leg, w off it on one side, flying across it at cross_deg: its continuation meets the leg's
        # (the first two for ever: they never leave)
        leave = math.inf if k < 2 else leave
        pos = leg.origin + u * leg.d + side * w * leg.n
        d = math.cos(math.radians(cross_deg)) * leg.d - side * math.sin(math.radians(cross_deg)) * leg.n
        others.append(RouteOther(other=Other(name=n, rq=np.zeros((21, 2)), T_q=20, Lb=np.full(21, 500.0)),
                                 ray=Ray(0.0, pos, s * d, leave), vm=vms[n]))
    a_start = [-5_000.0 + 1000.0 * i for i in range(len(lanes))]
    memo: dict = {}
    shared = [orderings(vms["p"], lanes[i:i + 1], others, setup, 150.0, 100.0, a_start[i:i + 1], memo)
              for i in range(len(lanes))]
    # each lane against each other on its own, from the region's definition (planners/dmpc/terminal_sets.py)
    vp = vms["p"]
    alone = []
    for lane, a0 in zip(lanes, a_start):
        row = []
        for o in others:
            ray = o.ray.moved_to(100.0)
            beta = pair_separation(setup, vp, o.vm) + vp.margins.a[-1] + o.vm.margins.a[-1]
            nrm, thr = exclusion_region(beta, T, lane.d, speed_range(vp), ray.d, speed_range(o.vm))
            q = conflict_region(lane, ray, nrm, thr, lane_end(vp, lane, 150.0), a0)
            if not q.empty:
                row.append(Schedule(lane=0, name=o.other.name, conflict=q, cols=(None, None)))
        alone.append(row)
    assert len({s.name for lane in alone[:5] for s in lane}) >= 2  # (the others' continuations do cross the leg)
    assert [[s.name for s in lane] for lane in shared] == [[s.name for s in lane] for lane in alone]
    for got, ref in zip(shared, alone):
        for a, b in zip(got, ref):
            assert a.conflict.vertices.tobytes() == b.conflict.vertices.tobytes()
            assert a.conflict.rays.tobytes() == b.conflict.rays.tobytes()
    assert len(memo) <= 2 * len(others)  # one entry per lane direction and other vehicle


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.integers(-3, 3), st.integers(-3, 3)), min_size=1, max_size=14))
def test_first_of_each_is_numpys_unique_in_first_occurrence_order(rows):
    keys = np.array(rows, float)
    ref = np.sort(np.unique(keys, axis=0, return_index=True)[1]).tolist()
    assert _first_of_each(keys) == ref


def test_conflict_regions_of_no_rays_is_empty():
    lane = _lanes(0.0, 90.0, 1000.0)[0]
    assert conflict_regions(lane, [], FACES8, [], 10_000.0, 0.0) == []


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 6), st.integers(1, 45), st.floats(0.01, 0.15))
def test_pair_bounds_are_l_prime_plus_both_margins_step_by_step(age, n, f_w):
    limits = VehicleLimits(v_max_mps=0.8, f_max_mps2=0.2, f_w_mps2=f_w * 0.2)
    vp = make_vehicle_model("p", limits, 1.0, 24)
    vq = make_vehicle_model("q", VehicleLimits(v_max_mps=0.8, f_max_mps2=0.3, f_w_mps2=0.02), 1.0, 12)
    setup = PlannerSetup(vehicles=("p", "q"), limits={"p": limits, "q": limits}, T_s=1.0, horizon=24,
                         separation_L_m=0.6, goal_tolerance_m=0.3)
    Lp = pair_separation(setup, vp, vq)
    ref = [Lp + vp.margins.a_at(j) + vq.margins.a_at(j + age) for j in range(n + 1)]
    assert pair_bounds(setup, vp, vq, age, n).tolist() == ref
