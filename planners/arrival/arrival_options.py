"""The arrival planner's options: a typed model with every default, its unit and the values it allows.

The harness validates a scenario's ``planner.options`` with :class:`ArrivalOptions` when it loads the
scenario and writes every default into the resolved scenario. A bad value is one line naming the option
and what it allows. Checks that need the vehicle ids (topology edges, per-edge delays and weights) run
when the validation context holds ``{"vehicles": ids}`` (the planner's constructor always passes it); the
speed band, which needs the vehicles' limits, is checked by the planner.

Options that default to None are derived from the vehicle limits or the setup when the planner is built
(the field's description says how).
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, ValidationInfo, field_validator, model_validator

from planners.arrival.consensus import NAMED_TOPOLOGIES, parse_topology

MAX_DELAY_S = 3600.0
MAX_MAGNITUDE = 1e7  # no option (m, s, m/s, m/s^2) is physical beyond this
Positive = Annotated[float, Field(gt=0)]
NonNegative = Annotated[float, Field(ge=0)]
Negative = Annotated[float, Field(lt=0)]


def _topology_spec(spec: Any) -> Any:
    """A named topology or a list of [from, to] edges (ids checked later, against the vehicles)."""
    if isinstance(spec, str):
        if spec not in NAMED_TOPOLOGIES:
            raise ValueError(
                f"unknown topology {spec!r}; allowed: {', '.join(NAMED_TOPOLOGIES)} or a list of [from, to] edges"
            )
        return spec
    if not isinstance(spec, (list, tuple)):
        raise ValueError(f"topology must be one of {', '.join(NAMED_TOPOLOGIES)} or a list of [from, to] edges, got {spec!r}")
    edges = []
    for e in spec:
        if not (isinstance(e, (list, tuple)) and len(e) == 2):
            raise ValueError(f"topology edge {e!r} must be [from, to]")
        edges.append([str(e[0]), str(e[1])])
    return edges


def _edge_keys(spec: Mapping[str, Any], what: str) -> None:
    for k in spec:
        parts = str(k).split("->")
        if len(parts) != 2 or not all(parts):
            raise ValueError(f"{what} key {k!r} must be 'from->to'")


def edge_map(spec: Mapping[str, float], vehicles: Sequence[str], what: str) -> dict[tuple[str, str], float]:
    """{'from->to': value} as {(from, to): value}; ids must be among ``vehicles``."""
    out = {}
    for k, v in spec.items():
        parts = str(k).split("->")
        if len(parts) != 2 or parts[0] not in vehicles or parts[1] not in vehicles:
            raise ValueError(f"{what} key {k!r} must be 'from->to' with known ids: {', '.join(vehicles)}")
        out[(parts[0], parts[1])] = float(v)
    return out



def _plain_numbers(cls, data: Any) -> Any:
    """Before validation: a boolean where a number belongs is a mistake (pydantic would read true as 1),
    and so is a magnitude beyond any physical value."""
    if isinstance(data, Mapping):
        for k, v in data.items():
            f = cls.model_fields.get(k)
            if f is not None and isinstance(v, bool) and "bool" not in str(f.annotation) and f.annotation is not Any:
                raise ValueError(f"{k}: expected a number, got {v!r}")
            try:
                x = float(v) if isinstance(v, (int, float, str)) and not isinstance(v, bool) else None
            except ValueError:
                x = None  # not a number: the field's own validation speaks
            if x is not None and abs(x) > MAX_MAGNITUDE:
                raise ValueError(f"{k}: {v!r} is beyond any physical value here (|x| <= {MAX_MAGNITUDE:g})")
    return data


class _Options(BaseModel):
    """Unknown keys forbidden, finite numbers only, no booleans or absurd magnitudes for numbers."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    @model_validator(mode="before")
    @classmethod
    def _plain(cls, data: Any) -> Any:
        return _plain_numbers(cls, data)


