"""The planner interface: what every planner receives each planner step and what it returns.

Frame and units: the planner's local flat frame is ENU (x east, y north) in metres, seconds, m/s, m/s^2.
Planners are 2-D (horizontal); altitude is assigned per aircraft and held by the autopilot.

A planner is a class constructed once per run with a :class:`PlannerSetup` and stepped every planner
period ``T_s`` with a :class:`PlannerInput`; it returns a :class:`PlannerOutput` (one :class:`Plan` per
active vehicle plus solve statistics). Built-in planners are named in :data:`BUILTIN_PLANNERS`; a user
brings their own with ``planner: {name: "mypackage.module:MyPlanner"}`` in a scenario.

The contract a planner declares as class attributes, so that the harness never branches on its name:

* ``capabilities``: a :class:`Capabilities` (what it claims: separation in which metric, the baseline
  it is compared with, whether it exchanges its own messages). Default: :data:`DEFAULT_CAPABILITIES`.
* ``Options``: a pydantic model of its options (unknown keys forbidden, every default stated). The
  harness validates a scenario's ``planner.options`` with it when the scenario is loaded and writes
  every default into the resolved scenario. Without one, options are passed through as given.

This module imports numpy only: planners never import jsbsim, pymavlink, rerun or harness.
"""
from __future__ import annotations

import importlib
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Protocol, cast, runtime_checkable

import numpy as np


@dataclass(frozen=True)
class Capabilities:
    """What a planner claims, read by the harness instead of the planner's name.

    claims_separation: the planner guarantees separation L between every pair while the disturbance
      stays in its bound (the verdict then holds it to that); False for planners that do not avoid
      collisions (a loss is then 'lost_no_guarantee', not a defect).
    separation_metric: the metric of the claim; 'horizontal_inf' = ||r_p - r_q||_inf of the horizontal
      offset (the inf-norm box the MILP keeps clear).
    baseline: option overrides that turn this planner into the reference it is compared with (e.g.
      {'coordination': False} for simultaneous arrival); None = no baseline. The harness flies the
      baseline only when the overrides change the validated options.
    baseline_label: what the baseline is, in words, for the report.
    exchanges_messages: the planner exchanges its own coordination values (PlannerOutput.broadcast ->
      PlannerInput.messages); a world with a link carries them over it (PlannerSetup.link_available).
    arrival_metrics: the report shows arrival-time spreads (simultaneous arrival).
    """

    claims_separation: bool = True
    separation_metric: str = "horizontal_inf"
    baseline: Mapping[str, Any] | None = None
    baseline_label: str = ""
    exchanges_messages: bool = False
    arrival_metrics: bool = False


DEFAULT_CAPABILITIES = Capabilities()


@dataclass(frozen=True)
class VehicleLimits:
    """Envelope handed to the planner.

    v_max_mps: speed bound V (m/s). v_min_mps: minimum speed for fixed-wing vehicles (m/s, 0 = none).
    f_max_mps2: control force per unit mass bound F (m/s^2). f_w_mps2: disturbance bound F_w per axis
    (m/s^2) that the robust margins assume.
    """

    v_max_mps: float
    f_max_mps2: float
    f_w_mps2: float
    v_min_mps: float = 0.0


@dataclass(frozen=True)
class VehicleState:
    """A vehicle's state as the planner sees it (from decoded telemetry in the harness).

    position_m, velocity_mps: shape (2,), local ENU. t_s: time of validity (s).
    """

    position_m: np.ndarray
    velocity_mps: np.ndarray
    t_s: float = 0.0

    def as_vector(self) -> np.ndarray:
        """State x = (r, v) in R^4."""
        return np.concatenate([self.position_m, self.velocity_mps]).astype(float)


