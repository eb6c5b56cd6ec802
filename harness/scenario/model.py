"""Typed, validated scenarios.

A scenario YAML loads into :class:`Scenario` (pydantic, unknown keys rejected). Command-line overrides
(``--set planner.T_s=3``) apply on top before validation. Errors become :class:`ScenarioError` with a
one-line message naming the file, the key path and the allowed values.

Frame: local ENU (x east, y north, z up) in metres about the geodetic ``origin``; altitudes are metres
above mean sea level; headings are degrees clockwise from north; speeds m/s.
"""
from __future__ import annotations

import copy
from pathlib import Path
from typing import Any, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, PrivateAttr, ValidationError, field_validator, model_validator

from harness.scenario.yaml_input import YamlError


class ScenarioError(ValueError):
    """A bad scenario: the message is one line, ready to print."""


def _numeric(annotation) -> bool:
    import typing

    args = typing.get_args(annotation)
    return annotation in (int, float) or any(a in (int, float) for a in args)


class _Strict(BaseModel):
    # Finite numbers only: NaN and inf pass every comparison-based check and then fly.
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    @model_validator(mode="before")
    @classmethod
    def _no_booleans_for_numbers(cls, data):
        # pydantic would read `true` as 1: a boolean where a number belongs is a mistake, not a value.
        if isinstance(data, dict):
            for k, v in data.items():
                f = cls.model_fields.get(k)
                if f is not None and isinstance(v, bool) and _numeric(f.annotation):
                    raise ValueError(f"{k}: expected a number, got {v!r}")
        return data


# Physical ranges, generous but finite: a value beyond them is a typo, not a scenario.
MAX_RANGE_M = 2_000_000.0  # local-frame coordinates (m): routes of hundreds of km
MAX_AIRCRAFT = 64
LABEL = r"^[A-Za-z0-9_.+-]+$"


class Origin(_Strict):
    """Geodetic origin of the local ENU frame."""

    lat_deg: float = Field(ge=-89, le=89)
    lon_deg: float = Field(ge=-180, le=180)
    alt_m: float = Field(default=0.0, ge=-500, le=9000)  # ground elevation, m MSL (terrain is flat at this height)


class XY(_Strict):
    """A point in the local frame (m)."""

    x_m: float = Field(ge=-MAX_RANGE_M, le=MAX_RANGE_M)
    y_m: float = Field(ge=-MAX_RANGE_M, le=MAX_RANGE_M)


class GoalChange(_Strict):
    """Move a vehicle's goal in flight at time t_s (s): only that vehicle re-plans."""

    t_s: float = Field(ge=0, le=86400)
    x_m: float = Field(ge=-MAX_RANGE_M, le=MAX_RANGE_M)
    y_m: float = Field(ge=-MAX_RANGE_M, le=MAX_RANGE_M)


class Waypoint(_Strict):
    """A route point in the local frame (m); alt_m (m MSL) and t_s (s, a time to be there) are optional."""

    x_m: float = Field(ge=-MAX_RANGE_M, le=MAX_RANGE_M)
    y_m: float = Field(ge=-MAX_RANGE_M, le=MAX_RANGE_M)
    alt_m: float | None = Field(default=None, gt=0, le=20000)
    t_s: float | None = Field(default=None, ge=0, le=86400)


