"""Options of the built-in MILP planners (DMPC and centralized): one pydantic model, every default stated.

The harness validates a scenario's ``planner.options`` with :class:`MilpOptions` when the scenario is
loaded (planners/contract.py:validate_options) and writes every default into the resolved scenario; the
planners parse ``setup.options`` with :meth:`MilpOptions.parse` again (a planner built in code gets the
same checks). ``initial_plans`` is programmatic only (Plan objects, never in a scenario file or a dump).

Solve budgets are deterministic work limits (HiGHS branch-and-bound nodes and leaves, simplex
iterations), so that a run gives the same plans on a loaded machine as on a quiet one. A wall-clock
limit is applied only when the run sets ``PlannerSetup.time_limit_s`` (pacing to the wall clock).
"""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from planners.contract import Plan


class MilpOptions(BaseModel):
    """Planner options (``setup.options``) of the built-in DMPC and centralized planners.

    init: initial feasible solution, 'sequential' (each vehicle against the earlier ones' plans) or
      'centralized' (one MILP, first good solution; falls back to sequential if it finds none).
    initial_plans: {vehicle: Plan} to start from instead (the same initial solution for two planners);
      programmatic only, excluded from dumps.
    init_passes: passes of the sequential initialisation at most (>= 1): when a pass leaves a vehicle
      with no feasible plan, the next one puts the vehicles stuck so far first and re-seeds HiGHS (1 =
      one greedy pass, as the paper's initialisation). Each pass is fixed by the seed, so more passes
      change only runs that the earlier ones left stuck (docs/decisions.md: why 20).
    init_goal_sectors: each sequential initialising solve first fixes the minimum-speed sector of every
      step to the one facing the vehicle's goal (where that sector is reachable), a restriction of the
      sub-problem, so any plan it finds is one of the sub-problem's; only when the restriction has none is
      the whole sub-problem solved. The minimum-speed binaries are most of an initialising MILP's, and
      HiGHS spends its time there finding a first incumbent. Those plans can leave a later vehicle with
      none where the whole sub-problems would not: a pass in the goal sectors that leaves a vehicle
      stuck is followed by the initialisation without them, init_passes and all (so a start that one
      finds is still found). No effect without a minimum speed. Off by default, a scenario's choice: it
      pays where each aircraft flies nearly straight at its goal and costs where some have no plan in
      their goal sectors (docs/decisions.md has the measurements).
    init_mip_rel_gap: relative MIP gap of the initialising solve(s).
    init_mip_max_nodes: branch-and-bound node budget of each initialising solve: a work bound, so the
      initialisation is the same on a quiet or a loaded machine.
    init_time_limit_s: wall-clock limit of each initialising solve (s) in a run with a wall-clock limit
      (setup.time_limit_s set); None = setup.time_limit_s. Without a wall-clock limit it is ignored.
    mip_max_nodes, mip_max_leaves: branch-and-bound budget (nodes, open leaves) of every on-line MILP
      solve; a solve stopped by it keeps its incumbent (at worst the candidate) and counts as timed out.
    lp_iteration_limit: simplex iteration budget of every pure LP solve (the candidate repair, the
      anchored path's LPs).
    strategy: how a sub-problem with a feasible candidate is solved. 'anchored' (default): bounds and
      candidate-anchored LPs first, the MILP only when they leave a gap (planners/dmpc/anchored.py); 'full':
      the whole MILP every step with the candidate as MIP start (the reference the anchored path is
      measured against).
    local_radius: anchored path only: the MILP frees the avoidance binaries only on intervals where the
      best plan so far comes within local_radius x (L' + b) of another vehicle's box; elsewhere it keeps
      the faces that plan uses (a neighbourhood search, not a proof). None = free every binary (exact).
    mip_min_gain: anchored path only: run the MILP only when the bounds leave room to arrive at least
      this many steps earlier than the best plan so far (1 = whenever any gain is possible: exact).
      The defaults (local_radius 0.5, mip_min_gain 2) are measured against full solves by python
      tools/bench_planner.py --levers (tools/results/levers.json); local_radius None with mip_min_gain 1
      is exact.
    milp_backoff: anchored route sub-problems only: after a MILP that found nothing better than the
      anchored plan, the vehicle's next MILPs wait 1, 2, 4, ... planner steps, at most this many, while
      its sub-problem keeps its shape (lanes, terminal, orderings, avoidance binaries); the anchored plan
      is flown meanwhile (planners/milp/backoff.py). 0 = the MILP every step the bounds call for it.
    polygon_sides: sides of the speed/force polygons (multiple of 4 keeps per-axis bounds tight).
    min_speed_sides: sides of the inner polygon of the minimum speed.
    input_weight: weight of the secondary sum|u| cost relative to one arrival step (< 1).
    mip_start: give the candidate to HiGHS as MIP start. prune: reachability pruning of binaries.
    mip_abs_gap: absolute MIP gap (steps); None = HiGHS default.
    check_tol: absolute tolerance of the numeric constraint checks (m, m/s, m/s^2); None = 1e-6 * scale.
    highs_options: extra HiGHS options for every solve (e.g. {"mip_heuristic_run_rins": False}).
    speed_polygon: 'inscribed' (default) puts the speed polygon inside the circle |v| <= V, so the plan's
      speed never exceeds the airframe's V (a real envelope limit); 'circumscribed' is the paper's
      G v <= V, whose vertices reach V / cos(pi / n) (8 % over V with 8 sides).
    terminal_margin_m: plan to a goal box this much smaller than G (m), so that a vehicle pushed beyond
      the disturbance bound (6-DOF tracking errors) still ends inside G; arrival is judged against G.
      Fixed-wing vehicles cannot turn back within a horizon once they overshoot, so use ~G/3 there.
    wind_mps: steady wind [east, north] (m/s). Non-zero: the speed band V_min..V_max is an airspeed band
      (the speed polygons bound v - w) while states and plans stay ground-relative, so a vehicle flying
      into or with the wind keeps the band its airframe has. None (default): the world's steady wind
      (PlannerSetup.wind_mps: the scenario's wind in the JSBSim world, none in the linear twin).
    """

    model_config = ConfigDict(extra="forbid", frozen=True, arbitrary_types_allowed=True)

    init: Literal["sequential", "centralized"] = "sequential"
    initial_plans: Any = Field(default=None, exclude=True)
    init_passes: int = Field(default=20, ge=1)
    init_goal_sectors: bool = False
    init_mip_rel_gap: float = Field(default=0.2, ge=0.0)
    init_mip_max_nodes: int = Field(default=2000, ge=1)
    init_time_limit_s: float | None = Field(default=None, gt=0.0)
    mip_max_nodes: int = Field(default=500, ge=1)
    mip_max_leaves: int = Field(default=250, ge=1)
    lp_iteration_limit: int = Field(default=20000, ge=1)
    strategy: Literal["anchored", "full"] = "anchored"
    local_radius: float | None = Field(default=0.5, ge=0.0)
    mip_min_gain: int = Field(default=2, ge=1)
    milp_backoff: int = Field(default=8, ge=0)
    polygon_sides: int = Field(default=8, ge=4)
    min_speed_sides: int = Field(default=8, ge=3)
    input_weight: float = Field(default=0.0, ge=0.0, lt=1.0)
    mip_start: bool = True
    prune: bool = True
    mip_abs_gap: float | None = Field(default=None, ge=0.0)
    check_tol: float | None = Field(default=None, gt=0.0)
    highs_options: dict[str, Any] | None = None
    terminal_margin_m: float = Field(default=0.0, ge=0.0)
    speed_polygon: Literal["inscribed", "circumscribed"] = "inscribed"
    wind_mps: list[float] | None = Field(default=None, min_length=2, max_length=2)

    @field_validator("initial_plans")
    @classmethod
    def _plans(cls, v: Any) -> Any:
        if v is None:
            return None
        if not isinstance(v, Mapping) or not all(isinstance(p, Plan) for p in v.values()):
            raise ValueError("must be a mapping vehicle -> planners.contract.Plan")
        return dict(v)

    @classmethod
    def parse(cls, options: Mapping[str, Any], planner: str) -> MilpOptions:
        """Validate ``options``; a ValueError names the planner, the option and what is allowed."""
        try:
            return cls.model_validate(dict(options))
        except ValidationError as exc:
            e = exc.errors()[0]
            loc = ".".join(str(p) for p in e["loc"])
            if e["type"] == "extra_forbidden":
                msg = f"unknown option; allowed: {', '.join(cls.model_fields)}"
            else:
                msg = e["msg"].removeprefix("Value error, ")
            raise ValueError(f"{planner}: options.{loc}: {msg}") from None
