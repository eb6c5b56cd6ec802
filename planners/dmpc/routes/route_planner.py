"""DMPC along routes beyond the horizon's reach: Algorithm 1 of planners/dmpc/decentralized.py with the receding
terminal set of planners/dmpc/terminal_sets.py.

A fixed-wing vehicle whose goal the horizon cannot reach, or whose route has legs still to fly, plans over
the full horizon to a lane of its route (the current leg, a lane offset from it to either side, or the
next leg), with a cost-to-go along the rest of the route (planners/dmpc/routes/route_subproblem.py); once the goal box
is within reach the same sub-problem may arrive, and from the first arriving plan on it is solved with a
shrinking horizon as in planners/dmpc/subproblem.py. Plans that end on a lane have ``arrival_step = None``: past
their end they continue at constant velocity (planners/contract.py:Plan.reference), and every other vehicle
keeps clear of that continuation, on the grid up to its own horizon and by the ordering condition of
planners/dmpc/terminal_sets.py for ever after. Every vehicle of such a run, its goal in reach or not, is solved
here, so that all of them use the same eight-face avoidance (planners/dmpc/routes/route_avoidance.py).

The initial solution is sequential, in rounds (:func:`route_step`); the rest is Algorithm 1 unchanged:
candidates (shifted, deadbeat-corrected, extended by the continuation), newest plans of the vehicles
before, last step's of those after.

The DMPC planner hands a step here (planners/dmpc/decentralized.py) from the first step at which some vehicle needs
it; runs whose goals are all within reach never come here, so their plans are unchanged.
"""
from __future__ import annotations

import time

import numpy as np

from planners.contract import Plan, PlannerInput, PlannerOutput
from planners.dmpc.candidate import candidate_from
from planners.dmpc.plumbing import (
    Other,
    check_reachable,
    init_budget,
    intake,
    online_budget,
    pair_bounds,
    pair_separation,
    plan_age,
    plan_grid,
    plan_remaining,
    plan_to_traj,
    plan_tolerance,
    traj_to_plan,
)
from planners.dmpc.problem import Traj, VehicleModel
from planners.dmpc.routes.joint_start import JOINT_MAX, joint_start
from planners.dmpc.routes.lanes import Route
from planners.dmpc.routes.route_solve import solve_route
from planners.dmpc.routes.route_subproblem import Choice, RouteOther, lane_of
from planners.dmpc.start_diagnosis import start_info
from planners.dmpc.terminal_sets import ray_of, reciprocal_width
from planners.milp.backoff import MilpBackoff
from planners.model.linear_model import simulate

# Weight of sum |u| (relative to one step) in route sub-problems when options.input_weight is 0: keeps a
# vehicle that the ordering holds back from flying wiggles its cost-to-go does not see.
ROUTE_INPUT_WEIGHT = 0.1
# Absolute MILP gap (planner steps) of route sub-problems when options.mip_abs_gap is not set.
ROUTE_ABS_GAP = 0.25
# Lanes offset from the current leg on each side (planners/dmpc/routes/lanes.py:offset_lane): how many, and how far
# out the last one is relative to the reach of reciprocal traffic's ordering region across the line.
N_OFFSETS = 2
OFFSET_MARGIN = 1.1
# Rounds of the initial solution (see route_step) before the run goes on with what it has.
INIT_ROUNDS = 3


class RouteState:
    """Per vehicle: its route, the leg it is on, the goal the route was made for, whether it is flown as a
    route (from a plan made when its goal was beyond reach until it arrives)."""

    def __init__(self, max_steps: int = 0) -> None:
        self.routes: dict[str, Route] = {}
        self.leg: dict[str, int] = {}
        self.goal: dict[str, np.ndarray] = {}
        self.on_route: set[str] = set()  # solved as route sub-problems until they arrive
        self.offset: dict[str, float] = {}  # distance between its offset lanes (m), see offset_step
        self.backoff = MilpBackoff(max_steps)  # when each vehicle's MILP runs again (planners/milp/backoff.py)
        # every fixed-wing vehicle flown on its route, so that ending on its final leg (not yet arrived) is
        # always allowed: set when the initial solution finds no plan otherwise (see route_step)
        self.hold_all = False