class AircraftSpec(_Strict):
    id: str = Field(min_length=1, max_length=16, pattern=LABEL)  # letters, digits, _ . + -
    profile: str = Field(default="c172p", min_length=1, max_length=256)  # aircraft/profiles/<profile>.yaml, or a path
    start: XY
    heading_deg: float = Field(default=0.0, ge=-360, le=360)  # initial heading, clockwise from north
    speed_mps: float | None = Field(default=None, gt=0, le=600)  # initial true airspeed; None = the profile's cruise
    altitude_m: float = Field(default=1000.0, gt=0, le=20000)  # assigned altitude, m MSL
    # The goal, or a route whose last waypoint is the goal (a goal alone means the direct route).
    goal: XY
    route: list[Waypoint] = Field(default=[], max_length=1000)
    goal_changes: list[GoalChange] = Field(default=[], max_length=100)
    join_s: float = Field(default=0.0, ge=0, le=86400)  # time the vehicle enters the problem
    drop_out_s: float | None = Field(default=None, ge=0, le=86400)  # time the vehicle leaves the problem

    @field_validator("profile")
    @classmethod
    def _known_profile(cls, v: str) -> str:
        # A name must be a packaged profile (a path is read, and checked, when the profiles are loaded).
        if Path(v).suffix in (".yaml", ".yml") or Path(v).parent != Path("."):
            return v
        from aircraft.profile import available_profiles

        if v not in available_profiles():
            raise ValueError(f"unknown profile {v!r}; allowed: {', '.join(available_profiles())} or a path to a .yaml")
        return v

    @model_validator(mode="before")
    @classmethod
    def _goal_from_route(cls, data):
        if isinstance(data, dict) and data.get("route") and isinstance(data["route"], list):
            last = data["route"][-1]
            if isinstance(last, dict) and "x_m" in last and "y_m" in last:
                goal = {"x_m": last["x_m"], "y_m": last["y_m"]}
                if data.get("goal") is None:
                    data = {**data, "goal": goal}
                elif isinstance(data["goal"], dict) and (data["goal"].get("x_m"), data["goal"].get("y_m")) != (goal["x_m"], goal["y_m"]):
                    raise ValueError("goal must be the route's last waypoint (or leave goal out)")
        return data

    @model_validator(mode="after")
    def _drop_after_join(self) -> AircraftSpec:
        if self.drop_out_s is not None and self.drop_out_s <= self.join_s:
            raise ValueError(f"drop_out_s={self.drop_out_s:g} must be after join_s={self.join_s:g}")
        return self


class PlannerSpec(_Strict):
    name: str = "dmpc"  # dmpc | centralized | arrival | package.module:Class
    T_s: float = Field(default=5.0, gt=0, le=600)  # planner step (s)
    horizon: int = Field(default=15, ge=2, le=200)
    separation_L_m: float = Field(default=500.0, gt=0, le=100_000)  # inf-norm separation L (m)
    goal_tolerance_m: float = Field(default=300.0, gt=0, le=100_000)  # terminal box half-width G (m)
    order: list[str] | str = "scenario"  # DMPC sub-problem order: scenario | random | a list of every id
    # Wall-clock limit per sub-problem (s), applied only under --realtime (paced to the wall clock);
    # otherwise solves are bounded by the planner's deterministic work budgets (planner.options), so a
    # seed gives the same result on a quiet or a loaded machine.
    time_limit_s: float = Field(default=2.0, gt=0, le=3600)
    mip_rel_gap: float = Field(default=0.05, ge=0, le=1)
    # The disturbance bound F_w (m/s^2, per axis) the planner is designed with, for every aircraft; None:
    # each profile's calibrated f_w_mps2. A larger bound buys the guarantee in rougher air (the profiles'
    # calibration gives the figure per turbulence severity) at the price of the 3 sqrt2 F_w force margin.
    # 0 is the nominal MPC: no robust margins (the linear twin then flies no disturbance unless
    # simulation.linear_disturbance.bound_mps2 gives the world one of its own).
    disturbance_bound_mps2: float | None = Field(default=None, ge=0, le=100)
    # Planner-specific, validated by the planner's own Options model when the scenario is loaded; the
    # resolved scenario holds every default.
    options: dict[str, Any] = {}
    # A planner class handed over in code (harness.run(..., planner=MyPlanner)) rather than named: it is not
    # data, so it is neither dumped nor read back; ``name`` then only labels it.
    _cls: type | None = PrivateAttr(default=None)

    def planner_class(self) -> type:
        """The planner's class: the one handed over in code, else the one ``name`` resolves to."""
        from planners.contract import resolve_planner

        return self._cls if self._cls is not None else resolve_planner(self.name)

    def with_class(self, cls: type) -> PlannerSpec:
        """This spec flying ``cls`` (labelled by its import path)."""
        spec = self.model_copy(update={"name": f"{cls.__module__}:{cls.__qualname__}"})
        spec._cls = cls
        return spec

    @field_validator("order")
    @classmethod
    def _order_kind(cls, v):
        if isinstance(v, str) and v not in ("scenario", "random"):
            raise ValueError(f"bad value {v!r}; allowed: 'scenario', 'random' or a list of every aircraft id")
        return v


