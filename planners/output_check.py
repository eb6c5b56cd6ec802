"""A passive check of every planner output, as the loop receives it: one clear error naming the planner,
the step, the vehicle and the field, instead of a failure far downstream (a KeyError in the analysis, a NaN
flown by the autopilot, a report that says the planner never planned).

The check only reads: a planner that passes it flies exactly as it would without it.
"""
from __future__ import annotations

import math

from planners.contract import Plan, PlannerInput, PlannerOutput, SolveStats, plan_problem

# A plan may start up to this long after the step's time (s): the step's own time, rounded.
_T0_SLACK_S = 1e-6


class PlannerOutputError(RuntimeError):
    """A planner returned something the contract (planners/contract.py) does not allow."""


def check_output(planner: str, inp: PlannerInput, out: object) -> None:
    """Raise PlannerOutputError (one line) when ``out`` breaks the contract for the input ``inp``."""
    where = f"planner {planner}, step {inp.step} (t = {inp.t_s:g} s)"
    if not isinstance(out, PlannerOutput):
        raise PlannerOutputError(f"{where}: step() returned {type(out).__name__}; expected planners.PlannerOutput")
    if not isinstance(out.plans, dict):
        raise PlannerOutputError(f"{where}: plans is {type(out.plans).__name__}; expected a dict vehicle -> Plan")
    for v, plan in out.plans.items():
        _check_plan(where, inp, v, plan)
    if not isinstance(out.stats, list) or not all(isinstance(s, SolveStats) for s in out.stats):
        raise PlannerOutputError(f"{where}: stats must be a list of planners.SolveStats (may be empty)")
    unknown = [v for v in out.arrived if v not in inp.active]
    if unknown:
        raise PlannerOutputError(f"{where}: arrived names {unknown[0]!r}, which is not active; active: "
                                 f"{', '.join(inp.active)}")
    for v, value in out.broadcast.items():
        if v not in inp.active or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise PlannerOutputError(f"{where}, vehicle {v}: broadcast value {value!r}; expected a finite "
                                     "number from an active vehicle")


def _check_plan(where: str, inp: PlannerInput, v: object, plan: object) -> None:
    if v not in inp.active:
        raise PlannerOutputError(f"{where}: plans has a plan for {v!r}, which is not active; active: "
                                 f"{', '.join(inp.active)}")
    if not isinstance(plan, Plan):
        raise PlannerOutputError(f"{where}, vehicle {v}: plans[{v!r}] is {type(plan).__name__}; expected planners.Plan")
    if plan.vehicle != v:
        raise PlannerOutputError(f"{where}, vehicle {v}: plans[{v!r}].vehicle is {plan.vehicle!r}")
    problem = plan_problem(plan)
    if problem:
        raise PlannerOutputError(f"{where}, vehicle {v}: {problem}")
    if plan.t0_s > inp.t_s + _T0_SLACK_S:
        raise PlannerOutputError(f"{where}, vehicle {v}: t0_s = {plan.t0_s:g} s is after the step's time; a plan "
                                 "must cover the time it is commanded at")