def beyond_reach(vm: VehicleModel, x: np.ndarray, goal: np.ndarray, G_tol: float) -> bool:
    """The goal is farther than the horizon reaches at the speed bound (planners/dmpc/plumbing.py:check_reachable)."""
    reach = vm.v_radius_mps * vm.N * vm.T_s + np.sqrt(2.0) * G_tol
    return float(np.linalg.norm(np.asarray(goal, float) - x[:2])) > reach


def flies_routes(vm: VehicleModel) -> bool:
    """Routes beyond the horizon's reach are for vehicles with a minimum speed (fixed-wing): the lane
    continuation is their invariant terminal set. A vehicle that can stop has a simpler one (at rest),
    which is not built here: its goal must be within reach, as before (planners/dmpc/plumbing.py:check_reachable)."""
    return vm.limits.v_min_mps > 0.0


def wants_routes(planner, inp: PlannerInput) -> bool:
    """Whether this step needs the route formulation: some active fixed-wing vehicle has a route of
    several legs or a goal beyond the horizon's reach (checked at the first step and at goal changes)."""
    if getattr(planner, "_route", None) is not None:
        return True
    first = not planner._plans
    G = planner.setup.goal_tolerance_m
    for v in inp.active:
        if v not in inp.states or v not in inp.goals or v in planner._arrived:
            continue
        goal = np.asarray(inp.goals[v], float)
        known = planner._goals.get(v)
        if not first and known is not None and np.allclose(known, goal):
            continue
        if not flies_routes(planner.models[v]):
            continue
        x = inp.states[v].as_vector()
        wps = inp.routes.get(v) if first else None
        if wps is not None and np.asarray(wps).reshape(-1, 2).shape[0] >= 2:
            return True
        if beyond_reach(planner.models[v], x, goal, G):
            return True
    return False


def _can_hold(planner, active: list) -> bool:
    """Whether putting every fixed-wing vehicle on its route changes any sub-problem: some active one is
    not on its route yet."""
    rs = planner._route
    return any(flies_routes(planner.models[v]) and v not in rs.on_route for v in active)


def _joint_then_rounds(planner, rs: RouteState, inp: PlannerInput, active: list, x: dict, goals: dict, budget,
                       gap: float, w_in: float, new: dict, stats: list) -> tuple[dict, list, int]:
    """The joint start (planners/dmpc/routes/joint_start.py) after the rounds failed: its plans when every
    one passes its own sub-problem's checks, else rounds seeded with them; (plans, stats, rounds flown).
    ``new``, ``stats``: the failed rounds' last, returned when nothing better is found."""
    setup = planner.setup

    def lanes_of(p):
        if p not in rs.offset:
            rs.offset[p] = offset_step(setup, planner.models[p])
        route = rs.routes[p]
        return route.options(rs.leg[p], rs.offset[p], N_OFFSETS), route.lanes[rs.leg[p]], p in rs.on_route

    def others_of(p, plans):
        return _others(planner, p, inp.t_s, plans, {}, active, goals)

    legs = dict(rs.leg)
    stuck = [st.vehicle for st in stats if st.infeasible]
    # the stuck vehicles jointly against the others' plans of the last round first (a small MILP), then
    # the whole team
    clusters = [stuck] + ([list(active)] if len(stuck) < len(active) else [])
    plans = None
    for cl in clusters:
        rs.leg.update(legs)
        fixed = {q: new[q] for q in active if q not in cl}
        got = joint_start(planner, rs, inp, active, cl, fixed, x, goals, lanes_of, others_of, budget, w_in)
        if got is None:
            continue
        plans, jstats, valid = got
        if valid:
            for q, pl in fixed.items():  # the legs their plans end on, as a round sets them
                lanes, _, on = lanes_of(q)
                i = lane_of(lanes, plan_to_traj(pl), planner.tol) if (on and pl.arrival_step is None) else None
                if i is not None:
                    rs.leg[q] = lanes[i].index
            by = {st.vehicle: st for st in stats}
            return {q: (plans.get(q) or new[q]) for q in active}, [
                next((j for j in jstats if j.vehicle == q), by.get(q)) for q in active], 0
        plans = {**fixed, **plans}
    if plans is None:
        return new, stats, 0
    rs.leg.update(legs)
    heard, n = plans, 0
    for _ in range(INIT_ROUNDS):
        new, stats = _round(planner, rs, inp, active, x, goals, heard, True, budget, gap, w_in)
        n += 1
        if not any(st.infeasible for st in stats):
            break
        heard = new
    return new, stats, n


