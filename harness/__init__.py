"""flight-harness: fly multi-aircraft planners designed on linear models around JSBSim 6-DOF aircraft over a
real MAVLink link, and report whether separation held, in which world, and which assumption broke.

The data flow, one package a stage: ``scenario`` (model, YAML input, preflight) -> ``sim`` (the one loop,
results, run set-up) over ``worlds`` (linear twin, JSBSim) and ``link`` (MAVLink) -> ``analysis``
(separation, audit, verdict, counterfactual) -> ``outputs`` (run directory, report, plots, recording,
compare); ``campaigns`` (sweeps over many runs) on top; ``cli`` is the command.

The Python API (imported lazily: ``import harness`` loads neither JSBSim nor the solver)::

    import harness
    res = harness.run("scenarios/headon2.yaml", worlds="linear")
    print(res["linear"].verdict, res["linear"].min_separation_m)
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Any

__all__ = ["RunOutcome", "Scenario", "ScenarioError", "WorldRun", "__version__", "load_scenario", "run"]

if TYPE_CHECKING:
    from harness.api import RunOutcome, WorldRun, load_scenario, run
    from harness.scenario.model import Scenario, ScenarioError

_LAZY = {"run": "harness.api", "load_scenario": "harness.api", "RunOutcome": "harness.api",
         "WorldRun": "harness.api", "Scenario": "harness.scenario.model", "ScenarioError": "harness.scenario.model"}


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("flight-harness")
    except PackageNotFoundError:  # a source tree that was never installed
        return "0+unknown"


def __getattr__(name: str) -> Any:
    if name == "__version__":
        return _version()
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'harness' has no attribute {name!r}")
