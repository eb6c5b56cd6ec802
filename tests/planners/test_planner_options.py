"""The planner contract of the built-in MILP planners: declared capabilities and a typed options model
(every default stated, unknown keys and bad values a one-line ValueError, initial_plans never dumped)."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from pydantic import BaseModel

from planners.contract import (
    Capabilities,
    Plan,
    PlannerInput,
    PlannerSetup,
    VehicleLimits,
    VehicleState,
    capabilities_of,
    validate_options,
)
from planners.dmpc.centralized import CentralizedPlanner
from planners.dmpc.decentralized import DMPCPlanner

PLANNERS = [DMPCPlanner, CentralizedPlanner]


def _setup(options=None):
    names = ("v1", "v2")
    lim = VehicleLimits(v_max_mps=0.8, f_max_mps2=0.2, f_w_mps2=0.02)
    return PlannerSetup(vehicles=names, limits={v: lim for v in names}, T_s=1.0, horizon=20,
                        separation_L_m=0.6, goal_tolerance_m=0.3, options=dict(options or {}))


@pytest.mark.parametrize("cls", PLANNERS)
def test_capabilities_declared_on_the_class(cls):
    # declared by the planner itself, not inherited from the harness's default
    assert "capabilities" in vars(cls)
    caps = capabilities_of(cls)
    assert isinstance(caps, Capabilities)
    assert caps.claims_separation is True and caps.separation_metric == "horizontal_inf"
    assert caps.baseline is None and not caps.exchanges_messages and not caps.arrival_metrics


@pytest.mark.parametrize("cls", PLANNERS)
def test_options_model_states_every_default_and_forbids_unknown_keys(cls):
    assert issubclass(cls.Options, BaseModel)
    assert cls.Options.model_config.get("extra") == "forbid"
    full = validate_options(cls, {})
    # the option names and defaults of the former dataclass, all written out
    expected = {"init": "sequential", "init_mip_rel_gap": 0.2, "polygon_sides": 8, "min_speed_sides": 8,
                "input_weight": 0.0, "mip_start": True, "prune": True, "mip_abs_gap": None, "check_tol": None,
                "highs_options": None, "terminal_margin_m": 0.0, "speed_polygon": "inscribed"}
    for k, v in expected.items():
        assert full[k] == v, k
    assert "initial_plans" not in full  # programmatic only: never in a resolved scenario
    assert set(full) == set(cls.Options.model_fields) - {"initial_plans"}


@pytest.mark.parametrize("cls", PLANNERS)
@pytest.mark.parametrize("options,pattern", [
    ({"bogus": 1}, r"^\w+: options\.bogus: unknown option; allowed: init, "),
    ({"init": "random"}, r"^\w+: options\.init: .*'sequential' or 'centralized'$"),
    ({"speed_polygon": "square"}, r"^\w+: options\.speed_polygon: .*'inscribed' or 'circumscribed'$"),
    ({"input_weight": 1.0}, r"^\w+: options\.input_weight: .*less than 1"),
    ({"polygon_sides": 3}, r"^\w+: options\.polygon_sides: .*greater than or equal to 4"),
])
def test_bad_option_is_one_line_naming_option_and_allowed_values(cls, options, pattern):
    with pytest.raises(ValueError, match=pattern) as err:
        cls(_setup(options))
    assert "\n" not in str(err.value)


@pytest.mark.parametrize("cls", PLANNERS)
def test_validated_options_round_trip_into_the_planner(cls):
    full = validate_options(cls, {"terminal_margin_m": 0.05, "init": "centralized"})
    pl = cls(_setup(full))
    assert pl.opts.terminal_margin_m == 0.05 and pl.opts.init == "centralized"


def test_initial_plans_are_programmatic_and_used():
    setup = _setup()
    x0 = {"v1": np.array([-5.0, 3.0, 0.5, 0.0]), "v2": np.array([-5.0, -3.0, 0.5, 0.0])}
    goals = {"v1": np.array([5.0, 3.0]), "v2": np.array([5.0, -3.0])}
    inp = PlannerInput(0.0, 0, {v: VehicleState(x0[v][:2], x0[v][2:]) for v in x0}, goals, {}, setup.vehicles)
    plans = DMPCPlanner(setup).step(inp).plans
    pl = DMPCPlanner(dataclasses.replace(setup, options={"initial_plans": plans}))
    out = pl.step(inp)
    assert out.info["init"] == "given" and out.plans["v1"] is plans["v1"]
    assert "initial_plans" not in pl.opts.model_dump()
    with pytest.raises(ValueError, match=r"options\.initial_plans: must be a mapping vehicle -> "):
        DMPCPlanner(dataclasses.replace(setup, options={"initial_plans": {"v1": "not a plan"}}))
    assert isinstance(plans["v1"], Plan)