def start_on_routes(planner, inp: PlannerInput) -> PlannerOutput:
    """The first step in the route formulation with every fixed-wing vehicle on its route (its final leg
    the safe terminal set): the start of a run whose goals are all within reach when the initialisation
    that must arrive inside the horizon (planners/dmpc/initialisation.py) found no feasible plan."""
    planner._route = RouteState(planner.opts.milp_backoff)
    planner._route.hold_all = True
    return route_step(planner, inp)


def offset_step(setup, vm: VehicleModel) -> float:
    """Distance (m) between the offset lanes of a vehicle: the last one is OFFSET_MARGIN times as far out
    as the ordering region of reciprocal traffic reaches across the line (planners/dmpc/terminal_sets.py:
    reciprocal_width, against a vehicle like itself, at the worst heading), so one aircraft keeping right
    passes on its own."""
    beta = pair_separation(setup, vm, vm) + 2.0 * float(vm.margins.a[-1])
    return OFFSET_MARGIN * reciprocal_width(vm, beta) / N_OFFSETS


def _route_for(x: np.ndarray, goal: np.ndarray, waypoints) -> Route:
    wps = np.asarray(waypoints if waypoints is not None else goal, float).reshape(-1, 2)
    if not np.allclose(wps[-1], goal):
        wps = goal.reshape(1, 2)  # the goal moved: fly direct to it
    return Route.through(x[:2], wps)


def _continued(vm: VehicleModel, prev: Plan, t_s: float, x: np.ndarray) -> Traj | None:
    """The candidate of a plan that ends on a lane: shifted by its age, corrected (deadbeat), and extended
    by its continuation (zero input) back to the full horizon."""
    shift = plan_age(prev, t_s, vm.T_s)
    pt = plan_to_traj(prev)
    if not 0 <= shift < pt.arrival:
        return None
    c = candidate_from(vm, pt.xs, pt.us, shift, x)
    if c is None:
        return None
    us = np.vstack([c.us, np.zeros((shift, 2))])
    return Traj(xs=simulate(np.asarray(x, float), us, vm.T_s), us=us)


def _shifted(vm: VehicleModel, prev: Plan, t_s: float, x: np.ndarray) -> Traj | None:
    """The candidate of a plan that arrives: shifted by its age and corrected (planners/dmpc/candidate.py)."""
    shift = plan_age(prev, t_s, vm.T_s)
    pt = plan_to_traj(prev)
    return candidate_from(vm, pt.xs, pt.us, shift, x) if 0 <= shift <= pt.arrival else None


def _grid(plan: Plan, t_s: float, T: float, n: int) -> np.ndarray:
    """Positions (n+1, 2) of a plan at t_s + j T (planners/dmpc/plumbing.py:plan_grid), its continuation past its
    end extrapolated in one go (a continuing plan is sampled far past its end every step)."""
    age = (t_s - plan.t0_s) / T
    k = int(round(age))
    if abs(age - k) > 1e-9 or k < 0 or abs(plan.dt_s - T) > 1e-12 or k > plan.n_steps:
        return plan_grid(plan, t_s, T, n)
    avail = plan.positions_m[k:k + n + 1]
    extra = n + 1 - avail.shape[0]
    if extra <= 0:
        return avail.copy()
    steps = T * np.arange(1, extra + 1)[:, None]
    return np.vstack([avail, plan.positions_m[-1] + steps * plan.velocities_mps[-1]])


def _others(planner, p: str, t: float, new: dict, heard: dict, active: list, goals: dict) -> list[RouteOther]:
    setup = planner.setup
    T = setup.T_s
    vp = planner.models[p]
    n = setup.horizon + 1
    out = []
    for q in active:
        if q == p:
            continue
        plan = new.get(q) or heard.get(q)
        if plan is None:
            continue
        vq = planner.models[q]
        age = max(plan_age(plan, t, T), 0)
        ray = None
        if plan.arrival_step is None:
            T_q = n  # it continues past its plan: every interval of p's horizon meets it
            x_end = np.concatenate([plan.positions_m[-1], plan.velocities_mps[-1]])
            ray = ray_of(vq, plan.t_end_s, x_end, goals.get(q, planner._goals.get(q)), setup.goal_tolerance_m,
                         planner.tol)
        else:
            T_q = max(plan_remaining(plan, t, T), 1)
        rq = _grid(plan, t, T, T_q)
        Lb = pair_bounds(setup, vp, vq, age, n)
        out.append(RouteOther(other=Other(name=q, rq=rq, T_q=T_q, Lb=Lb), ray=ray, vm=vq))
    return out


