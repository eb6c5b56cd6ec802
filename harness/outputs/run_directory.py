"""Run a validated scenario into a run directory: the worlds, the analysis, report.json, report.md, the
plots, truth.csv, the recording and the tlog. Used by ``harness run`` and by campaigns.

The directory holds one run only: it must be new or empty (``overwrite`` clears it first), so a re-run
never leaves an old run's files beside a new report. ``PARTIAL`` marks it from creation until the last
output is in place; every file is written atomically.
"""
from __future__ import annotations

import contextlib
import json
import pickle
import re
import shutil
import time
import uuid
from collections.abc import Callable
from pathlib import Path
from typing import Any

from harness.analysis.audit import solve_timing
from harness.analysis.world_analysis import analyse_run, context_for
from harness.outputs import plots
from harness.outputs import report as rpt
from harness.outputs.report import atomic_write
from harness.outputs.report_schema import check_report
from harness.scenario.model import Scenario, ScenarioError, dump
from harness.sim.child_processes import spawn_pool
from harness.sim.results import RunResult
from harness.sim.run_worlds import load_profiles, run_scenario, vehicle_limits
from harness.worlds import WORLDS

PARTIAL = "PARTIAL"


def label_for_path(name: str) -> str:
    """A scenario name is a label, not a path: the characters that are safe in one path component."""
    safe = re.sub(r"[^A-Za-z0-9._-]+", "_", name).strip("._") or "run"
    return safe[:64]


def default_run_dir(scn: Scenario) -> Path:
    """<outputs.dir>/<name>-<date>-<time>-<6 hex>: unique even for runs started in the same second."""
    return Path(scn.outputs.dir) / f"{label_for_path(scn.name)}-{time.strftime('%Y%m%d-%H%M%S')}-{uuid.uuid4().hex[:6]}"


def prepare_run_dir(run_dir: Path, overwrite: bool = False) -> Path:
    """Create run_dir (new, or empty; or cleared when overwrite) and mark it PARTIAL.
    Raises ScenarioError (one line) when it cannot be used."""
    run_dir = Path(run_dir)
    try:
        if run_dir.exists() and not run_dir.is_dir():
            raise ScenarioError(f"--out {run_dir}: exists and is not a directory")
        if run_dir.is_dir() and any(run_dir.iterdir()):
            if not overwrite:
                raise ScenarioError(f"--out {run_dir}: directory is not empty; choose another or pass --overwrite")
            if run_dir.is_symlink():  # clearing through a link would delete what it points at
                raise ScenarioError(f"--out {run_dir}: is a symbolic link to a non-empty directory; --overwrite "
                                    f"clears only a real directory (give {run_dir.resolve()} itself)")
            for p in run_dir.iterdir():
                shutil.rmtree(p) if p.is_dir() and not p.is_symlink() else p.unlink()
        run_dir.mkdir(parents=True, exist_ok=True)
        probe = run_dir / f".probe-{uuid.uuid4().hex[:6]}"
        probe.write_bytes(b"")
        probe.unlink()
    except ScenarioError:
        raise
    except OSError as exc:
        raise ScenarioError(f"--out {run_dir}: cannot write there ({exc.strerror or exc})") from None

    atomic_write(run_dir / PARTIAL, "this run did not finish: its outputs are incomplete\n")
    return run_dir


def execute(scn: Scenario, run_dir: Path, **kwargs: Any) -> dict[str, Any]:
    """Fly the scenario into an already prepared run_dir and return report.json's content (see
    :func:`fly_into` for the keyword arguments)."""
    return fly_into(scn, run_dir, **kwargs)[0]