class Wind(_Strict):
    north_mps: float = Field(default=0.0, ge=-60, le=60)  # wind blowing *towards* north (JSBSim convention), m/s
    east_mps: float = Field(default=0.0, ge=-60, le=60)
    down_mps: float = Field(default=0.0, ge=-20, le=20)


class Gust(_Strict):
    """A discrete 1-cosine gust on one aircraft in the JSBSim world (horizontal): from onset_s (s) the
    air's speed towards from_deg + 180 rises as amplitude/2 (1 - cos(pi tau / length_s)) to amplitude_mps
    (m/s) over length_s and falls back over length_s again (the CS-25.341 shape, of gradient length
    length_s times the airspeed); on top of the steady wind and the turbulence, unknown to the autopilot."""

    aircraft: str = Field(min_length=1, max_length=16, pattern=LABEL)
    onset_s: float = Field(ge=0, le=86400)
    from_deg: float = Field(default=0.0, ge=0, le=360)  # the direction it blows from, clockwise from north
    amplitude_mps: float = Field(ge=0, le=60)
    length_s: float = Field(gt=0, le=600)


class Turbulence(_Strict):
    severity: int = Field(default=0, ge=0, le=7)  # MIL-SPEC Dryden severity (0 = off)
    windspeed_20ft_mps: float = Field(default=0.0, ge=0, le=60)
    gusts: list[Gust] = Field(default=[], max_length=256)  # discrete gusts, what an adversary chooses


class LinearDisturbance(_Strict):
    """The linear twin's disturbance: per-axis bound is `fraction` times the world's bound, which is
    `bound_mps2` (m/s^2) for every aircraft when set, else each vehicle's F_w as the planner assumes it.

    mode 'sequence' flies `sequence`: per aircraft id, one (x, y) pair per planner step k (from t = 0),
    each component a fraction in [-1, 1] of the bound (along sequence_frame's axes); no disturbance past
    the sequence's end (and for an aircraft not listed). It is what an adversary (``harness falsify``)
    chooses."""

    mode: Literal["random", "worst_case", "none", "sequence"] = "random"
    fraction: float = Field(default=1.0, ge=0, le=100)
    # The world's own bound: a planner that assumes less than the air does can be flown (and searched)
    bound_mps2: float | None = Field(default=None, ge=0, le=100)
    sequence: dict[str, list[tuple[float, float]]] = Field(default={}, max_length=MAX_AIRCRAFT)
    # the sequence's axes: east and north, or per axis towards the nearest other aircraft (+1: the vertex
    # worst_case would take)
    sequence_frame: Literal["enu", "nearest"] = "enu"

    @field_validator("sequence")
    @classmethod
    def _fractions(cls, v):
        for vid, rows in v.items():
            for k, row in enumerate(rows):
                if not all(-1.0 <= x <= 1.0 for x in row):
                    raise ValueError(f"{vid}.{k}: {list(row)}: each component is a fraction of the bound in [-1, 1]")
        return v


class Simulation(_Strict):
    duration_s: float = Field(default=600.0, gt=0, le=86400)  # upper bound; the run ends when all have arrived
    fdm_hz: float = Field(default=120.0, ge=10, le=1000)
    autopilot_hz: float = Field(default=40.0, gt=0, le=1000)
    truth_hz: float = Field(default=10.0, ge=10)  # the separation analysis assumes >= 10 Hz
    # JSBSim world: seconds each aircraft flies straight and level on its own autopilot before t = 0, so
    # that the autopilot's integrators and filters are in steady state when the planner takes over
    settle_s: float = Field(default=0.0, ge=0, le=600)
    wind: Wind = Wind()
    turbulence: Turbulence = Turbulence()
    linear_disturbance: LinearDisturbance = LinearDisturbance()


class LinkRates(_Strict):
    """Telemetry rates (Hz) a vehicle sends; defaults are a PX4 'normal' GCS link."""

    heartbeat_hz: float = Field(default=1.0, ge=0, le=1000)
    sys_status_hz: float = Field(default=1.0, ge=0, le=1000)
    global_position_int_hz: float = Field(default=5.0, ge=0, le=1000)
    local_position_ned_hz: float = Field(default=5.0, ge=0, le=1000)
    attitude_hz: float = Field(default=10.0, ge=0, le=1000)
    vfr_hud_hz: float = Field(default=4.0, ge=0, le=1000)


