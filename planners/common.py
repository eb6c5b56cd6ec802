"""Shared plumbing of the built-in MILP planners (their options: planners/options.py): plan <->
trajectory, sub-problem solving with the candidate as MIP start and anytime fallback, reachability errors.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, replace
from typing import Any, Mapping

import numpy as np

from planners.base import Plan, PlannerInput, PlannerSetup, SolveStats
from planners.margins import sampled_separation
from planners.milp import Budget
from planners.options import MilpOptions
from planners.problem import (Build, Traj, VehicleModel, add_avoidance, add_vehicle, check_pair,
                              check_vehicle, extract, make_vehicle_model, start_vector)


def build_models(setup: PlannerSetup, opts: MilpOptions) -> dict[str, VehicleModel]:
    if not setup.vehicles:
        raise ValueError("planner setup has no vehicles")
    missing = [v for v in setup.vehicles if v not in setup.limits]
    if missing:
        raise ValueError(f"planner setup: no limits for vehicle(s) {', '.join(missing)}")
    if setup.horizon < 2:
        raise ValueError(f"planner horizon must be >= 2 steps, got {setup.horizon}")
    if setup.order and (sorted(setup.order) != sorted(setup.vehicles)):
        raise ValueError("planner order must list every vehicle exactly once")
    models = {v: make_vehicle_model(v, _speed_limits(setup.limits[v], opts), setup.T_s, setup.horizon,
                                    opts.polygon_sides, opts.min_speed_sides) for v in setup.vehicles}
    for v, vm in models.items():
        if plan_tolerance(setup, opts) <= vm.margins.a_at(2):
            raise ValueError(
                f"vehicle {v}: goal tolerance G={setup.goal_tolerance_m} m (less terminal_margin_m="
                f"{opts.terminal_margin_m} m) must exceed the margin a(2)={vm.margins.a_at(2):.3g} m (T_s^2 F_w)")
    return models


def _speed_limits(lim, opts: MilpOptions):
    """The limits the MILP enforces: with an inscribed speed polygon its face distance is V cos(pi/n)."""
    if opts.speed_polygon == "circumscribed":
        return lim
    return replace(lim, v_max_mps=lim.v_max_mps * float(np.cos(np.pi / opts.polygon_sides)))


def check_tolerance(setup: PlannerSetup, opts: MilpOptions, models: Mapping[str, VehicleModel]) -> float:
    """Absolute tolerance of the numeric constraint checks: opts.check_tol, else 1e-6 of the problem's
    largest length scale (L or one step at the axis speed bound), in m, m/s, m/s^2 alike."""
    if opts.check_tol is not None:
        return opts.check_tol
    scale = max(setup.separation_L_m, max(m.v_axis_mps * setup.T_s for m in models.values()), 1.0)
    return 1e-6 * scale


def plan_tolerance(setup: PlannerSetup, opts: MilpOptions) -> float:
    """Half-width of the goal box the plans aim for (m): G less the terminal margin."""
    return setup.goal_tolerance_m - opts.terminal_margin_m


def pair_separation(setup: PlannerSetup, vp: VehicleModel, vq: VehicleModel) -> float:
    """L' for the pair (m), see planners/margins.py:sampled_separation."""
    return sampled_separation(setup.separation_L_m, setup.T_s, vp.f_axis_mps2, vq.f_axis_mps2,
                              vp.limits.f_w_mps2, vq.limits.f_w_mps2)


def online_budget(setup: PlannerSetup, opts: MilpOptions) -> Budget:
    """Budget of an on-line MILP solve: the node/leaf budget, plus the run's wall-clock limit if any."""
    return Budget(max_nodes=opts.mip_max_nodes, max_leaves=opts.mip_max_leaves, time_limit_s=setup.time_limit_s)


