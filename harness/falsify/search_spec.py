"""Typed, validated search files for ``harness falsify``: what is searched, against which requirement,
by which optimizer, at what budget.

A search YAML loads into :class:`Search` (pydantic, unknown keys rejected) and then into a
:class:`SearchPlan`: the base scenario (a file relative to the search file, or a campaign generator),
fixed overrides (``set``), the world searched, the space (scenario key paths with bounds: continuous
``{uniform: [lo, hi]}``, integer ``{integer: [lo, hi]}``, categorical ``{choice: [...]}``), the adversary
(harness/falsify/adversary.py), the requirement (harness/falsify/requirements.py), the optimizer and its
seed, and the budget. The base scenario is validated with the search's corners (every bound of every
dimension and every choice) before anything runs, so a bad bound is a one-line error (exit 2), not a
failed evaluation an hour in.
"""
from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from harness.campaigns.spec import CampaignError, Generator, canonical, derive_seed, load_base, override_text


class FalsifyError(CampaignError):
    """A bad search file or output directory: one line, ready to print (exit 2)."""


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class Uniform(_Strict):
    """A continuous dimension: values in [lo, hi]."""

    uniform: tuple[float, float]

    @model_validator(mode="after")
    def _ordered(self) -> Uniform:
        if not self.uniform[0] < self.uniform[1]:
            raise ValueError(f"uniform: [lo, hi] needs lo < hi, got {list(self.uniform)}")
        return self


class Integer(_Strict):
    """An integer dimension: whole values in [lo, hi], both included."""

    integer: tuple[int, int]

    @model_validator(mode="after")
    def _ordered(self) -> Integer:
        if not self.integer[0] < self.integer[1]:
            raise ValueError(f"integer: [lo, hi] needs lo < hi, got {list(self.integer)}")
        return self


class Choice(_Strict):
    """A categorical dimension: one of the listed values."""

    choice: list[Any] = Field(min_length=2, max_length=1000)

    @model_validator(mode="after")
    def _distinct(self) -> Choice:
        if len({canonical(x) for x in self.choice}) != len(self.choice):
            raise ValueError("choice: the values must differ")
        return self


Dimension = Uniform | Integer | Choice


class TwinDisturbance(_Strict):
    """The linear twin's disturbance sequence, chosen per planner step and axis inside [-B, B] (m/s^2).

    bound_mps2: B; None = the airframes' F_w (the smallest of the aircraft's profiles), whatever the
    planner assumes. hold_steps: each chosen value is held this many planner steps (fewer dimensions).
    steps: adversarial steps from t = 0 (None: the whole duration); later steps have no disturbance.
    aircraft: the aircraft disturbed (None: all). frame: the chosen components' axes: 'nearest' (per
    axis, + pushes towards the nearest other aircraft, so all +1 is mode worst_case's vertex sequence) or
    'enu' (east, north)."""

    kind: Literal["twin_disturbance"]
    frame: Literal["nearest", "enu"] = "nearest"
    bound_mps2: float | None = Field(default=None, ge=0, le=100)
    hold_steps: int = Field(default=1, ge=1, le=1000)
    steps: int | None = Field(default=None, ge=1, le=10_000)
    aircraft: list[str] | None = Field(default=None, min_length=1)


class Gusts(_Strict):
    """Discrete 1-cosine gusts in the JSBSim world (JSBSim's own cosine gust), ``per_aircraft`` on each
    aircraft listed (None: all), each with its onset (s), direction the gust blows from (deg, clockwise
    from north, horizontal), amplitude (m/s) and ramp length (s: the rise to the amplitude and the fall
    back each take it) chosen inside the envelope given here."""

    kind: Literal["gusts"]
    per_aircraft: int = Field(default=1, ge=1, le=8)
    aircraft: list[str] | None = Field(default=None, min_length=1)
    amplitude_mps: tuple[float, float] = (0.0, 5.0)
    length_s: tuple[float, float] = (2.0, 15.0)
    onset_s: tuple[float, float] | None = None  # None: [0, the scenario's duration]
    direction_deg: tuple[float, float] = (0.0, 360.0)

    @model_validator(mode="after")
    def _envelope(self) -> Gusts:
        for name in ("amplitude_mps", "length_s", "onset_s", "direction_deg"):
            lo_hi = getattr(self, name)
            if lo_hi is not None and not (0 <= lo_hi[0] <= lo_hi[1]):
                raise ValueError(f"{name}: [lo, hi] needs 0 <= lo <= hi, got {list(lo_hi)}")
        if self.amplitude_mps[1] > 60:
            raise ValueError(f"amplitude_mps: at most 60 m/s, got {self.amplitude_mps[1]:g}")
        if self.length_s[0] <= 0:
            raise ValueError(f"length_s: the ramp needs a length > 0 s, got {self.length_s[0]:g}")
        return self


