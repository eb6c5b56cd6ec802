"""Scenario generators for campaigns: a scenario made from a few parameters and the run's seed instead
of read from a file. A generator returns a raw scenario mapping; the campaign's ``set`` and axes apply
on top of it like on a file, and the harness validates it like any scenario.

``paper_crossing``: the robust-DMPC paper's random instances, scaled from its non-dimensional units to
light aircraft: team_size aircraft start evenly spaced on a north-south segment of width_m, all flying
east at speed_mps; each one's goal is on the parallel segment length_m further east, at a north
coordinate drawn uniformly over the segment (the instance's randomness: one draw per aircraft from the
run's seed). Goals are exit fixes, so aircraft leave the problem on arrival, as in the paper.
"""
from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from harness.campaigns.spec import CampaignError, Generator


class PaperCrossing(BaseModel):
    """Parameters (SI units): the paper's 10 x 10 box with L = 0.6 scales to 8 km x 8 km at L = 500 m."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    team_size: int = Field(default=4, ge=2, le=12)
    length_m: float = Field(default=8000.0, gt=0)  # east distance from the start segment to the goal segment
    width_m: float = Field(default=8000.0, gt=0)  # north-south extent of both segments
    profile: str = "c172p"
    speed_mps: float = Field(default=50.0, gt=0)
    altitude_m: float = Field(default=1000.0, gt=0)
    separation_L_m: float = Field(default=500.0, gt=0)
    planner: str = "dmpc"


def paper_crossing(params: PaperCrossing, seed: int) -> dict[str, Any]:
    p = params
    rng = np.random.default_rng(np.random.SeedSequence([seed, 0x7061706572]))  # 'paper': its own stream
    ys = np.linspace(p.width_m / 2, -p.width_m / 2, p.team_size)
    goals_y = rng.uniform(-p.width_m / 2, p.width_m / 2, p.team_size)
    aircraft = [{"id": f"v{i + 1}", "profile": p.profile,
                 "start": {"x_m": -p.length_m / 2, "y_m": round(float(ys[i]), 3)},
                 "heading_deg": 90.0, "speed_mps": p.speed_mps, "altitude_m": p.altitude_m,
                 "goal": {"x_m": p.length_m / 2, "y_m": round(float(goals_y[i]), 3)}}
                for i in range(p.team_size)]
    # the horizon reaches the farthest goal (the paper's horizon does too), the duration flies it with
    # room for the deviations
    diag = float(np.hypot(p.length_m, p.width_m))
    T_s = 5.0
    horizon = int(np.ceil(1.1 * diag / (p.speed_mps * T_s)))
    return {
        "name": f"paper_crossing{p.team_size}",
        "description": "Random instance after the robust-DMPC paper's protocol, scaled to light aircraft.",
        "seed": int(seed),
        "origin": {"lat_deg": 38.0, "lon_deg": -98.0, "alt_m": 0.0},
        "aircraft": aircraft,
        "planner": {"name": p.planner, "T_s": T_s, "horizon": horizon, "separation_L_m": p.separation_L_m,
                    "goal_tolerance_m": 300.0},
        "simulation": {"duration_s": float(np.ceil(1.5 * diag / p.speed_mps / T_s) * T_s)},
    }


GENERATORS: dict[str, tuple[type[BaseModel], Callable[[Any, int], dict]]] = {
    "paper_crossing": (PaperCrossing, paper_crossing),
}


def _params(gen: Generator, extra: dict[str, Any], source: str) -> BaseModel:
    if gen.generator not in GENERATORS:
        raise CampaignError(f"{source}: base.generator: unknown generator {gen.generator!r}; known: {', '.join(GENERATORS)}")
    model, _ = GENERATORS[gen.generator]
    try:
        return model.model_validate({**gen.params, **extra})
    except ValidationError as exc:
        e = exc.errors()[0]
        loc = ".".join(str(x) for x in e["loc"])
        msg = f"unknown parameter; allowed: {', '.join(model.model_fields)}" if e["type"] == "extra_forbidden" \
            else e["msg"].removeprefix("Value error, ")
        raise CampaignError(f"{source}: generator {gen.generator}: {loc}: {msg}") from None


def check_generator(gen: Generator, source: Path | str) -> None:
    """A one-line CampaignError for an unknown generator or bad fixed parameters."""
    _params(gen, {}, str(source))


def generate(gen: Generator, extra: dict[str, Any], seed: int, source: str = "campaign") -> dict[str, Any]:
    """The raw scenario of one run: the generator's fixed params updated by the run's generator.* axes."""
    params = _params(gen, extra, source)
    return GENERATORS[gen.generator][1](params, seed)