def init_budget(setup: PlannerSetup, opts: MilpOptions) -> Budget:
    """Budget of an initialising solve: its own node budget; a wall-clock limit only in a run that has
    one (init_time_limit_s, else the run's)."""
    wall = None
    if setup.time_limit_s is not None:
        wall = opts.init_time_limit_s if opts.init_time_limit_s is not None else setup.time_limit_s
    return Budget(max_nodes=opts.init_mip_max_nodes, time_limit_s=wall)


def check_reachable(vm: VehicleModel, x0: np.ndarray, goal: np.ndarray, G_tol: float) -> None:
    """Raise a clear ValueError when the goal cannot be reached within the horizon at V_max."""
    dist = float(np.linalg.norm(np.asarray(goal, float) - x0[:2]))
    reach = vm.v_radius_mps * vm.N * vm.T_s + np.sqrt(2.0) * G_tol
    if dist > reach:
        raise ValueError(
            f"vehicle {vm.name}: goal is {dist:.0f} m away but the horizon reaches {reach:.0f} m "
            f"({vm.N} steps x {vm.T_s:g} s at {vm.limits.v_max_mps:g} m/s); raise planner.horizon or planner.T_s")


def traj_to_plan(name: str, tr: Traj, t0: float, T: float) -> Plan:
    return Plan(vehicle=name, t0_s=t0, dt_s=T, positions_m=tr.xs[:, :2].copy(),
                velocities_mps=tr.xs[:, 2:].copy(), accels_mps2=tr.us.copy(), arrival_step=tr.arrival)


def plan_age(plan: Plan, t_s: float, T: float) -> int:
    return int(round((t_s - plan.t0_s) / T))


def plan_grid(plan: Plan, t_s: float, T: float, n: int) -> np.ndarray:
    """Positions (n+1, 2) of a plan at t_s + j T, j = 0..n (exact ZOH, constant velocity past its end)."""
    age = (t_s - plan.t0_s) / T
    if abs(age - round(age)) < 1e-9 and round(age) >= 0 and abs(plan.dt_s - T) < 1e-12:
        k = int(round(age))
        avail = plan.positions_m[k:k + n + 1]
        if avail.shape[0] == n + 1:
            return avail.copy()
    return plan.sample(t_s + T * np.arange(n + 1))


def plan_remaining(plan: Plan, t_s: float, T: float) -> int:
    """Steps of the plan left at time t_s (its arrival on the current grid)."""
    n = plan.arrival_step if plan.arrival_step is not None else plan.n_steps
    return n - plan_age(plan, t_s, T)


def plan_to_traj(plan: Plan) -> Traj:
    xs = np.hstack([plan.positions_m, plan.velocities_mps])
    return Traj(xs=xs, us=plan.accels_mps2.copy())


@dataclass
class Other:
    """Another vehicle as one sub-problem sees it: grid positions rq (0..T_q), its arrival T_q on the
    grid, and Lb[j] = L' + b_pq(j)."""

    name: str
    rq: np.ndarray
    T_q: int
    Lb: np.ndarray


def coast(x0: np.ndarray, n: int, T: float) -> Traj:
    """Constant-velocity plan (the last resort when nothing else exists)."""
    from planners.linear_model import simulate

    us = np.zeros((n, 2))
    return Traj(xs=simulate(x0, us, T), us=us)


def check_all(vm: VehicleModel, tr: Traj, goal: np.ndarray, G_tol: float, others: list[Other],
              tol: float) -> list[str]:
    out = check_vehicle(vm, tr, goal, G_tol, tol)
    for o in others:
        out += [f"vs {o.name}: {m}" for m in check_pair(tr, o.rq, o.T_q, o.Lb, tol)]
    return out