class Impairments(_Strict):
    latency_s: float = Field(default=0.0, ge=0, le=60)
    jitter_s: float = Field(default=0.0, ge=0, le=60)
    loss: float = Field(default=0.0, ge=0, le=1)
    reorder: float = Field(default=0.0, ge=0, le=1)
    duplicate: float = Field(default=0.0, ge=0, le=1)
    corrupt: float = Field(default=0.0, ge=0, le=1)


class Signing(_Strict):
    key_hex: str | None = Field(default=None, max_length=64)  # 64 hex characters (32-byte MAVLink 2 secret key)
    key_file: str | None = Field(default=None, max_length=4096)  # a file holding the key (hex)


class Watcher(_Strict):
    """Third-party ground stations on the live mirror (harness/link/watcher_port.py): their queries are
    always answered; what would change the flight only with ``control``."""

    # accept a watcher's changes of what the flight depends on (the rates the planner reads); each one is
    # logged in the report and the tlog, and the run is then not reproducible from its seed
    control: bool = False
    # the ground-station telemetry (GPS_RAW_INT, HOME_POSITION, ...) on each aircraft's watcher port;
    # None: only when a mirror is configured
    telemetry: bool | None = None
    # udpout:HOST:PORT: besides the fleet's mirror, aircraft i alone on PORT + i (as SITL instances offer
    # one port each), for ground stations that attach to a single vehicle
    ports: str | None = Field(default=None, max_length=300)


class Link(_Strict):
    enabled: bool = True
    # The harness's own ground station. Not 255: MAVProxy and QGroundControl use 255, and a ground station
    # watching the mirror must not look like the one that commands the aircraft.
    gcs_system_id: int = Field(default=245, ge=1, le=255)
    first_system_id: int = Field(default=1, ge=1, le=250)
    rates: LinkRates = LinkRates()
    impairments: Impairments = Impairments()
    signing: Signing = Signing()
    mirror: str | None = Field(default=None, max_length=300)  # e.g. udpout:127.0.0.1:14550
    realtime: bool = False
    watcher: Watcher = Watcher()


class Analysis(_Strict):
    """How the harness judges a run besides the planner's own metric."""

    # Vertical separation H (m): a loss of separation as air traffic control counts it is horizontal
    # distance < L and vertical < H. 300 m is the 1000 ft step of metric flight levels.
    vertical_separation_m: float = Field(default=300.0, gt=0)
    # Fly the linear twin again with the disturbance bound that covers the JSBSim run (report.json's
    # worlds.jsbsim.counterfactual): would this run have been guaranteed, and at what cost?
    counterfactual: bool = True


class Outputs(_Strict):
    dir: str = Field(default="runs", min_length=1, max_length=1024)
    recording: bool = True
    tlog: bool = True
    plots: bool = True


