"""Typed, validated campaign files: a base scenario, seeds, axes and fixed overrides, expanded into runs.

A campaign YAML loads into :class:`Campaign` (pydantic, unknown keys rejected) and expands into a
:class:`CampaignPlan`: one :class:`RunSpec` per (axis-value combination, seed), each with a key that
names its directory, the scenario seed it flies and the ``--set`` overrides that make it. Every
combination's scenario is validated when the campaign is loaded, so a bad axis value is a one-line
error (exit 2) before any run starts, not a failed run an hour in.

Seeds: ``seeds: N`` flies N replicas whose scenario seeds are derived from the campaign ``seed`` and the
replica's key (sha256 -> numpy SeedSequence), so a run gives the same result wherever and in whatever
order it runs. With ``seed_pairing: common`` (the default) the derivation uses the replica part of the key
only: every axis value is flown on the same random instances (common random numbers), so a difference
between two severities is the severity's, not the draw's. ``independent`` derives from the whole key.
``seeds: [3, 7]`` flies exactly those scenario seeds, to reproduce runs made with ``harness run``.
"""
from __future__ import annotations

import hashlib
import itertools
import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
import yaml
from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    StrictInt,
    StrictStr,
    ValidationError,
    field_validator,
    model_validator,
)

from harness.scenario import model as scn_mod
from harness.scenario.model import ScenarioError
from harness.scenario.preflight import preflight
from harness.scenario.yaml_input import read
from harness.worlds import WORLD_CHOICES


class CampaignError(ScenarioError):
    """A bad campaign or output directory: the message is one line, ready to print (exit 2)."""


class _Strict(BaseModel):
    # Finite numbers only ({uniform: [-.inf, .inf]} would be drawn from), no unknown keys.
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


# A campaign bigger than this is refused before anything is expanded or written (--max-runs raises it).
MAX_RUNS = 100_000


class Uniform(_Strict):
    """A continuous axis for random sampling: values drawn uniformly from [lo, hi]."""

    uniform: tuple[float, float]

    @model_validator(mode="after")
    def _ordered(self) -> Uniform:
        if not self.uniform[0] <= self.uniform[1]:
            raise ValueError(f"uniform: [lo, hi] needs lo <= hi, got {list(self.uniform)}")
        return self


class Generator(_Strict):
    """A scenario made by a generator (harness/campaigns/generators.py) from its parameters and the run's
    seed instead of read from a file; axes may set its parameters as ``generator.<param>``."""

    generator: str
    params: dict[str, Any] = {}


class Campaign(_Strict):
    # a label (the sweep directory is named after it): printable, one line
    name: StrictStr = Field(min_length=1, max_length=200, pattern=r"^[^\x00-\x1f\x7f]+$")
    description: StrictStr = ""
    base: StrictStr | Generator  # scenario path, relative to the campaign file, or a generator
    seed: StrictInt = Field(default=0, ge=0)  # the campaign seed every run seed is derived from
    seeds: StrictInt | list[StrictInt] = 1  # replica count, or the exact scenario seeds to fly
    seed_pairing: Literal["common", "independent"] = "common"
    axes: dict[str, list[Any] | Uniform] = {}  # scenario key path -> values (grid product)
    sample: StrictInt | None = Field(default=None, ge=1)  # draw this many axis points at random instead of the grid
    set: dict[str, Any] = {}  # fixed overrides, key path -> value
    worlds: Literal["linear", "jsbsim", "both"] = "both"
    keep: Literal["full", "report"] = "report"  # full run directories, or report.json/report.md only

    @field_validator("seeds")
    @classmethod
    def _seeds(cls, v):
        if isinstance(v, int) and v < 1:
            raise ValueError("a count >= 1 or a list of seeds")
        if isinstance(v, list):
            if not v or any(s < 0 for s in v) or len(set(v)) != len(v):
                raise ValueError("a list of distinct seeds >= 0, at least one")
        return v

    @field_validator("axes")
    @classmethod
    def _axes(cls, v):
        for key, vals in v.items():
            if key == "seed" or key.startswith("seed."):
                raise ValueError("seed is not an axis: the runs' seeds come from 'seeds'")
            if isinstance(vals, list) and not vals:
                raise ValueError(f"axis {key!r} has no values")
            if isinstance(vals, list) and len({canonical(x) for x in vals}) != len(vals):
                raise ValueError(f"axis {key!r} repeats a value")
        return v

    @model_validator(mode="after")
    def _consistent(self) -> Campaign:
        both = sorted(set(self.axes) & set(self.set))
        if both:
            raise ValueError(f"{both[0]!r} is both an axis and in 'set'")
        if "seed" in self.set:
            raise ValueError("'set' may not fix seed: the runs' seeds come from 'seeds'")
        if self.sample is None and any(isinstance(v, Uniform) for v in self.axes.values()):
            raise ValueError("a uniform axis needs 'sample: COUNT' (a grid needs a list of values)")
        if not isinstance(self.base, Generator) and any(k.startswith("generator.") for k in (*self.axes, *self.set)):
            raise ValueError("'generator.*' keys need a generator base")
        return self