Adversary = Annotated[TwinDisturbance | Gusts, Field(discriminator="kind")]

BUILTINS = ("separation", "assumption", "arrival_spread")


class Requirement(_Strict):
    """What must hold; its robustness is minimised (negative = falsified). Either a built-in or an STL
    formula over the run's signals (harness/falsify/requirements.py)."""

    builtin: Literal["separation", "assumption", "arrival_spread"] | None = None
    stl: str | None = Field(default=None, min_length=1, max_length=4000)
    max_spread_s: float = Field(default=30.0, gt=0)  # arrival_spread: the spread allowed (s)

    @model_validator(mode="after")
    def _one(self) -> Requirement:
        if (self.builtin is None) == (self.stl is None):
            raise ValueError(f"give exactly one of builtin ({', '.join(BUILTINS)}) or stl")
        return self


class OptimizerSpec(_Strict):
    """name: a nevergrad optimizer (NGOpt, CMA, TwoPointsDE, PSO, ... any of ng.optimizers.registry) or
    'random' (uniform random search, the baseline). batch: evaluations asked at once and flown side by
    side (fixed here, not by the executor, so the search is the same on any machine)."""

    name: str = Field(default="NGOpt", min_length=1, max_length=100)
    batch: int = Field(default=2, ge=1, le=256)


class Search(_Strict):
    name: str = Field(min_length=1, max_length=64, pattern=r"^[A-Za-z0-9_.+-]+$")
    description: str = ""
    base: str | Generator
    set: dict[str, Any] = {}
    world: Literal["linear", "jsbsim"] = "linear"
    seed: int = Field(default=0, ge=0)
    # common: every evaluation flies one scenario seed derived from seed; independent: each its own,
    # derived from its key; scenario: the base scenario's own seed (search the scenario as shipped)
    seed_pairing: Literal["common", "independent", "scenario"] = "common"
    space: dict[str, Dimension] = {}
    adversary: Adversary | None = None
    requirement: Requirement = Requirement(builtin="separation")
    optimizer: OptimizerSpec = OptimizerSpec()
    budget: int = Field(default=100, ge=1, le=1_000_000)
    baseline: Literal["random", "none"] = "none"

    @model_validator(mode="after")
    def _consistent(self) -> Search:
        both = sorted(set(self.space) & set(self.set))
        if both:
            raise ValueError(f"{both[0]!r} is both in space and in set")
        for k in (*self.space, *self.set):
            if k == "seed" or k.startswith("seed."):
                raise ValueError("seed is not searched: evaluations' seeds come from seed and seed_pairing")
            if k.startswith("generator.") and not isinstance(self.base, Generator):
                raise ValueError("'generator.*' keys need a generator base")
        if isinstance(self.adversary, TwinDisturbance) and self.world != "linear":
            raise ValueError("adversary twin_disturbance flies in world: linear")
        if isinstance(self.adversary, Gusts) and self.world != "jsbsim":
            raise ValueError("adversary gusts flies in world: jsbsim")
        if not self.space and self.adversary is None:
            raise ValueError("nothing to search: give a space, an adversary or both")
        return self


@dataclass(frozen=True)
class SearchPlan:
    """A loaded search: the model, its file, the raw base scenario (None for a generator) and the
    modules trusted for planner code."""

    search: Search
    source: Path
    base_raw: dict | None
    trusted_planners: tuple[str, ...] = ()

    @property
    def generator(self) -> Generator | None:
        b = self.search.base
        return b if isinstance(b, Generator) else None

    def scenario_seed(self, key: str) -> int:
        """The scenario seed of the evaluation ``key`` (common: one for all, as campaigns' common pairing)."""
        pairing = self.search.seed_pairing
        if pairing == "scenario" and self.base_raw is not None and isinstance(self.base_raw.get("seed", 0), int):
            return int(self.base_raw.get("seed", 0))
        return derive_seed(self.search.seed, key if pairing == "independent" else "scenario")

    def fixed_overrides(self) -> list[str]:
        return [override_text(k, v) for k, v in self.search.set.items() if not k.startswith("generator.")]

    def fingerprint(self, budget: int) -> str:
        """What fixes the search's points and results (12 hex; the budget too: an optimizer such as NGOpt
        chooses its algorithm by it): resume refuses to mix."""
        s = self.search
        blob = {"budget": budget, "baseline": s.baseline, "base": self.base_raw, "gen": self.generator.model_dump() if self.generator else None,
                "set": s.set, "world": s.world, "seed": s.seed, "pairing": s.seed_pairing,
                "space": {k: v.model_dump() for k, v in s.space.items()},
                "adversary": s.adversary.model_dump() if s.adversary else None,
                "requirement": s.requirement.model_dump(), "optimizer": s.optimizer.model_dump()}
        return hashlib.sha256(json.dumps(blob, sort_keys=True, default=str).encode()).hexdigest()[:12]