def solve_single(vm: VehicleModel, x0: np.ndarray, goal: np.ndarray, G_tol: float, others: list[Other],
                 cand: Traj | None, cand_ok: bool, setup: PlannerSetup, opts: MilpOptions, step: int,
                 tol: float, budget: Budget | None = None, mip_rel_gap: float | None = None,
                 fallback: Traj | None = None, fallback_ok: bool = False) -> tuple[Traj, SolveStats]:
    """One vehicle's sub-problem: MILP with the candidate as MIP start; the candidate as anytime
    fallback; a softened re-solve when neither exists. Never raises on a bad state or disturbance.

    ``budget``: limits of the MILP solves (default :func:`online_budget`); with a wall-clock limit the
    hard solve gets what is left of it (half when there is no candidate, keeping the rest for the
    softened re-solve). ``fallback`` (e.g. the old-goal candidate after a goal change) is flown when the
    solve fails and ``fallback_ok`` says it is feasible, and is the last resort otherwise.
    """
    t0 = time.perf_counter()
    budget = online_budget(setup, opts) if budget is None else budget
    tl = budget.time_limit_s
    work = 0
    gap = setup.mip_rel_gap if mip_rel_gap is None else mip_rel_gap
    H = cand.arrival if (cand is not None and cand_ok) else vm.N
    bd = Build(tol=tol)
    extra: dict[str, Any] = {"horizon": H}
    vv = add_vehicle(bd, vm, x0, goal, G_tol, H, input_weight=opts.input_weight)
    res = None
    tr = None
    status = "not built"
    repaired = None
    cand_given, cand_ok_given = cand is not None, cand_ok
    if cand is not None and not cand_ok:
        repaired = _lp_repair(vm, x0, goal, G_tol, others, cand, setup, opts, tol, extra)
        if repaired is not None and repaired[1]:
            # the candidate's combinatorial choices still work once the continuous part is re-optimised
            H = repaired[0].arrival
            bd = Build(tol=tol)
            vv = add_vehicle(bd, vm, x0, goal, G_tol, H, input_weight=opts.input_weight)
            cand, cand_ok = repaired[0], True
            extra["horizon"] = H
            extra["repaired"] = True
    if vv is not None:
        for o in others:
            Lb = np.array([o.Lb[min(j, len(o.Lb) - 1)] for j in range(H + 1)])
            rq = o.rq if o.rq.shape[0] >= min(H, o.T_q) + 1 else None
            if rq is None:
                continue
            if not opts.prune:
                _add_unpruned(bd, vv, Lb, rq, o.T_q)
            else:
                add_avoidance(bd, vv, Lb, rq=rq, T_q=o.T_q)
        start = start_vector(bd, [cand]) if (cand is not None and cand_ok and opts.mip_start) else None
        hard = budget
        if tl is not None:
            remaining = max(tl - (time.perf_counter() - t0), 1e-3)
            if start is None:
                remaining *= 0.5  # keep half of the time for the softened re-solve
            hard = budget.with_time(remaining)
        res = bd.milp.solve(hard, gap, start=start, seed=setup.seed, mip_abs_gap=opts.mip_abs_gap,
                            highs_options=opts.highs_options)
        work += res.work
        extra["hard_time_s"] = res.time_s
        status = res.status
        extra.update(n_binaries=bd.n_bin_avoid + bd.n_bin_speed + len(vv.bcols),
                     n_bin_avoid=bd.n_bin_avoid, n_rows=bd.milp.n_rows, n_cols=bd.milp.n_cols,
                     start_accepted=res.start_accepted, objective=res.objective)
        if res.x is not None:
            tr = extract(bd, res.x)[0]
            viol = check_all(vm, tr, goal, G_tol, others, tol)
            if viol:
                extra["solution_violations"] = viol[:3]
                tr = None
    else:
        status = "unreachable"
        extra["reason"] = bd.infeasible_reason
    fb = False
    infeasible = False
    timed_out = bool(res is not None and res.timed_out)
    soft_timed_out = False
    if (tr is not None and timed_out and cand is not None and cand_ok and tr.arrival == cand.arrival
            and np.allclose(tr.us, cand.us, atol=1e-7)):
        tr = None  # the time limit left only the MIP start: that is the candidate (counted as fallback)
    if tr is None and cand is not None and cand_ok:
        tr, fb = cand, True
    if tr is None and fallback is not None and fallback_ok:
        tr, fb = fallback, True  # e.g. the old-goal candidate while a goal change waits for a plan
    if tr is None:
        # neither a solution nor a feasible candidate: the assumptions broke. Softened re-solve (slack on
        # every tightened constraint, priced so physics is given up last), started from the candidate (or
        # a constant-velocity plan) with just enough slack to be feasible, so it always has an incumbent.
        infeasible = True
        bd2 = Build(tol=tol)
        vv2 = add_vehicle(bd2, vm, x0, goal, G_tol, vm.N, input_weight=opts.input_weight, soft=True)
        if vv2 is not None:
            for o in others:
                Lb = np.array([o.Lb[min(j, len(o.Lb) - 1)] for j in range(vm.N + 1)])
                if o.rq.shape[0] >= min(vm.N, o.T_q) + 1:
                    add_avoidance(bd2, vv2, Lb, rq=o.rq, T_q=o.T_q)
            seed_tr = (repaired[0] if repaired is not None else cand) if cand is not None else (
                fallback if fallback is not None else coast(x0, vm.N, vm.T_s))
            start2 = start_vector(bd2, [seed_tr]) if seed_tr.arrival <= vm.N else None
            soft = budget
            if tl is not None:
                soft = budget.with_time(max(tl - (time.perf_counter() - t0), 0.5 * tl, 0.05))
            res2 = bd2.milp.solve(soft, max(gap, 0.05), start=start2, seed=setup.seed,
                                  highs_options=opts.highs_options)
            work += res2.work
            soft_timed_out = res2.timed_out
            extra["soft_status"] = res2.status
            extra["soft_time_s"] = res2.time_s
            extra["soft_start_accepted"] = res2.start_accepted
            if res2.x is not None:
                tr = extract(bd2, res2.x)[0]
                slack = {k: float(res2.x[c]) for k, c in bd2.slacks.items() if res2.x[c] > 1e-9}
                extra["soft_slack"] = slack
                if not slack and not check_all(vm, tr, goal, G_tol, others, tol):
                    infeasible = False  # the softened problem found a plan that meets every constraint
        if tr is None:
            if cand is not None:
                tr, fb = cand, True
            elif fallback is not None:
                tr, fb = fallback, True
            else:
                tr = coast(x0, vm.N, vm.T_s)
                extra["coast"] = True
    stats = SolveStats(vehicle=vm.name, step=step, time_s=time.perf_counter() - t0, status=status,
                       mip_gap=res.mip_gap if (res is not None and not fb) else float("nan"),
                       fallback=fb, candidate_feasible=(cand_ok_given if cand_given else None),
                       infeasible=infeasible, timed_out=timed_out or soft_timed_out,
                       work=work + int(extra.pop("repair_work", 0)), extra=extra)
    stats.extra["timed_out"] = stats.timed_out  # (kept for readers of the former extra key)
    return tr, stats