@dataclass(frozen=True)
class RunSpec:
    """One run: key (its directory name under runs/), axes (axis key path -> value), seed (the scenario
    seed it flies), overrides (``key.path=value`` strings, ``--set`` syntax: fixed set, then axes)."""

    key: str
    axes: dict[str, Any]
    seed: int
    overrides: tuple[str, ...]
    generator_params: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class CampaignPlan:
    """A loaded campaign: the model, its file, the raw base scenario (None for a generator), the runs in
    order, and the modules trusted for planner code (--trust-planner)."""

    campaign: Campaign
    source: Path
    base_raw: dict | None
    runs: tuple[RunSpec, ...]
    trusted_planners: tuple[str, ...] = ()

    @property
    def worlds(self) -> tuple[str, ...]:
        return WORLD_CHOICES[self.campaign.worlds]

    def base_path(self) -> Path | None:
        b = self.campaign.base
        return None if isinstance(b, Generator) else (self.source.parent / b)

    def task_hash(self, run: RunSpec) -> str:
        """What fixes a run's result: base, seed, overrides, generator, worlds and keep (12 hex)."""
        c = self.campaign
        blob = {"base": self.base_raw, "gen": c.base.model_dump() if isinstance(c.base, Generator) else None,
                "seed": run.seed, "overrides": list(run.overrides), "params": run.generator_params,
                "worlds": c.worlds, "keep": c.keep}
        return hashlib.sha256(json.dumps(blob, sort_keys=True, default=str).encode()).hexdigest()[:12]


def derive_seed(campaign_seed: int, seed_key: str) -> int:
    """A scenario seed (uint32) from the campaign seed and a key: the same anywhere, in any order."""
    digest = int.from_bytes(hashlib.sha256(seed_key.encode()).digest()[:16], "little")
    return int(np.random.SeedSequence([campaign_seed, digest]).generate_state(1, np.uint32)[0])


def canonical(x: Any) -> str:
    return json.dumps(x, sort_keys=True, default=str)


def override_text(path: str, value: Any) -> str:
    """``path=value`` with value as YAML that loads back to exactly value (what --set would take)."""
    text = yaml.safe_dump(value, default_flow_style=True, width=10**9).strip()
    text = text.removesuffix("...").strip()
    if yaml.safe_load(text) != value:
        raise CampaignError(f"{path}: value {value!r} does not survive a YAML round trip")
    return f"{path}={text}"