class Scenario(_Strict):
    name: str = Field(min_length=1, max_length=64, pattern=LABEL)  # a label (letters, digits, _ . + -), not a path
    description: str = Field(default="", max_length=10_000)
    seed: int = Field(default=0, ge=0, lt=2**63, strict=True)
    origin: Origin
    aircraft: list[AircraftSpec] = Field(min_length=1, max_length=MAX_AIRCRAFT)
    planner: PlannerSpec = PlannerSpec()
    simulation: Simulation = Simulation()
    link: Link = Link()
    analysis: Analysis = Analysis()
    outputs: Outputs = Outputs()

    @field_validator("aircraft")
    @classmethod
    def _unique_ids(cls, v: list[AircraftSpec]) -> list[AircraftSpec]:
        ids = [a.id for a in v]
        dup = sorted({i for i in ids if ids.count(i) > 1})
        if dup:
            raise ValueError(f"duplicate aircraft ids: {', '.join(dup)}")
        return v

    @model_validator(mode="after")
    def _check_rates_and_order(self) -> Scenario:
        sim = self.simulation
        # Rates must divide: each slower loop runs on an exact FDM tick (no drifting phase).
        for name, hz in (("autopilot_hz", sim.autopilot_hz), ("truth_hz", sim.truth_hz)):
            ratio = sim.fdm_hz / hz
            if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
                raise ValueError(
                    f"simulation.{name}={hz:g} does not divide simulation.fdm_hz={sim.fdm_hz:g}"
                )
        steps = self.planner.T_s * sim.fdm_hz
        if abs(steps - round(steps)) > 1e-6:
            raise ValueError(f"planner.T_s={self.planner.T_s:g} is not a whole number of FDM ticks")
        for a in self.aircraft:
            if a.altitude_m <= self.origin.alt_m:
                raise ValueError(f"aircraft {a.id}: altitude_m={a.altitude_m:g} is not above the ground "
                                 f"(origin.alt_m={self.origin.alt_m:g})")
        starts = [(a.id, a.start.x_m, a.start.y_m, a.altitude_m) for a in self.aircraft]
        for i, (ia, xa, ya, za) in enumerate(starts):
            for ib, xb, yb, zb in starts[i + 1:]:
                if max(abs(xa - xb), abs(ya - yb)) < 1.0 and abs(za - zb) < 1.0:
                    raise ValueError(f"aircraft {ia} and {ib} start at the same point")
        for name, hz in (("autopilot_hz", sim.autopilot_hz), ("truth_hz", sim.truth_hz)):
            if hz > sim.fdm_hz:
                raise ValueError(f"simulation.{name}={hz:g} exceeds simulation.fdm_hz={sim.fdm_hz:g}")
        if isinstance(self.planner.order, list):
            ids = {a.id for a in self.aircraft}
            if set(self.planner.order) != ids or len(self.planner.order) != len(ids):
                raise ValueError(
                    f"planner.order must list every aircraft id once; allowed: {', '.join(sorted(ids))}"
                )
        return self

    @model_validator(mode="after")
    def _check_disturbance_sequence(self) -> Scenario:
        ld = self.simulation.linear_disturbance
        unknown = sorted(set(ld.sequence) - set(self.ordered_ids()))
        if unknown:
            raise ValueError(f"simulation.linear_disturbance.sequence: unknown aircraft {unknown[0]!r}; "
                             f"allowed: {', '.join(self.ordered_ids())}")
        if ld.sequence and ld.mode != "sequence":
            raise ValueError("simulation.linear_disturbance.sequence is flown only with mode: sequence")
        for i, g in enumerate(self.simulation.turbulence.gusts):
            if g.aircraft not in self.ordered_ids():
                raise ValueError(f"simulation.turbulence.gusts.{i}.aircraft: unknown aircraft {g.aircraft!r}; "
                                 f"allowed: {', '.join(self.ordered_ids())}")
        return self

    def ordered_ids(self) -> tuple[str, ...]:
        return tuple(a.id for a in self.aircraft)


def _set_path(data: dict, dotted: str, value: Any) -> None:
    """Apply one override ``a.b.0.c=value``; list indices are integers."""
    keys = dotted.split(".")
    node: Any = data
    for _i, k in enumerate(keys[:-1]):
        if isinstance(node, list):
            node = node[int(k)]
        else:
            node = node.setdefault(k, {})
    last = keys[-1]
    if isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value


def yaml_loads(text: str):
    from harness.scenario.yaml_input import loads

    return loads(text)


def apply_overrides(data: dict, overrides: list[str], source: str = "--set") -> dict:
    """Overrides ``key.path=value`` (value parsed as YAML) applied to a copy of the raw scenario."""
    out = copy.deepcopy(data)
    for ov in overrides:
        if "=" not in ov:
            raise ScenarioError(f"{source}: override {ov!r} must look like key.path=value")
        key, raw = ov.split("=", 1)
        try:
            value = yaml_loads(raw)
        except YamlError as exc:
            raise ScenarioError(f"{source}: override {ov!r}: value is not valid YAML ({exc})") from None
        try:
            _set_path(out, key.strip(), value)
        except (ValueError, IndexError, TypeError, AttributeError):
            raise ScenarioError(f"{source}: override {ov!r}: key path {key!r} does not exist") from None
    return out


MAX_ERRORS_SHOWN = 3  # on the one line of a bad scenario; the rest are counted