class Threat(_Options):
    """A circle the paths must keep out of (centre x_m, y_m and radius_m in m, local ENU)."""

    x_m: float
    y_m: float
    radius_m: Positive


class TopologyChange(_Options):
    """From t_s (s of simulated time) on, the communication graph is ``topology``."""

    t_s: float
    topology: Any

    @field_validator("topology")
    @classmethod
    def _topology(cls, v: Any) -> Any:
        return _topology_spec(v)


class ArrivalOptions(_Options):
    """Every option of the arrival planner (units in the names: _s seconds, _m metres, _mps m/s, _mps2 m/s^2)."""


    coordination: bool = Field(True, description="False = the baseline: each vehicle flies its own path at its own "
                                                 "initial speed and sends nothing")
    topology: Any = Field("complete", description="who hears whom: complete | ring (i hears i-1) | bidirectional_ring | "
                                                  "line (i hears i-1, the first is the root) | a list of [from, to] edges")
    topology_schedule: list[TopologyChange] = Field(
        default_factory=list, description="[{t_s, topology}, ...]: the graph from t_s on (a time-varying graph)")
    exchange: Literal["auto", "internal", "link"] = Field(
        "auto", description="how the agents' values travel: internal = the planner's own delay channel; link = the "
                            "world's link carries them (PlannerOutput.broadcast -> PlannerInput.messages); auto = link "
                            "when the world has one (PlannerSetup.link_available), else internal. 'link' in a world "
                            "without a link falls back to internal")
    delay_s: Any = Field(0.0, description="communication delay (s, >= 0): one number for every edge, or "
                                          "{'from->to': s}; over the link a message's total delay is at least this")
    delay_jitter_s: NonNegative = Field(0.0, description="extra uniform [0, jitter] delay per message (s, seeded)")
    message_loss: float = Field(0.0, ge=0.0, lt=1.0, description="probability a message is lost (seeded), in [0, 1)")
    gain: float = Field(1.0, gt=0.0, le=1.0, description="consensus gain, in (0, 1]")
    weights: dict[str, Positive] = Field(
        default_factory=dict, description="{'from->to': a_ij > 0}: how much a receiver trusts a sender (default 1)")
    delay_compensation: bool = Field(True, description="recover a neighbour's value from the message's send time "
                                                       "(else a delay biases the team later by that delay)")
    neighbour_timeout_s: NonNegative | None = Field(
        None, description="ignore neighbour values older than this (s); default 5 T_s + the largest delay")
    speed_min_mps: Positive | None = Field(
        None, description="lower end of the speed band (m/s); narrows VehicleLimits.v_min_mps, never widens it")
    speed_max_mps: Positive | None = Field(
        None, description="upper end of the speed band (m/s); narrows VehicleLimits.v_max_mps, never widens it")
    accel_min_mps2: Negative | None = Field(
        None, description="along-track deceleration limit (m/s^2, < 0); default -VehicleLimits.f_max_mps2")
    accel_max_mps2: Positive | None = Field(
        None, description="along-track acceleration limit (m/s^2, > 0); default VehicleLimits.f_max_mps2")
    lateral_accel_mps2: Positive | None = Field(
        None, description="lateral acceleration limit (m/s^2): turns are sized for 80 % of it, R = v^2 / (0.8 a); "
                          "default VehicleLimits.f_max_mps2")
    lengthening: Literal["auto", "loiter", "sturn", "none"] = Field(
        "auto", description="how an early vehicle lengthens its path: auto = loiter orbit when the extra length is at "
                            "least one orbit, else S-turns (or a dogleg); loiter; sturn; none")
    preferred_speed_mps: Positive | None = Field(
        None, description="speed a lengthened path is sized for (m/s, clipped to the band); default mid-band")
    lengthen_margin_mps: NonNegative | None = Field(
        None, description="lengthen when the needed speed is below v_min + this (m/s); default 10 % of the band")
    settle_tol_s: NonNegative = Field(
        2.0, description="lengthen (or shorten) only once the local disagreement is below this (s)")
    lengthen_min_early_s: NonNegative = Field(
        2.0, description="... and only when even v_min would arrive more than this early (s)")
    replan_deviation_m: Positive | None = Field(
        None, description="re-plan the path when the vehicle is more than this off it (m); default 2 R at v_max")
    threats: list[Threat] = Field(default_factory=list, description="[{x_m, y_m, radius_m}, ...] circles (m) the "
                                                                    "paths must avoid")
    threat_margin_m: NonNegative = Field(0.0, description="extra clearance around every threat (m)")
    report_noise_m: NonNegative = Field(
        0.0, description="std of each position report per axis (m); > 0 turns the information filter on")
    report_noise_mps: NonNegative | None = Field(
        None, description="std of each velocity report per axis (m/s); default report_noise_m / (10 s)")
    process_noise_mps2: NonNegative = Field(2.0, description="the filter's white-acceleration model (m/s^2 rms)")
    observers: Literal["in_neighbours", "none", "all"] = Field(
        "in_neighbours", description="who reports on a vehicle besides itself: in_neighbours | none | all")
    plan_speed_tol_mps: NonNegative | None = Field(
        5.0, description="plan from the speed the vehicle's current plan gives for now when the measured speed is "
                         "within this of it (m/s), else from the measured speed; None: always the measured speed")
    plan_dt_s: Positive | None = Field(None, description="sample spacing of the plans (s); default T_s")

    @field_validator("topology")
    @classmethod
    def _topology(cls, v: Any) -> Any:
        return _topology_spec(v)

    @field_validator("delay_s")
    @classmethod
    def _delay(cls, v: Any) -> Any:
        if isinstance(v, bool) or not isinstance(v, (int, float, Mapping)):
            raise ValueError(f"must be a number (s) or a mapping 'from->to': s, got {v!r}")
        if isinstance(v, Mapping):
            _edge_keys(v, "delay_s")
            out = {str(k): float(d) for k, d in v.items()}
            if not all(0 <= d <= MAX_DELAY_S for d in out.values()):  # NaN fails too
                raise ValueError(f"delays must be in 0..{MAX_DELAY_S:g} s")
            return out
        if not 0 <= v <= MAX_DELAY_S:
            raise ValueError(f"delays must be in 0..{MAX_DELAY_S:g} s")
        return float(v)

    @field_validator("weights")
    @classmethod
    def _weights(cls, v: dict[str, float]) -> dict[str, float]:
        _edge_keys(v, "weights")
        return v

    @model_validator(mode="after")
    def _consistent(self, info: ValidationInfo) -> ArrivalOptions:
        if self.report_noise_m > 0 and self.report_noise_mps == 0:
            raise ValueError("report_noise_mps must be > 0 when report_noise_m > 0")
        vehicles = (info.context or {}).get("vehicles")
        if vehicles is not None:
            self.check_ids(tuple(vehicles))
        return self

    def check_ids(self, vehicles: Sequence[str]) -> None:
        """Raise ValueError when a topology edge, delay or weight names a vehicle not in ``vehicles``."""
        parse_topology(self.topology, vehicles)
        for item in self.topology_schedule:
            parse_topology(item.topology, vehicles)
        if isinstance(self.delay_s, Mapping):
            edge_map(self.delay_s, vehicles, "delay_s")
        edge_map(self.weights, vehicles, "weights")


def parse_options(options: Mapping[str, Any], vehicles: Sequence[str]) -> ArrivalOptions:
    """Validate ``options`` for these vehicles; a bad option is a one-line ValueError naming it."""
    from planners.contract import options_error

    try:
        return ArrivalOptions.model_validate(dict(options), context={"vehicles": tuple(vehicles)})
    except ValidationError as exc:
        raise ValueError(f"arrival planner: {options_error(ArrivalOptions, exc)}") from None