def _lp_repair(vm: VehicleModel, x0, goal, G_tol, others: list[Other], cand: Traj, setup: PlannerSetup,
               opts: MilpOptions, tol: float, extra: dict) -> tuple[Traj, bool] | None:
    """Keep the infeasible candidate's binaries (arrival step, faces, speed sectors), re-optimise the
    continuous part with slack (an LP): (trajectory, meets every constraint) or None.

    Cheap (one LP); when the state error is beyond the disturbance bound (6-DOF) it usually finds a plan
    close to the old one that satisfies every constraint again, so DMPC stays on its guarantee path."""
    H = cand.arrival
    bd = Build(tol=tol)
    vv = add_vehicle(bd, vm, x0, goal, G_tol, H, input_weight=opts.input_weight, soft=True)
    if vv is None:
        return None
    for o in others:
        Lb = np.array([o.Lb[min(j, len(o.Lb) - 1)] for j in range(H + 1)])
        if o.rq.shape[0] >= min(H, o.T_q) + 1:
            add_avoidance(bd, vv, Lb, rq=o.rq, T_q=o.T_q)
    start = start_vector(bd, [cand])
    if start is None:
        return None
    m = bd.milp
    for c in np.nonzero(np.array(m.integer, bool))[0]:
        m.lb[c] = m.ub[c] = float(round(start[c]))
        m.integer[c] = False
    lp = Budget(lp_iterations=opts.lp_iteration_limit,
                time_limit_s=None if setup.time_limit_s is None else max(setup.time_limit_s, 0.05))
    res = m.solve(lp, 0.0, seed=setup.seed)
    extra["repair_status"] = res.status
    extra["repair_work"] = res.work
    if res.x is None:
        return None
    tr = extract(bd, res.x)[0]
    slack = {k: float(res.x[c]) for k, c in bd.slacks.items() if res.x[c] > 1e-9}
    ok = not slack and not check_all(vm, tr, goal, G_tol, others, tol)
    extra["repair_ok"] = ok
    if slack:
        extra["repair_slack"] = slack
    return tr, ok