def _round(planner, rs: RouteState, inp: PlannerInput, active: list, x: dict, goals: dict, heard: dict, first: bool,
           budget, gap: float, w_in: float) -> tuple[dict[str, Plan], list]:
    """Every active vehicle's sub-problem once, in order, against the newest plans (``heard`` for those
    not solved yet in this round)."""
    setup, opts = planner.setup, planner.opts
    T = setup.T_s
    G_tol = setup.goal_tolerance_m
    G_plan = plan_tolerance(setup, opts)
    new: dict[str, Plan] = {}
    stats = []
    for p in active:
        vm = planner.models[p]
        ro = _others(planner, p, inp.t_s, new, heard, active, goals)
        prev = planner._plans.get(p)
        scratch = p in planner._replan or prev is None
        if scratch:
            rs.backoff.forget(p)
        route = rs.routes[p]
        if p not in rs.offset:
            rs.offset[p] = offset_step(setup, vm)
        lanes = route.options(rs.leg[p], rs.offset[p], N_OFFSETS)
        if scratch and flies_routes(vm) and (rs.hold_all or len(route.lanes) - rs.leg[p] > 1 or
                                            beyond_reach(vm, x[p], goals[p], G_tol)):
            rs.on_route.add(p)
        elif scratch and prev is None and beyond_reach(vm, x[p], goals[p], G_tol):
            check_reachable(vm, x[p], goals[p], G_tol)  # (raises: a vehicle that can stop, out of reach)
        on_route = p in rs.on_route
        tr, st, lane = None, None, None
        cand, choice = None, None
        if not scratch and prev.arrival_step is None:
            cand = _continued(vm, prev, inp.t_s, x[p])
            i = lane_of(lanes, cand, planner.tol) if cand is not None else None
            choice = Choice(i) if i is not None else None
        elif not scratch:
            cand, choice = _shifted(vm, prev, inp.t_s, x[p]), Choice(None)
        if choice is None or cand is None:
            cand, choice = None, None
        # a vehicle whose goal is in reach is solved here too (arrival only): every sub-problem of a run
        # with routes uses the same eight-face avoidance (planners/dmpc/routes/route_avoidance.py)
        tr, choice, st = solve_route(vm, x[p], goals[p], G_plan, G_tol, lanes if on_route else (), ro, cand, choice,
                                     setup, opts, inp.step, planner.tol, inp.t_s, budget, gap, w_in,
                                     route.lanes[rs.leg[p]], rs.backoff)
        lane = None if choice.arrives else lanes[choice.lane].index
        continuing = lane is not None
        if scratch:
            st.extra["replan_from_scratch"] = not first
            if st.infeasible and prev is not None and p in planner._replan:
                # keep flying the old plan's candidate while the new goal has no plan yet
                old = _continued(vm, prev, inp.t_s, x[p]) if prev.arrival_step is None else _shifted(
                    vm, prev, inp.t_s, x[p])
                if old is not None:
                    tr, lane, continuing, st.fallback = old, None, prev.arrival_step is None, True
                    st.infeasible = False
            if not st.infeasible:
                planner._replan.discard(p)
        plan = traj_to_plan(p, tr, inp.t_s, T)
        if continuing:
            plan.arrival_step = None  # it ends on a lane and continues (planners/dmpc/terminal_sets.py)
        if lane is not None:
            rs.leg[p] = lane
        new[p] = plan
        stats.append(st)
    return new, stats