def _key_value(v: Any, index: int) -> str:
    """A value as it appears in a key: scalars as written (path-safe), structures by their list index."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return re.sub(r"[^A-Za-z0-9.+-]", "_", format(v, ".4g"))
    if isinstance(v, (int, str)):
        s = re.sub(r"[^A-Za-z0-9.+-]", "_", str(v))
        if s and len(s) <= 24:
            return s
    return f"v{index}"


def _short_names(paths: list[str]) -> dict[str, str]:
    """An axis's name in keys: the last component of its path, or the whole path if that is ambiguous."""
    last = [p.rsplit(".", 1)[-1] for p in paths]
    return {p: (s if last.count(s) == 1 else p) for p, s in zip(paths, last)}


def _points(c: Campaign) -> list[tuple[str, dict[str, Any]]]:
    """The axis points (key prefix, {path: value}) in order: the grid, or `sample` random draws."""
    paths = list(c.axes)
    short = _short_names(paths)
    if c.sample is None:
        lists = [list(enumerate(c.axes[p])) for p in paths]
        out = []
        for combo in itertools.product(*lists):
            prefix = ",".join(f"{short[p]}={_key_value(v, i)}" for p, (i, v) in zip(paths, combo))
            out.append((prefix, {p: v for p, (_, v) in zip(paths, combo)}))
        return out
    rng = np.random.default_rng(derive_seed(c.seed, "sample"))
    out = []
    for n in range(c.sample):
        vals, parts = {}, [f"p{n:03d}"]
        for p in paths:
            ax = c.axes[p]
            if isinstance(ax, Uniform):
                v: Any = float(rng.uniform(*ax.uniform))
                i = 0
            else:
                i = int(rng.integers(len(ax)))
                v = ax[i]
            vals[p] = v
            parts.append(f"{short[p]}={_key_value(v, i)}")
        out.append((",".join(parts), vals))
    return out


def run_count(c: Campaign) -> int:
    """How many runs the campaign expands to (axis points x seeds), computed without expanding it."""
    points = c.sample if c.sample is not None else math.prod(len(v) for v in c.axes.values() if isinstance(v, list))
    return points * (c.seeds if isinstance(c.seeds, int) else len(c.seeds))


def expand(c: Campaign, max_runs: int = MAX_RUNS) -> list[RunSpec]:
    """Every run of the campaign, in order: axis points outer, seeds inner. CampaignError when there would
    be more than max_runs."""
    n = run_count(c)
    if n > max_runs:
        raise CampaignError(f"campaign {c.name!r}: {n:,} runs (axis points x seeds); the limit is {max_runs:,} "
                            "(raise it with --max-runs N)")
    if isinstance(c.seeds, int):
        width = len(str(c.seeds - 1))
        reps: list[tuple[str, int | None]] = [(f"rep={i:0{width}d}", None) for i in range(c.seeds)]
    else:
        reps = [(f"seed={s}", s) for s in c.seeds]
    fixed = [(k, v) for k, v in c.set.items()]
    runs = []
    for prefix, vals in _points(c):
        for rep_key, literal in reps:
            key = f"{prefix},{rep_key}" if prefix else rep_key
            seed = literal if literal is not None else derive_seed(
                c.seed, rep_key if c.seed_pairing == "common" else key)
            items = fixed + list(vals.items())
            gen = {k.removeprefix("generator."): v for k, v in items if k.startswith("generator.")}
            ovs = tuple(override_text(k, v) for k, v in items if not k.startswith("generator."))
            runs.append(RunSpec(key, dict(vals), seed, ovs + (f"seed={seed}",), gen))
    keys = [r.key for r in runs]
    if len(set(keys)) != len(keys):
        dup = next(k for k in keys if keys.count(k) > 1)
        raise CampaignError(f"two runs share the key {dup!r}: axis values must differ once made path-safe")
    return runs


_UNION_TAGS = ("list[", "Uniform", "str", "int", "Generator", "function-")
_HINTS = {"base": "a scenario path, or {generator: NAME, params: {...}}",
          "axes": "a list of values, or {uniform: [lo, hi]} with 'sample: COUNT'",
          "seeds": "a count >= 1 or a list of seeds"}


