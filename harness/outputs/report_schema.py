"""report.json as typed models: what every report holds, with units, checked before it is written.

The models fix the keys a reader may rely on (the verdict, the separation figures, the broken assumptions,
the events, the planner's health) and let sections grow (``extra='allow'``: the link, the counterfactual,
the arrival metrics, per-solve details). :func:`check_report` validates report.json's content against them
(an internal error if a report breaks them: it is the harness's own output), and :func:`report_json_schema`
is the JSON Schema a user validates stored reports with (committed as docs/reference/report.schema.json).

Units: m, s, m/s, m/s^2 as the key names say.
"""
from __future__ import annotations

import json
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from harness.sim.results import EventKind

VerdictName = Literal["held", "held_although_assumption_broke", "lost_assumption_broke", "lost_assumptions_held",
                      "lost_no_guarantee", "diverged"]


class _Section(BaseModel):
    model_config = ConfigDict(extra="allow")


class BrokenAssumptionReport(_Section):
    assumption: str = Field(description="the assumption of the guarantee that broke, in words")
    count: int = Field(ge=0, description="steps or sub-problems where it broke")
    first_t_s: float | None = Field(description="time of the first occurrence (s)")
    vehicle: str | None
    phase: str | None = Field(description="start-up | in flight | at arrival")
    worst_vehicle: str | None = None
    worst_t_s: float | None = None
    size: float | None = Field(None, description="the worst size, in ``unit``")
    unit: str = ""
    sentence: str = ""


class EventReport(_Section):
    t_s: float
    kind: EventKind
    vehicle: str | None
    text: str


class PairReport(_Section):
    a: str
    b: str
    min_separation_m: float | None = Field(description="minimum separation in the planner's metric (m)")
    t_closest_s: float | None
    time_inside_L_s: float = Field(ge=0)
    nmac: bool


class ArrivalReport(_Section):
    t_s: float | None = Field(description="time the planner reported the arrival (s); None if it never did")
    reached: bool


class WorldReport(_Section):
    verdict: VerdictName
    explanation: list[str]
    broken_assumptions: list[BrokenAssumptionReport]
    separation_method: str
    min_separation_m: float | None = Field(description="minimum pairwise separation while both were in the problem (m)")
    min_separation_lower_bound_m: float | None = Field(description="a proven lower bound of it (m)")
    worst_pair: list[str] | None
    t_closest_s: float | None
    time_inside_L_s: float = Field(ge=0, description="summed over pairs (s)")
    nmac: bool
    vertical_separation_H_m: float
    operational_losses: list[dict[str, Any]]
    pairs: list[PairReport]
    arrivals: dict[str, ArrivalReport]
    events: list[EventReport]
    disturbance_audit: dict[str, Any]
    planner_health: dict[str, Any]
    sim_time_s: float


class PlannerReport(_Section):
    name: str
    T_s: float = Field(gt=0, description="planner step (s)")
    horizon: int = Field(ge=1)
    options: dict[str, Any]


class LimitsReport(_Section):
    v_max_mps: float
    f_max_mps2: float
    f_w_mps2: float
    v_min_mps: float


class Report(_Section):
    """report.json."""

    schema_version: int
    scenario: str
    seed: int
    separation_L_m: float = Field(gt=0)
    vertical_separation_H_m: float
    frame: str
    planner: PlannerReport
    limits: dict[str, LimitsReport]
    worlds: dict[str, WorldReport]
    comparison: list[dict[str, Any]] = []
    timing: dict[str, Any] | None = Field(None, description="wall-clock measurements: the only part that varies "
                                                             "between runs of one seed")


def check_report(content: dict[str, Any]) -> None:
    """Validate report.json's content (JSON-ready) against :class:`Report`; pydantic's ValidationError if not."""
    Report.model_validate(content)


def report_json_schema() -> str:
    """The JSON Schema of report.json, as committed in docs/reference/report.schema.json."""
    return json.dumps(Report.model_json_schema(), indent=1, sort_keys=True) + "\n"