def route_step(planner, inp: PlannerInput) -> PlannerOutput:
    """One DMPC step with routes (see the module doc); ``planner`` is a planners.dmpc.decentralized.DMPCPlanner."""
    t0 = time.perf_counter()
    setup, opts = planner.setup, planner.opts
    if setup.horizon < 3:
        raise ValueError("routes beyond the horizon's reach need planner.horizon >= 3 (the candidate's "
                         "deadbeat correction takes two steps)")
    if planner._route is None:
        planner._route = RouteState(planner.opts.milp_backoff)
    rs: RouteState = planner._route
    G_tol = setup.goal_tolerance_m
    got = intake("dmpc", inp, planner.order, planner._arrived, planner._goals, planner.models, G_tol, planner.tol)
    active, x, goals, arrived, changed, info = got.active, got.x, got.goals, got.arrived, got.changed, got.info
    info.pop("goal_unreachable", None)  # a goal beyond reach is flown along its route here
    planner._replan.update(changed)
    for v in active:
        planner._goals[v] = goals[v].copy()
        if v not in rs.routes or not np.allclose(rs.goal[v], goals[v]):
            rs.routes[v] = _route_for(x[v], goals[v], inp.routes.get(v) if v not in rs.routes else None)
            rs.leg[v], rs.goal[v] = 0, goals[v].copy()
    first = not planner._plans
    if first and opts.initial_plans is not None:
        from planners.dmpc.initialisation import initial_solution

        plans, stats, method = initial_solution(planner, inp, active, x, goals)
        planner.init_method = method
        planner._plans = dict(plans)
        info.update(init=method, step_time_s=time.perf_counter() - t0)
        return PlannerOutput(plans=dict(plans), stats=stats, arrived=arrived, info=info)
    budget = init_budget(setup, opts) if first else online_budget(setup, opts)
    # absolute MILP gap in steps: the route objective carries the rest of the route, a relative gap would
    # leave whole steps of delay unexamined
    gap = opts.mip_abs_gap if opts.mip_abs_gap is not None else ROUTE_ABS_GAP
    if first:
        # the initial solution needs to be feasible, not optimal (every later step re-optimises it): the
        # initialising gap, init_mip_rel_gap of a horizon, in steps. A 20-km crossing's initial MILP ran
        # out of its node budget proving a 0.25-step gap; with 6 steps it stops, with the same plans flown.
        gap = max(gap, opts.init_mip_rel_gap * setup.horizon)
    w_in = opts.input_weight if opts.input_weight > 0 else ROUTE_INPUT_WEIGHT
    heard = {} if first else planner._heard(inp)
    # The initial solution: every vehicle in order against the plans of those before it (sequential). When
    # one finds no plan, the earlier ones could not see it: another round, everyone against everyone's
    # newest plans (all made at this time, so the pair margins are the centralized ones both ways), until a
    # round in which every vehicle has a plan, which is then feasible for every pair.
    # A vehicle whose goal is within reach is solved arrival-only, so it must arrive inside the horizon:
    # at the edge of its reach that leaves it no room to give way. When the rounds leave some vehicle with
    # no plan, the rounds again with every fixed-wing vehicle on its route, whose final leg is its safe
    # terminal set (planners/dmpc/terminal_sets.py): arriving later is allowed.
    n_rounds, legs = 0, dict(rs.leg)
    for hold in ((False, True) if first else (False,)):
        if hold:
            if rs.hold_all or not _can_hold(planner, active):
                break
            rs.hold_all, heard = True, {}
            rs.leg.update(legs)
        for _ in range(INIT_ROUNDS if first else 1):
            new, stats = _round(planner, rs, inp, active, x, goals, heard, first, budget, gap, w_in)
            n_rounds += 1
            if not any(st.infeasible for st in stats):
                break
            heard = new
        if not any(st.infeasible for st in stats):
            break
    if first and any(st.infeasible for st in stats) and len(active) <= JOINT_MAX:
        rs.leg.update(legs)
        new, stats, n_more = _joint_then_rounds(planner, rs, inp, active, x, goals, budget, gap, w_in, new, stats)
        n_rounds += n_more
        info["init_joint"] = True
    if first:
        info["init_rounds"] = n_rounds
        if rs.hold_all:
            info["init_holding"] = True
        diag = start_info(planner, stats, active, x, goals)
        if diag is not None:
            info["start"] = diag
    planner._plans = dict(new)
    planner._plan_goals = {v: goals[v].copy() for v in new}
    if first:
        planner.init_method = "sequential"
        info["init"] = "sequential"
    info["step_time_s"] = time.perf_counter() - t0
    info["solve_time_s"] = float(sum(s.time_s for s in stats))
    return PlannerOutput(plans=new, stats=stats, arrived=arrived, info=info)