@dataclass
class Plan:
    """A vehicle's planned trajectory with its time base.

    Sample j is at time ``t0_s + j * dt_s``. positions_m, velocities_mps: (N+1, 2); accels_mps2: (N, 2),
    the zero-order-hold input applied over [t_j, t_{j+1}). arrival_step: the planned arrival sample
    (None if the plan does not reach the goal). Between samples the trajectory is the exact ZOH double
    integrator; past the last sample it continues at constant velocity (the "predicted continuation").
    """

    vehicle: str
    t0_s: float
    dt_s: float
    positions_m: np.ndarray
    velocities_mps: np.ndarray
    accels_mps2: np.ndarray
    arrival_step: int | None = None

    def __post_init__(self) -> None:
        problem = plan_problem(self)
        if problem:
            raise ValueError(f"Plan for {self.vehicle!r}: {problem}")

    @property
    def n_steps(self) -> int:
        return int(self.accels_mps2.shape[0])

    @property
    def t_end_s(self) -> float:
        return self.t0_s + self.n_steps * self.dt_s

    def reference(self, t_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position (m), velocity (m/s), acceleration (m/s^2) at time t_s, exact between samples."""
        px, py, vx, vy, ax, ay = self.reference_xy(t_s)
        return np.array((px, py)), np.array((vx, vy)), np.array((ax, ay))

    def reference_xy(self, t_s: float) -> tuple[float, float, float, float, float, float]:
        """(px, py, vx, vy, ax, ay) at time t_s as Python floats (m, m/s, m/s^2): what :meth:`reference`
        gives. A caller that samples one plan many times (every autopilot tick) keeps a :meth:`sampler`."""
        return PlanSampler(self).reference_xy(t_s)

    def accel_xy(self, t_s: float) -> tuple[float, float]:
        """(ax, ay) at time t_s (m/s^2): the last two of :meth:`reference_xy`."""
        return PlanSampler(self).accel_xy(t_s)

    def sampler(self) -> PlanSampler:
        """The plan's samples as Python floats, for sampling it on a per-tick path."""
        return PlanSampler(self)

    def sample(self, times_s: np.ndarray) -> np.ndarray:
        """Positions (len(times), 2) at the given times (m)."""
        return np.array([self.reference(float(t))[0] for t in np.asarray(times_s)])


def plan_problem(plan: Plan) -> str | None:
    """What is wrong with a plan's shapes, time base or values, in words; None when nothing is.

    Checked where a plan is made (and again by the loop, since arrays can change after): a plan that is
    wrong here would fail much later, far from the planner that made it, or fly as NaN."""
    acc = np.asarray(plan.accels_mps2)
    if acc.ndim != 2 or acc.shape[1] != 2 or acc.shape[0] < 1:
        return f"accels_mps2 has shape {acc.shape}; expected (N, 2) with N >= 1"
    n = acc.shape[0]
    for name in ("positions_m", "velocities_mps"):
        arr = np.asarray(getattr(plan, name))
        if arr.shape != (n + 1, 2):
            return f"{name} has shape {arr.shape}; expected (N + 1, 2) = ({n + 1}, 2) for {n} accelerations"
    for name in ("positions_m", "velocities_mps", "accels_mps2"):
        if not np.isfinite(getattr(plan, name)).all():
            return f"{name} holds a non-finite value (NaN or inf)"
    if not (np.isfinite(plan.t0_s) and np.isfinite(plan.dt_s) and plan.dt_s > 0):
        return f"time base t0_s = {plan.t0_s}, dt_s = {plan.dt_s}; expected finite numbers with dt_s > 0"
    if plan.arrival_step is not None and not 0 <= plan.arrival_step <= n:
        return f"arrival_step = {plan.arrival_step}; expected None or 0..{n}"
    return None


def held_input(plan: Plan | None, t_s: float) -> np.ndarray:
    """The ZOH input (2,) a plan holds over [t_j, t_j+1) containing t_s (m/s^2); zero without a plan and past
    its end (the predicted continuation flies at constant velocity)."""
    if plan is None:
        return np.zeros(2)
    j = int(math.floor((t_s - plan.t0_s) / plan.dt_s + 1e-9))
    if 0 <= j < plan.n_steps:
        return np.asarray(plan.accels_mps2[j], float)
    return np.zeros(2)


class PlanSampler:
    """One :class:`Plan` sampled at times t (s): its samples converted once to Python floats, because the
    autopilot samples its plan every tick of every aircraft and numpy's per-element access costs more there
    than the arithmetic. ``plan`` is the plan it was built from (the plan must not change afterwards)."""

    __slots__ = ("plan", "_t0", "_dt", "_n", "_pos", "_vel", "_acc")

    def __init__(self, plan: Plan) -> None:
        self.plan = plan
        self._t0, self._dt = plan.t0_s, plan.dt_s
        self._n = plan.n_steps
        self._pos = plan.positions_m.tolist()
        self._vel = plan.velocities_mps.tolist()
        self._acc = plan.accels_mps2.tolist()

    def reference_xy(self, t_s: float) -> tuple[float, float, float, float, float, float]:
        """(px, py, vx, vy, ax, ay) at t_s (m, m/s, m/s^2), exact between samples: before the time base the
        first sample (no acceleration), past the last one constant velocity."""
        tau = t_s - self._t0
        n = self._n
        if tau <= 0.0:
            # Before the time base: the plan's first sample is the best reference there is.
            px, py = self._pos[0]
            vx, vy = self._vel[0]
            return px, py, vx, vy, 0.0, 0.0
        j = int(tau // self._dt)
        if j >= n:
            vx, vy = self._vel[n]
            px, py = self._pos[n]
            d = tau - n * self._dt
            return px + vx * d, py + vy * d, vx, vy, 0.0, 0.0
        tj = tau - j * self._dt
        ax, ay = self._acc[j]
        px, py = self._pos[j]
        vx, vy = self._vel[j]
        h = 0.5 * tj * tj
        return px + vx * tj + ax * h, py + vy * tj + ay * h, vx + ax * tj, vy + ay * tj, ax, ay

    def accel_xy(self, t_s: float) -> tuple[float, float]:
        """(ax, ay) at t_s (m/s^2): the last two of :meth:`reference_xy`."""
        tau = t_s - self._t0
        if tau <= 0.0:
            return 0.0, 0.0
        j = int(tau // self._dt)
        if j >= self._n:
            return 0.0, 0.0
        ax, ay = self._acc[j]
        return ax, ay


@dataclass(frozen=True)
class PlannerSetup:
    """Everything fixed for a run.

    vehicles: ids in the scenario's order. T_s: planner step (s). horizon: steps N. separation_L_m: L,
    the required separation ||r_p - r_q||_inf >= L (m).
    order: sub-problem order for DMPC (ids). time_limit_s: wall-clock limit per sub-problem (s), or None
    for none: runs are deterministic, so a wall-clock limit is set only when the harness paces to the
    wall clock (--realtime); otherwise solves are bounded by work budgets in the planner's options.
    mip_rel_gap: relative MIP gap. goal_tolerance_m: G, the terminal box half-width (m). seed: for any
    random choice the planner makes. options: planner-specific keys (the validated ``Options`` model's
    fields as a dict when the planner declares one; unknown keys are an error).
    link_available: this world carries the planner's own messages over the MAVLink link.
    wind_mps: the world's steady wind (east, north) in m/s, as a ground station knows the forecast wind
    (the linear twin has none): a planner may bound airspeed rather than ground speed with it.
    """

    vehicles: tuple[str, ...]
    limits: Mapping[str, VehicleLimits]
    T_s: float
    horizon: int
    separation_L_m: float
    goal_tolerance_m: float
    order: tuple[str, ...] = ()
    time_limit_s: float | None = None
    mip_rel_gap: float = 0.05
    seed: int = 0
    options: Mapping[str, Any] = field(default_factory=dict)
    link_available: bool = False
    wind_mps: tuple[float, float] = (0.0, 0.0)


@dataclass
class PlannerInput:
    """What a planner receives each planner step.

    t_s: time (s) of this step. step: planner step index k. states: measured states of the active
    vehicles. goals: goal positions (2,) in m (a changed goal means: re-plan that vehicle). plans: the
    plans it last heard from each vehicle (may be older than one step when the link lost them; evaluate
    them by their time base). active: vehicles still in the problem (not arrived, not dropped).
    messages: coordination messages the link delivered since the last step, for planners that exchange
    their own (Capabilities.exchanges_messages, over a world's link): tuples (t_sent_s, sender, receiver, value).
    routes: per vehicle its route's waypoints (n, 2) in m, the last being the goal (vehicles flying direct
    are absent): a planner may use it for a cost-to-go beyond its horizon.
    """

    t_s: float
    step: int
    states: Mapping[str, VehicleState]
    goals: Mapping[str, np.ndarray]
    plans: Mapping[str, Plan]
    active: tuple[str, ...]
    messages: tuple[tuple[float, str, str, float], ...] = ()
    routes: Mapping[str, np.ndarray] = field(default_factory=dict)


@dataclass
class SolveStats:
    """Statistics of one (sub-)problem solve.

    time_s: wall time of the solve (s): a measurement, never an input to a result. status: solver status
    string. mip_gap: relative gap at the end (nan when unknown). fallback: the candidate solution was
    used instead of the solver's. candidate_feasible: the explicitly built candidate passed the
    constraint check (None if not built). infeasible: no plan met the tightened constraints.
    timed_out: the solve stopped on its budget (work limit, or the wall-clock limit under --realtime)
    before it finished. work: deterministic work measure of the solve (e.g. MIP nodes + simplex
    iterations), comparable between machines.
    """

    vehicle: str
    step: int
    time_s: float
    status: str
    mip_gap: float = float("nan")
    fallback: bool = False
    candidate_feasible: bool | None = None
    infeasible: bool = False
    timed_out: bool = False
    work: int = 0
    extra: dict[str, Any] = field(default_factory=dict)


@dataclass
class PlannerOutput:
    """A plan per (active) vehicle plus statistics. arrived: vehicles that reached their goal this step.
    broadcast: coordination values each vehicle sends this step (vehicle -> value), for planners that
    exchange messages (Capabilities.exchanges_messages). info: free-form diagnostics for the report."""

    plans: dict[str, Plan]
    stats: list[SolveStats] = field(default_factory=list)
    arrived: tuple[str, ...] = ()
    info: dict[str, Any] = field(default_factory=dict)
    broadcast: dict[str, float] = field(default_factory=dict)


@runtime_checkable
class Planner(Protocol):
    """A planner: constructed with a PlannerSetup, stepped with a PlannerInput."""

    def __init__(self, setup: PlannerSetup) -> None: ...

    def step(self, inp: PlannerInput) -> PlannerOutput: ...


BUILTIN_PLANNERS: Mapping[str, str] = MappingProxyType(
    {
        "dmpc": "planners.dmpc.decentralized:DMPCPlanner",
        "centralized": "planners.dmpc.centralized:CentralizedPlanner",
        "arrival": "planners.arrival:ArrivalPlanner",
    }
)


class UnknownPlannerError(ValueError):
    pass


PLANNER_ENTRY_POINTS = "flight_harness.planners"


def resolve_planner(name: str, trusted_modules: tuple[str, ...] | None = None) -> type:
    """Map a planner name to its class: a built-in name, a name registered in the entry-point group
    ``flight_harness.planners`` by an installed package, or a ``module:Class`` import path.

    Importing runs code, so a name read from a data file may only import what the user trusts:
    trusted_modules None (code calling this directly) allows any import path; a tuple allows only those
    modules (and their submodules). Raises UnknownPlannerError naming the known planners otherwise.
    """
    from importlib.metadata import entry_points

    path = BUILTIN_PLANNERS.get(name)
    if path is None:
        eps = {ep.name: ep.value for ep in entry_points(group=PLANNER_ENTRY_POINTS)}
        path = eps.get(name)
        if path is None:
            if ":" not in name:
                known = ", ".join(list(BUILTIN_PLANNERS) + sorted(eps))
                raise UnknownPlannerError(f"unknown planner {name!r}; known: {known}, or 'package.module:Class' "
                                          "trusted on the command line")
            mod = name.split(":", 1)[0]
            if trusted_modules is not None and not any(mod == t or mod.startswith(t + ".") for t in trusted_modules):
                raise UnknownPlannerError(
                    f"planner {name!r}: a scenario names code to import; allow it with --trust-planner {mod} "
                    f"or register it in the entry-point group {PLANNER_ENTRY_POINTS}")
            path = name
    mod_name, cls_name = path.split(":", 1)
    try:
        module = importlib.import_module(mod_name)
    except ImportError as exc:
        raise UnknownPlannerError(f"planner {name!r}: cannot import module {mod_name!r} ({exc})") from exc
    try:
        cls = getattr(module, cls_name)
    except AttributeError as exc:
        raise UnknownPlannerError(f"planner {name!r}: module {mod_name!r} has no {cls_name!r}") from exc
    if not callable(getattr(cls, "step", None)):
        raise UnknownPlannerError(f"planner {name!r}: {path} has no step(inp) method")
    return cast(type, cls)


def capabilities_of(cls: type) -> Capabilities:
    """A planner class's declared capabilities (DEFAULT_CAPABILITIES when it declares none)."""
    caps = getattr(cls, "capabilities", DEFAULT_CAPABILITIES)
    if not isinstance(caps, Capabilities):
        raise UnknownPlannerError(f"planner {cls.__name__}: capabilities must be a planners.contract.Capabilities")
    return caps


def validate_options(cls: type, options: Mapping[str, Any], vehicles: tuple[str, ...] | None = None) -> dict[str, Any]:
    """Validate ``options`` with the planner's ``Options`` model and return every field with its default
    filled in (a plain dict). Raises ValueError with one line naming the bad key and the allowed ones.
    vehicles: the aircraft ids, for options that name them (validation context ``vehicles``). A planner
    without an ``Options`` model gets its options back unchanged."""
    model = getattr(cls, "Options", None)
    if model is None:
        return dict(options)
    from pydantic import ValidationError

    try:
        validated = model.model_validate(dict(options), context={"vehicles": tuple(vehicles)} if vehicles else None)
    except ValidationError as exc:
        raise ValueError(options_error(model, exc)) from None
    return dict(validated.model_dump())


def _fields_at(model: Any, loc: Sequence[Any]) -> tuple[str, ...]:
    """Field names of the (nested) model at a validation error's location, for 'allowed: ...'."""
    import typing

    from pydantic import BaseModel

    for part in loc:
        if isinstance(part, int):
            continue  # a list index: the same item model
        f = model.model_fields.get(part)
        if f is None:
            break
        nested = [a for a in (f.annotation, *typing.get_args(f.annotation)) if isinstance(a, type) and issubclass(a, BaseModel)]
        if not nested:
            break
        model = nested[0]
    return tuple(model.model_fields)


def options_error(model: Any, exc: Any) -> str:
    """One line for a pydantic ValidationError of an Options model: 'options.<key path>: <what is wrong>'
    (for an unknown key, the allowed ones at that level)."""
    e = exc.errors()[0]
    loc = ".".join(str(p) for p in e["loc"])
    if e["type"] == "extra_forbidden":
        msg = f"unknown option; allowed: {', '.join(_fields_at(model, e['loc'][:-1]))}"
    else:
        msg = " ".join(e["msg"].removeprefix("Value error, ").split())
    return f"options.{loc}: {msg}" if loc else f"options: {msg}"