def fly_into(scn: Scenario, run_dir: Path, *, worlds: tuple[str, ...] = WORLDS,
             progress_factory: Callable | None = None, mirror: str | None = None, realtime: bool = False,
             keep: str = "full", parallel: bool = True, linear=None, start_memo=None):
    """Fly the scenario into an already prepared run_dir; returns (report.json's content, the RunResult,
    each world's WorldAnalysis).

    keep: 'full' (every output) or 'report' (report.json, report.md and the resolved scenario only).
    parallel: fly the two worlds in two processes (off in campaigns, which are parallel across runs).
    linear: the linear twin already flown for a scenario that the twin cannot tell from this one
    (harness.sim.run_worlds.twin_view), as a campaign's runs share it. start_memo: the JSBSim world's first planner
    step shared with the runs before it that started alike (harness/sim/shared_start.py)."""

    full = keep == "full"
    t0 = time.perf_counter()
    rpt.atomic_write(run_dir / "scenario.resolved.yaml", dump(scn))
    limits = vehicle_limits(load_profiles(scn))
    outs = scn.outputs
    if not full or not outs.tlog:
        scn = scn.model_copy(update={"outputs": outs.model_copy(update={"tlog": False})})
    phases: dict[str, float] = {}  # wall seconds per phase of the run, in report.json's timing
    with _pool(parallel and set(worlds) == set(WORLDS) and full and outs.plots) as pool:
        t = time.perf_counter()
        result = run_scenario(scn, worlds=worlds, run_dir=run_dir if full else None, progress_factory=progress_factory,
                              mirror=mirror, realtime=realtime, parallel=parallel, pool=pool, linear=linear,
                              start_memo=start_memo)
        phases["worlds"], t = time.perf_counter() - t, time.perf_counter()
        rep, analyses, rec, plots = _outputs(scn, result, run_dir, limits, full, pool, phases)
    rep["timing"] = {"wall_time_s": time.perf_counter() - t0, "phases_s": phases,
                     "per_world": {n: solve_timing(w) for n, w in result.worlds.items()}, "recording": rec}
    rpt.atomic_write(run_dir / "report.md", rpt.markdown(rep, plots))
    content = rpt.json_ready(rep)
    check_report(content)  # the keys every reader relies on, typed (harness/outputs/report_schema.py)
    rpt.atomic_write(run_dir / "report.json", json.dumps(content, indent=1))
    (run_dir / PARTIAL).unlink()
    return rep, result, analyses


def report_for(result, analyses, limits, phases: dict[str, float] | None = None) -> dict[str, Any]:
    """report.json's content (without ``timing``) of a flown and analysed run: the worlds, the planner's
    baseline when it flew, and the 6-DOF world's counterfactual; also kept as ``result.report``.
    phases: wall seconds of the analysis and the counterfactual are added to it."""

    t = time.perf_counter()
    scn = result.scenario
    base = analyse_run(RunResult(scenario=scn, worlds=result.baselines), limits) if result.baselines else None
    rep = rpt.build_report(result, analyses, limits, base)
    t1 = time.perf_counter()
    if "jsbsim" in rep["worlds"] and scn.analysis.counterfactual and context_for(scn, limits).claims_separation:
        from harness.analysis.counterfactual import counterfactual

        rep["worlds"]["jsbsim"]["counterfactual"] = rpt.json_ready(counterfactual(
            scn, load_profiles(scn), limits, rep["worlds"]["jsbsim"], rep["worlds"].get("linear")))
    if phases is not None:
        phases["analysis"] = phases.get("analysis", 0.0) + (t1 - t)
        phases["counterfactual"] = time.perf_counter() - t1
    result.report = rep
    return rep


def _draw(payload: bytes) -> list[tuple[str, bytes]]:
    """The report's figures (name, PNG bytes) of a pickled (RunResult, analyses), in the pool's process."""

    return plots.figures(*pickle.loads(payload))


def _pool(wanted: bool):
    """The one-process spawn executor the linear twin flies in and the plots are drawn in afterwards, while
    this process writes the recording (spawn: this process holds HiGHS and JSBSim state a fork must not
    share); a null context when not wanted."""
    if not wanted:
        return contextlib.nullcontext()
    return spawn_pool(1)


def _outputs(scn: Scenario, result, run_dir: Path, limits, full: bool, pool, phases: dict[str, float]):
    """Analysis, counterfactual, truth.csv, recording and plots of a flown run (the plots in ``pool`` when
    given, beside the recording); returns (report dict, analyses, recording info, plot names)."""

    t = time.perf_counter()
    outs = scn.outputs
    analyses = analyse_run(result, limits)
    drawing = None
    if pool is not None:
        # The drawing is the longest part left, so it starts first; pickled here, before anything below
        # touches the analyses or the result.
        drawing = pool.submit(_draw, pickle.dumps((RunResult(scenario=result.scenario, worlds=result.worlds), analyses)))
    if full:
        for name, w in result.worlds.items():
            rpt.atomic_write(run_dir / name / "truth.csv", rpt.truth_csv(w))
    phases["analysis"] = time.perf_counter() - t
    rep = report_for(result, analyses, limits, phases)
    t = time.perf_counter()
    rec = None
    if full and outs.recording:
        from harness.outputs.recording.recorder import write_recording

        rec = write_recording(result, run_dir / "recording.rrd", limits, analyses)
    phases["recording"], t = time.perf_counter() - t, time.perf_counter()
    if drawing is not None:
        plots = rpt.save_figures(run_dir, drawing.result())
    else:
        plots = rpt.plot(result, analyses, run_dir) if (full and outs.plots) else []
    phases["plots"] = time.perf_counter() - t  # with a pool: what drawing beside the recording left to wait
    return rep, analyses, rec, plots