def _add_unpruned(bd: Build, vv, Lb: np.ndarray, rq: np.ndarray, T_q: int) -> None:
    """Avoidance without reachability pruning (benchmark baseline): every face of every interval gets a
    binary; big-M values stay the tight ones from the reach boxes."""
    plo, phi = vv.plo, vv.phi
    big = 1e3 * max(1.0, float(np.max(Lb)))
    vv.plo, vv.phi = vv.lo - big, vv.hi + big
    vv.plo[0], vv.phi[0] = vv.lo[0], vv.hi[0]
    add_avoidance(bd, vv, Lb, rq=rq, T_q=T_q)
    vv.plo, vv.phi = plo, phi


@dataclass
class StepIntake:
    """What both MILP planners read off a PlannerInput before solving: the vehicles still to plan for,
    their states x (4,) and goals (2,) (m, m/s), who arrived now, whose goal changed, and info notes."""

    active: list[str]
    x: dict[str, np.ndarray]
    goals: dict[str, np.ndarray]
    arrived: tuple[str, ...]
    changed: list[str]
    info: dict


def intake(planner: str, inp: "PlannerInput", order, arrived_so_far: set, known_goals: Mapping[str, np.ndarray],
           models: Mapping[str, VehicleModel], G_tol: float, tol: float) -> StepIntake:
    """Arrival is judged against G (m) on the measured state; a vehicle that arrives leaves the problem
    (added to ``arrived_so_far``). A goal change out of reach mid-flight is noted, not raised."""
    active = [v for v in order if v in inp.active and v not in arrived_so_far]
    for v in active:
        if v not in inp.states or v not in inp.goals:
            raise ValueError(f"{planner}: active vehicle {v!r} has no state or no goal in PlannerInput")
    x = {v: inp.states[v].as_vector() for v in active}
    goals = {v: np.asarray(inp.goals[v], float) for v in active}
    arrived = tuple(v for v in active if np.max(np.abs(x[v][:2] - goals[v])) <= G_tol + tol)
    arrived_so_far.update(arrived)
    active = [v for v in active if v not in arrived]
    info: dict = {}
    changed = [v for v in active if v in known_goals and not np.allclose(known_goals[v], goals[v])]
    for v in changed:
        try:
            check_reachable(models[v], x[v], goals[v], G_tol)
        except ValueError as exc:
            # mid-flight: do not abort the run; the vehicle keeps its old plan until it can re-plan
            info.setdefault("goal_unreachable", {})[v] = str(exc)
    if changed:
        info["goal_changed"] = changed
    return StepIntake(active, x, goals, arrived, changed, info)