def _format_error(path: Path, err: ValidationError) -> str:
    """One line: the first error that is not merely 'the other member of a union' (str | Generator,
    list | Uniform), with a hint of the accepted shapes when only shape mismatches are left."""
    errs = err.errors()
    real = [e for e in errs if not e["type"].endswith("_type") and e["type"] not in ("model_type", "dict_type")]
    e = (real or errs)[0]
    loc = ".".join(str(p) for p in e["loc"] if not str(p).startswith(_UNION_TAGS))
    msg = e["msg"].removeprefix("Value error, ")
    if e["type"] == "extra_forbidden" and len(e["loc"]) == 1:
        msg = f"unknown key; allowed: {', '.join(Campaign.model_fields)}"
    elif e["type"] == "extra_forbidden":
        msg = "unknown key"
    elif not real and str(e["loc"][0]) in _HINTS:
        msg = f"expected {_HINTS[str(e['loc'][0])]}"
    return f"{path}: {loc + ': ' if loc else ''}{msg}"


def parse(data: Any, source: Path) -> Campaign:
    if not isinstance(data, dict):
        raise CampaignError(f"{source}: top level must be a mapping with keys: {', '.join(Campaign.model_fields)}")
    try:
        return Campaign.model_validate(data)
    except ValidationError as exc:
        raise CampaignError(_format_error(source, exc)) from None


def load_base(base: str | Generator, src: Path, error: type[Exception], what: str) -> dict[str, Any] | None:
    """The raw base scenario a campaign or search file names (a path relative to it), or None for a generator
    (checked); ``error`` (one line) when the file is missing. what: 'campaign' or 'search'."""
    if isinstance(base, Generator):
        # generators.py builds scenarios with this module: imported here, not at the top, to keep no cycle
        from harness.campaigns.generators import check_generator

        check_generator(base, src)
        return None
    base_path = src.parent / base
    if not base_path.is_file():
        raise error(f"{src}: base: no scenario file {base_path} (paths are relative to the {what} file)")
    return scn_mod.load_raw(base_path)


def load(path: str | Path, trusted_planners: tuple[str, ...] = (), max_runs: int = MAX_RUNS) -> CampaignPlan:
    """Load, validate and expand a campaign file; every axis point's scenario is validated and
    preflighted too. trusted_planners: modules a ``module:Class`` planner may be imported from (the
    --trust-planner of the command line). Raises CampaignError or ScenarioError (one line) on bad input."""

    src = Path(path)
    c = parse(read(src, "campaign", CampaignError), src)
    base_raw = load_base(c.base, src, CampaignError, "campaign")
    plan = CampaignPlan(c, src, base_raw, tuple(expand(c, max_runs)), tuple(trusted_planners))
    seen: set[str] = set()
    for run in plan.runs:
        point = canonical([run.axes, run.generator_params])
        if point in seen:
            continue
        seen.add(point)
        scenario_for(plan, run, source=f"{src}: run {run.key}")
    return plan


def scenario_for(plan: CampaignPlan, run: RunSpec, source: str | None = None):
    """The validated Scenario a run flies (ScenarioError, one line, if an override makes it invalid)."""
    gen = plan.campaign.base if isinstance(plan.campaign.base, Generator) else None
    return build_scenario(plan.base_raw, gen, run, source or f"{plan.source}: run {run.key}", plan.trusted_planners)


def build_scenario(base_raw: dict | None, gen: Generator | None, run: RunSpec, source: str,
                   trusted_planners: tuple[str, ...] = ()):
    """The run's Scenario from the raw base (or the generator), the run's overrides and its seed,
    preflighted (profiles, starts, link settings) like ``harness run`` does before anything runs."""

    if gen is not None:
        from harness.campaigns.generators import generate

        base_raw = generate(gen, run.generator_params, run.seed, source)
    data = scn_mod.apply_overrides(base_raw or {}, list(run.overrides), source=source)
    scn = scn_mod.resolve_planner_options(scn_mod.parse(data, source), source, tuple(trusted_planners))
    preflight(scn, source)
    return scn
