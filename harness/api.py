"""The Python API: fly a scenario from a script or a notebook and read its answer as data.

    import harness
    res = harness.run("scenarios/headon2.yaml", worlds="linear")
    res["linear"].verdict, res["linear"].min_separation_m
    res["linear"].truth          # pandas DataFrame: t_s, aircraft, x_m ... vz_mps, active
    res["linear"].plans          # every plan of every step, one row per plan sample
    res["linear"].events         # the loop's and the analysis's events

``run`` takes a scenario file, its content as a dict, or a validated :class:`~harness.scenario.model.Scenario`;
a planner by name or as a class (a plug-in defined in the caller's own code needs no registration and no
``--trust-planner``: handing a class over is trusting it). Without ``out`` nothing is written; with it the
run directory is what ``harness run --out`` writes.

Units: m, s, m/s, m/s^2; frame local ENU (x east, y north, z up) from the scenario's origin.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from harness.analysis.world_analysis import analyse_run
from harness.outputs.run_directory import fly_into, prepare_run_dir, report_for
from harness.scenario.model import Scenario, ScenarioError, apply_overrides, load_raw, parse, resolve_planner_options
from harness.scenario.preflight import preflight
from harness.sim.run_worlds import load_profiles, run_scenario, vehicle_limits
from harness.worlds import WORLDS, worlds_for

if TYPE_CHECKING:  # pandas is imported when a table is first read
    import pandas as pd

    from harness.analysis.world_analysis import WorldAnalysis
    from harness.sim.results import RunResult, WorldResult


class WorldRun:
    """One world of a flown run: its analysis (verdict, separation, audit) and its data as DataFrames."""

    def __init__(self, result: WorldResult, analysis: WorldAnalysis) -> None:
        self.result = result
        self.analysis = analysis

    @property
    def name(self) -> str:
        return self.result.world

    @property
    def verdict(self) -> str:
        """held | held_although_assumption_broke | lost_assumption_broke | lost_assumptions_held |
        lost_no_guarantee | diverged."""
        return self.analysis.verdict.verdict

    @property
    def explanation(self) -> list[str]:
        """Why, in sentences: the broken assumptions and what they cost."""
        return list(self.analysis.verdict.explanation)

    @property
    def min_separation_m(self) -> float | None:
        """The minimum pairwise separation (m, the planner's metric) while both aircraft were in the problem."""
        return self.analysis.min_separation_m

    @cached_property
    def truth(self) -> pd.DataFrame:
        """Dense truth, one row per sample and aircraft: t_s, aircraft, x_m, y_m, z_m, vx_mps, vy_mps, vz_mps,
        active (False once the aircraft left the problem)."""
        import pandas as pd

        frames = []
        for vid, tr in self.result.tracks.items():
            frames.append(pd.DataFrame({
                "t_s": tr.t_s, "aircraft": vid,
                "x_m": tr.pos_m[:, 0], "y_m": tr.pos_m[:, 1], "z_m": tr.pos_m[:, 2],
                "vx_mps": tr.vel_mps[:, 0], "vy_mps": tr.vel_mps[:, 1], "vz_mps": tr.vel_mps[:, 2],
                "active": tr.active.astype(bool)}))
        return _concat(frames, ["t_s", "aircraft"])

    @cached_property
    def plans(self) -> pd.DataFrame:
        """Every plan the planner returned, one row per plan sample: step, step_t_s (when it was made),
        aircraft, j (sample index), t_s, x_m, y_m, vx_mps, vy_mps, ax_mps2, ay_mps2 (the input held over
        [t_j, t_j+1); NaN at the last sample), arrival_step."""
        import pandas as pd

        frames = []
        for st in self.result.steps:
            for vid, p in st.plans.items():
                n = p.n_steps
                acc = np.vstack([p.accels_mps2, np.full((1, 2), np.nan)])
                frames.append(pd.DataFrame({
                    "step": st.k, "step_t_s": st.t_s, "aircraft": vid, "j": np.arange(n + 1),
                    "t_s": p.t0_s + p.dt_s * np.arange(n + 1),
                    "x_m": p.positions_m[:, 0], "y_m": p.positions_m[:, 1],
                    "vx_mps": p.velocities_mps[:, 0], "vy_mps": p.velocities_mps[:, 1],
                    "ax_mps2": acc[:, 0], "ay_mps2": acc[:, 1],
                    "arrival_step": -1 if p.arrival_step is None else p.arrival_step}))
        return _concat(frames, ["step", "aircraft", "j"])

    @cached_property
    def events(self) -> pd.DataFrame:
        """The run's events in time order: t_s, kind, vehicle (None: the run's), text."""
        import pandas as pd

        rows = [{"t_s": e["t_s"], "kind": e["kind"], "vehicle": e.get("vehicle"), "text": e.get("text", "")}
                for e in self.analysis.events]
        return pd.DataFrame(rows, columns=["t_s", "kind", "vehicle", "text"])


def _concat(frames: list, columns: Sequence[str]) -> pd.DataFrame:
    import pandas as pd

    if not frames:
        return pd.DataFrame(columns=list(columns))
    return pd.concat(frames, ignore_index=True)


@dataclass(frozen=True)
class RunOutcome:
    """What :func:`run` returns: the validated scenario, report.json's content and each world flown."""

    scenario: Scenario
    report: Mapping[str, Any]
    worlds: Mapping[str, WorldRun]
    run_dir: Path | None = None

    def __getitem__(self, world: str) -> WorldRun:
        try:
            return self.worlds[world]
        except KeyError:
            raise KeyError(f"world {world!r} was not flown; flown: {', '.join(self.worlds)}") from None

    @property
    def held(self) -> bool:
        """Every world flown kept separation (its verdict starts with 'held')."""
        return all(w.verdict.startswith("held") for w in self.worlds.values())


def load_scenario(scenario: str | Path | Mapping[str, Any] | Scenario, *, planner: str | type | None = None,
                  overrides: Sequence[str] = (), seed: int | None = None,
                  trust_planner: Sequence[str] = ()) -> Scenario:
    """A validated scenario (planner options resolved) from a file, a dict or a Scenario, with ``overrides``
    ('key.path=value', as ``harness run --set``), ``seed`` and ``planner`` (a name or a class) applied.
    Raises ScenarioError (one line) on bad input."""
    source, data = _raw(scenario)
    overrides = list(overrides) + ([f"seed={int(seed)}"] if seed is not None else [])
    if overrides:
        data = apply_overrides(data, overrides)
    trusted = tuple(trust_planner)
    if isinstance(planner, str):
        data = {**data, "planner": {**dict(data.get("planner") or {}), "name": planner}}
        if ":" in planner:  # named in code: the caller trusts it
            trusted += (planner.split(":", 1)[0],)
    scn = parse(data, source)
    if isinstance(planner, type):
        scn = scn.model_copy(update={"planner": scn.planner.with_class(planner)})
    elif planner is not None and not isinstance(planner, str):
        raise ScenarioError(f"{source}: planner: {type(planner).__name__}; expected a planner name or class")
    return resolve_planner_options(scn, source, trusted)


def _raw(scenario: str | Path | Mapping[str, Any] | Scenario) -> tuple[str, dict[str, Any]]:
    if isinstance(scenario, Scenario):
        return "<scenario>", scenario.model_dump(mode="json")
    if isinstance(scenario, Mapping):
        return "<scenario>", dict(scenario)
    if isinstance(scenario, (str, Path)):
        return str(scenario), load_raw(scenario)
    raise ScenarioError(f"scenario: {type(scenario).__name__}; expected a path, a dict or a harness.Scenario")


def run(scenario: str | Path | Mapping[str, Any] | Scenario, *, planner: str | type | None = None,
        worlds: str | Sequence[str] = "both", out: str | Path | None = None, overwrite: bool = False,
        overrides: Sequence[str] = (), seed: int | None = None, trust_planner: Sequence[str] = ()) -> RunOutcome:
    """Fly a scenario in the requested worlds and analyse it; see the module doc.

    worlds: 'linear', 'jsbsim', 'both' or a sequence of world names. out: a run directory to write (new or
    empty; ``overwrite`` clears it), else nothing is written. The report equals ``harness run``'s for the
    same scenario and seed, apart from its ``timing``."""

    scn = load_scenario(scenario, planner=planner, overrides=overrides, seed=seed, trust_planner=trust_planner)
    chosen = worlds_for(worlds) if isinstance(worlds, str) else tuple(worlds)
    bad = [w for w in chosen if w not in WORLDS]
    if bad or not chosen:
        raise ScenarioError(f"worlds: {bad or chosen!r}; allowed: {', '.join(WORLDS)} or 'both'")
    preflight(scn, "<scenario>" if not isinstance(scenario, (str, Path)) else str(scenario))
    # A class handed over in code may live where a spawned child cannot import it (a notebook, a test
    # function): then both worlds fly in this process, which gives the same result.
    parallel = scn.planner._cls is None
    if out is not None:
        return _run_into(scn, Path(out), overwrite, chosen, parallel)
    return _run_in_memory(scn, chosen, parallel)


def _run_into(scn: Scenario, out: Path, overwrite: bool, worlds: tuple[str, ...], parallel: bool) -> RunOutcome:

    run_dir = prepare_run_dir(out, overwrite=overwrite)
    rep, result, analyses = fly_into(scn, run_dir, worlds=worlds, parallel=parallel)
    return _outcome(scn, rep, result, analyses, run_dir)


def _run_in_memory(scn: Scenario, worlds: tuple[str, ...], parallel: bool) -> RunOutcome:

    # Nothing is written: no tlog, no recording (they need a run directory).
    scn = scn.model_copy(update={"outputs": scn.outputs.model_copy(update={"tlog": False})})
    limits = vehicle_limits(load_profiles(scn))
    result = run_scenario(scn, worlds=worlds, parallel=parallel)
    analyses = analyse_run(result, limits)
    return _outcome(scn, report_for(result, analyses, limits), result, analyses, None)


def _outcome(scn: Scenario, rep: Mapping[str, Any], result: RunResult, analyses: Mapping[str, WorldAnalysis],
             run_dir: Path | None) -> RunOutcome:
    worlds = {name: WorldRun(result.worlds[name], analyses[name]) for name in result.worlds}
    return RunOutcome(scenario=scn, report=rep, worlds=worlds, run_dir=run_dir)