def _format_error(path: str, err: ValidationError) -> str:
    errors = err.errors()
    shown = "; ".join(_error_text(e) for e in errors[:MAX_ERRORS_SHOWN])
    extra = f" (and {len(errors) - MAX_ERRORS_SHOWN} more)" if len(errors) > MAX_ERRORS_SHOWN else ""
    return f"{path}: {shown}{extra}"


def _error_text(e: Any) -> str:
    """One pydantic error as 'key.path: what is wrong; allowed: ...'."""
    loc = ".".join(str(p) for p in e["loc"])
    msg = e["msg"]
    if e["type"] == "missing" and len(e["loc"]) == 3 and e["loc"][0] == "aircraft" and e["loc"][2] == "goal":
        msg = "missing: give goal: {x_m: ..., y_m: ...}, or a route (its last waypoint is the goal)"
    elif e["type"] == "missing":
        msg = "missing (required)"
    elif e["type"] == "extra_forbidden":
        parent_model = _model_at(Scenario, list(e["loc"][:-1]))
        allowed = ", ".join(parent_model.model_fields) if parent_model else "?"
        msg = f"unknown key; allowed: {allowed}"
    elif e["type"] == "literal_error":
        msg = f"bad value {e.get('input')!r}; {msg.lower()}"
    elif e["type"] == "string_pattern_mismatch":
        msg = f"bad value {e.get('input')!r}; allowed: letters, digits and _ . + - (a label, not a path)"
    elif e["type"] == "value_error":
        msg = msg.removeprefix("Value error, ")
    return f"{loc + ': ' if loc else ''}{msg}"


def _model_at(model: type[BaseModel], loc: list) -> type[BaseModel] | None:
    """The model class found by following a validation error's location."""
    import typing

    cur: Any = model
    for part in loc:
        if isinstance(part, int):
            continue
        if not (isinstance(cur, type) and issubclass(cur, BaseModel)) or part not in cur.model_fields:
            return None
        ann = cur.model_fields[part].annotation
        args = typing.get_args(ann)
        cur = next((a for a in (ann, *args) if isinstance(a, type) and issubclass(a, BaseModel)), ann)
    return cur if isinstance(cur, type) and issubclass(cur, BaseModel) else None


def load_raw(path: str | Path) -> dict:
    from harness.scenario.yaml_input import read

    p = Path(path)
    data = read(p, "scenario", ScenarioError, {"aircraft": MAX_AIRCRAFT})
    if not isinstance(data, dict):
        raise ScenarioError(f"{p}: top level must be a mapping with keys: {', '.join(Scenario.model_fields)}")
    return data


def parse(data: dict, source: str = "<scenario>") -> Scenario:
    try:
        return Scenario.model_validate(data)
    except ValidationError as exc:
        raise ScenarioError(_format_error(source, exc)) from None


def load(path: str | Path, overrides: list[str] | None = None, trusted_planners: tuple[str, ...] = ()) -> Scenario:
    """Load, override and validate a scenario file, planner options included (every default filled in);
    raises ScenarioError (one line) on bad input. trusted_planners: modules a ``module:Class`` planner
    name may import (the user's choice on the command line: a scenario file is data)."""
    data = load_raw(path)
    if overrides:
        data = apply_overrides(data, overrides)
    return resolve_planner_options(parse(data, str(path)), str(path), tuple(trusted_planners))


def resolve_planner_options(scn: Scenario, source: str = "<scenario>", trusted_planners: tuple[str, ...] = ()) -> Scenario:
    """The scenario with ``planner.options`` validated by the planner's Options model and every default
    filled in; ScenarioError naming the key and the allowed values otherwise."""
    from planners.contract import UnknownPlannerError, resolve_planner, validate_options

    try:
        cls = scn.planner._cls or resolve_planner(scn.planner.name, trusted_planners)
    except UnknownPlannerError as exc:
        raise ScenarioError(f"{source}: planner.name: {exc}") from None
    try:
        opts = validate_options(cls, scn.planner.options, scn.ordered_ids())
    except ValueError as exc:
        raise ScenarioError(f"{source}: planner.{exc}") from None
    return scn.model_copy(update={"planner": scn.planner.model_copy(update={"options": opts})})


def dump(scn: Scenario) -> str:
    """The fully resolved scenario as YAML (every default filled in): re-running it gives the same run."""
    return yaml.safe_dump(scn.model_dump(mode="json"), sort_keys=False)