_HINT = "a {uniform: [lo, hi]}, {integer: [lo, hi]} or {choice: [a, b, ...]}"


def _format_error(path: Path, err: ValidationError) -> str:
    errs = err.errors()
    real = [e for e in errs if not e["type"].endswith("_type") and e["type"] not in ("model_type", "dict_type",
                                                                                       "union_tag_invalid")]
    e = (real or errs)[0]
    tags = ("Uniform", "Integer", "Choice", "str", "Generator", "twin_disturbance", "gusts", "function-")
    loc = ".".join(str(p) for p in e["loc"] if not str(p).startswith(tags))
    msg = e["msg"].removeprefix("Value error, ")
    if e["type"] == "extra_forbidden" and len(e["loc"]) == 1:
        msg = f"unknown key; allowed: {', '.join(Search.model_fields)}"
    elif e["type"] == "extra_forbidden":
        msg = "unknown key"
    elif e["type"] in ("union_tag_invalid", "union_tag_not_found"):
        msg = "adversary.kind: allowed: twin_disturbance, gusts"
    elif not real and str(e["loc"][0]) == "space":
        msg = f"expected {_HINT}"
    return f"{path}: {loc + ': ' if loc else ''}{msg}"


def parse(data: Any, source: Path) -> Search:
    if not isinstance(data, dict):
        raise FalsifyError(f"{source}: top level must be a mapping with keys: {', '.join(Search.model_fields)}")
    try:
        return Search.model_validate(data)
    except ValidationError as exc:
        raise FalsifyError(_format_error(source, exc)) from None


def corner_points(s: Search) -> list[dict[str, Any]]:
    """Points that together reach every bound of every dimension and every choice (for validation)."""
    n = max([2] + [len(d.choice) for d in s.space.values() if isinstance(d, Choice)])
    out = []
    for i in range(n):
        pt: dict[str, Any] = {}
        for k, d in s.space.items():
            if isinstance(d, Uniform):
                pt[k] = float(d.uniform[i % 2])
            elif isinstance(d, Integer):
                pt[k] = int(d.integer[i % 2])
            else:
                pt[k] = d.choice[i % len(d.choice)]
        out.append(pt)
    return out


def load(path: str | Path, trusted_planners: tuple[str, ...] = ()) -> SearchPlan:
    """Load and validate a search file; the base scenario is built at the corners of the space and with
    the adversary's largest point. Raises FalsifyError or ScenarioError (one line) on bad input."""
    from harness.scenario.yaml_input import read

    src = Path(path)
    s = parse(read(src, "search", FalsifyError), src)
    base_raw = load_base(s.base, src, FalsifyError, "search")
    plan = SearchPlan(s, src, base_raw, tuple(trusted_planners))
    from harness.falsify.adversary import adversary_for
    from harness.falsify.requirements import check_requirement

    base_scn = build(plan, {}, None, "check", f"{src}: base")
    adv = adversary_for(plan, base_scn)  # checks the adversary against the scenario (aircraft, bounds)
    for i, pt in enumerate(corner_points(s)):
        scn = build(plan, pt, adv.extreme_point() if adv else None, "check", f"{src}: space corner {i}")
        check_requirement(s.requirement, scn, f"{src}: requirement")
    return plan


def point_overrides(plan: SearchPlan, point: dict[str, Any], adversary_overrides: list[str] | None,
                    key: str) -> tuple[list[str], dict[str, Any]]:
    """(the ``--set`` overrides of one evaluation, its generator parameters): fixed set, space point,
    adversary, and its seed."""
    items = list(plan.search.set.items()) + list(point.items())
    gen = {k.removeprefix("generator."): v for k, v in items if k.startswith("generator.")}
    ovs = [override_text(k, v) for k, v in items if not k.startswith("generator.")]
    return ovs + list(adversary_overrides or []) + [f"seed={plan.scenario_seed(key)}"], gen


def build(plan: SearchPlan, point: dict[str, Any], adversary_overrides: list[str] | None, key: str, source: str):
    """The validated Scenario of one evaluation (ScenarioError, one line, when a point makes it invalid)."""
    from harness.campaigns.spec import RunSpec, build_scenario

    ovs, gen = point_overrides(plan, point, adversary_overrides, key)
    run = RunSpec(key, dict(point), plan.scenario_seed(key), tuple(ovs), gen)
    return build_scenario(plan.base_raw, plan.generator, run, source, plan.trusted_planners)
