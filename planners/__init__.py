"""Planners on the linear model, pure Python (numpy, scipy, highspy, pydantic): the contract every planner
implements (``contract``), the output check the harness applies to it (``output_check``), the linear model
and robust margins (``model``), the MILP container on HiGHS (``milp``), robust DMPC and centralized MPC with
their routes (``dmpc``), and simultaneous arrival by consensus (``arrival``).

A user's planner is a class with ``__init__(setup: PlannerSetup)`` and ``step(inp: PlannerInput) ->
PlannerOutput``; see :mod:`planners.contract`. The built-in planners are imported lazily.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Any

from planners.contract import (
    BUILTIN_PLANNERS,
    Capabilities,
    Plan,
    Planner,
    PlannerInput,
    PlannerOutput,
    PlannerSetup,
    SolveStats,
    UnknownPlannerError,
    VehicleLimits,
    VehicleState,
    capabilities_of,
    resolve_planner,
)
from planners.output_check import PlannerOutputError, check_output

__all__ = ["BUILTIN_PLANNERS", "ArrivalPlanner", "Capabilities", "CentralizedPlanner", "DMPCPlanner", "Plan",
           "Planner", "PlannerInput", "PlannerOutput", "PlannerOutputError", "PlannerSetup", "SolveStats",
           "UnknownPlannerError", "VehicleLimits", "VehicleState", "capabilities_of", "check_output",
           "resolve_planner"]

if TYPE_CHECKING:
    from planners.arrival import ArrivalPlanner
    from planners.dmpc.centralized import CentralizedPlanner
    from planners.dmpc.decentralized import DMPCPlanner

_LAZY = {"DMPCPlanner": "planners.dmpc.decentralized", "CentralizedPlanner": "planners.dmpc.centralized",
         "ArrivalPlanner": "planners.arrival"}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'planners' has no attribute {name!r}")
