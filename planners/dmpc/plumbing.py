"""Shared plumbing of the built-in MILP planners (their options: planners/dmpc/milp_options.py, one vehicle's
sub-problem: planners/dmpc/subproblem.py): models, tolerances, budgets, plan <-> trajectory, the other vehicles as
a sub-problem sees them, reachability errors, the intake of a PlannerInput.
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace

import numpy as np

from planners.contract import Plan, PlannerInput, PlannerSetup
from planners.dmpc.candidate import check_pair, check_vehicle
from planners.dmpc.milp_options import MilpOptions
from planners.dmpc.problem import Traj, VehicleModel, make_vehicle_model
from planners.milp.container import Budget
from planners.model.margins import sampled_separation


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
                                    opts.polygon_sides, opts.min_speed_sides,
                                    wind=opts.wind_mps if opts.wind_mps is not None else list(setup.wind_mps))
              for v in setup.vehicles}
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
    """L' for the pair (m), see planners/model/margins.py:sampled_separation."""
    return sampled_separation(setup.separation_L_m, setup.T_s, vp.f_axis_mps2, vq.f_axis_mps2,
                              vp.limits.f_w_mps2, vq.limits.f_w_mps2)


def pair_bounds(setup: PlannerSetup, vp: VehicleModel, vq: VehicleModel, age: int, n: int) -> np.ndarray:
    """Lb[j] = L' + a_p(j) + a_q(j + age), j = 0..n (m): what p keeps from a plan of q made ``age`` steps
    ago (0: both made now, the centralized margins; see planners/model/margins.py:pair_margin_decentralized)."""
    Lp = pair_separation(setup, vp, vq)
    # (Lp + a_p) + a_q elementwise: the same floats as the sums one by one (every sub-problem, every pair)
    j = np.arange(n + 1)
    a_p, a_q = vp.margins.a, vq.margins.a
    return (Lp + a_p[np.minimum(j, len(a_p) - 1)]) + a_q[np.minimum(j + age, len(a_q) - 1)]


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
    from planners.model.linear_model import simulate

    us = np.zeros((n, 2))
    return Traj(xs=simulate(x0, us, T), us=us)


def check_all(vm: VehicleModel, tr: Traj, goal: np.ndarray, G_tol: float, others: list[Other],
              tol: float) -> list[str]:
    out = check_vehicle(vm, tr, goal, G_tol, tol)
    for o in others:
        out += [f"vs {o.name}: {m}" for m in check_pair(tr, o.rq, o.T_q, o.Lb, tol)]
    return out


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


def intake(planner: str, inp: PlannerInput, order, arrived_so_far: set, known_goals: Mapping[str, np.ndarray],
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


class MilpPlanner:
    """What the built-in MILP planners (DMPC and centralized MPC) share: their options model,
    the vehicle models and check tolerance built from the setup, and the plans, goals and arrivals they keep.
    A subclass names itself (``name``, also the options' label in errors) and declares its claim
    (``capabilities``) where a reader of the planner sees it."""

    name = ""
    Options = MilpOptions

    def __init__(self, setup: PlannerSetup) -> None:
        self.setup = setup
        self.opts = MilpOptions.parse(setup.options, self.name)
        self.models = build_models(setup, self.opts)
        self.order = tuple(setup.order) if setup.order else tuple(setup.vehicles)
        self._plans: dict[str, Plan] = {}
        self._goals: dict[str, np.ndarray] = {}
        self._arrived: set[str] = set()
        self.init_method: str | None = None
        self.tol = check_tolerance(setup, self.opts, self.models)
