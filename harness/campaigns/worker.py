"""One campaign run, as a worker executes it (a local process or a Dask worker): build the scenario, fly
it into a private directory, move the finished directory under its key, return the run's record.

The function is the whole contract between the sweep and its executors: a picklable :class:`Task` in, a
JSON-ready record out; it never raises for a run that fails (the record carries the error), so one bad
run does not stop a campaign. The directory appears under ``runs/<key>/`` only when it is complete
(rename of a finished directory), so a sweep killed mid-run leaves only ``.partial-*`` directories,
which ``--resume`` clears.
"""
from __future__ import annotations

import math
import os
import re
import shutil
import time
import traceback
import uuid
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from harness.analysis.counterfactual import covering_bounds
from harness.campaigns.spec import Generator, RunSpec, build_scenario
from harness.outputs.report import atomic_write
from harness.outputs.run_directory import execute, prepare_run_dir
from harness.sim.run_worlds import load_profiles, run_one_world, twin_view
from harness.sim.shared_start import StartMemo

RECORD = "record.json"


@dataclass(frozen=True)
class Task:
    """Everything a worker needs: no file but the output directory is read, so a worker on another
    machine needs only the installed package and a path to runs_dir that it can write (shared disk)."""

    run: RunSpec
    base_raw: dict | None
    generator: Generator | None
    worlds: tuple[str, ...]
    keep: str
    runs_dir: str
    source: str
    task_hash: str  # what fixes the result (CampaignPlan.task_hash): resume refuses to mix settings
    trusted_planners: tuple[str, ...] = ()


@dataclass(frozen=True)
class TaskGroup:
    """Runs flown one after another in one worker: they differ only in keys their linear twin never reads,
    or (JSBSim world alone) in keys their start never reads (harness/campaigns/groups.py), so the twin is flown
    once for all of them and the JSBSim worlds' first planner step is shared where they start alike."""

    tasks: tuple[Task, ...]

    @property
    def run(self) -> RunSpec:
        """The first run's spec: the group's name in the sweep's messages."""
        return self.tasks[0].run


def _num(x: Any) -> float | None:
    if x is None:
        return None
    f = float(x)
    return f if math.isfinite(f) else None


def world_record(w: dict, timing: dict) -> dict[str, Any]:
    """The per-world line of runs.jsonl from report.json's world entry and its timing (s)."""
    audit, health = w.get("disturbance_audit", {}), w.get("planner_health", {})
    arrivals = w.get("arrivals", {})
    step = timing.get("step_time_s", {}) or {}
    cover = covering_bounds(audit)[0]
    cf = w.get("counterfactual") or {}
    return {
        "verdict": w["verdict"],
        "min_separation_m": _num(w.get("min_separation_m")),
        "max_ratio": _num(audit.get("max_ratio")),
        "steps_exceeding": int(audit.get("steps_exceeding", 0)),
        "infeasible": int(health.get("infeasible", 0)),
        "timeouts": int(health.get("timeouts", 0)),
        "work": int(health.get("work_total", 0)),  # the planner's deterministic work count (HiGHS)
        # the counterfactual: the smallest F_w that covers every step of the run (m/s^2, the largest
        # ||w||_inf of any aircraft), and, when that is more than the bound flown, whether the linear twin
        # is still feasible with it (every aircraft arriving); None when no larger bound was needed
        "covering_f_w_mps2": _num(max(cover.values(), default=None)),
        "covering_bound_feasible": (bool(cf.get("feasible")) and cf.get("arrived") == cf.get("of"))
                                   if cf.get("needed") else None,
        "arrived": sum(1 for a in arrivals.values() if a.get("reached")),
        "aircraft": len(arrivals),
        # wall-clock figures: they vary with the machine's load, everything above does not
        "step_time_mean_s": _num(step.get("mean")),
        "step_time_max_s": _num(step.get("max")),
        "wall_s": _num(timing.get("wall_time_s")),
    }


def record_from_report(task: Task, rep: dict, wall_s: float) -> dict[str, Any]:
    """runs.jsonl's line for a finished run (wall_s: the whole run, s)."""
    per_world = rep.get("timing", {}).get("per_world", {})
    run = task.run
    return {"key": run.key, "axes": run.axes, "seed": run.seed, "task": task.task_hash,
            "separation_L_m": _num(rep.get("separation_L_m")),
            "worlds": {n: world_record(w, per_world.get(n, {})) for n, w in rep["worlds"].items()},
            "failure": None, "wall_s": wall_s}


def failure_record(task: Task, error: str, wall_s: float) -> dict[str, Any]:
    """runs.jsonl's line for a run that failed: error is one line (the traceback is in error.txt)."""
    run = task.run
    return {"key": run.key, "axes": run.axes, "seed": run.seed, "task": task.task_hash, "separation_L_m": None,
            "worlds": {}, "failure": error, "wall_s": wall_s}


def one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split())
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


def partial_dirs(runs_dir: Path, key: str) -> list[Path]:
    """The directories of a run's unfinished attempts (oldest first)."""
    pat = re.compile(rf"^\.partial-{re.escape(key)}-[0-9a-f]{{6}}$")
    found = [d for d in runs_dir.iterdir() if pat.match(d.name)] if runs_dir.is_dir() else []
    return sorted(found, key=lambda d: d.stat().st_mtime)


def publish(tmp: Path, final: Path) -> None:
    """Move a finished run directory to its key: readers see no directory or the whole one. Attempts
    that died under an earlier worker are removed."""
    if final.exists():
        # a run finished before a kill but never reached runs.jsonl: this one replaces it
        shutil.rmtree(final)
    os.replace(tmp, final)
    for d in partial_dirs(final.parent, final.name):
        shutil.rmtree(d, ignore_errors=True)


def publish_death(task: Task, rec: dict[str, Any]) -> None:
    """For a run whose worker process died (the sweep process records it): its last attempt's directory
    becomes runs/<key>/ with the record, so every recorded run has its directory."""
    import json

    runs_dir = Path(task.runs_dir)
    attempts = partial_dirs(runs_dir, task.run.key)
    tmp = attempts[-1] if attempts else runs_dir / f".partial-{task.run.key}-{uuid.uuid4().hex[:6]}"
    tmp.mkdir(parents=True, exist_ok=True)
    atomic_write(tmp / "error.txt", rec["failure"] + "\n")
    atomic_write(tmp / RECORD, json.dumps(rec, indent=1))
    publish(tmp, runs_dir / task.run.key)


def run_task(task: Task, twin=None, view: str | None = None, start_memo=None) -> dict[str, Any]:
    """Fly one run; return its record (failure set, never raised, when the run fails). twin, view: a linear
    twin already flown and the twin_view of its scenario; the run uses it when its own view is the same.
    start_memo: its group's first JSBSim planner steps (harness/sim/shared_start.py)."""
    import json

    run = task.run
    runs_dir = Path(task.runs_dir)
    tmp = runs_dir / f".partial-{run.key}-{uuid.uuid4().hex[:6]}"
    t0 = time.perf_counter()
    prepare_run_dir(tmp)
    try:
        scn = build_scenario(task.base_raw, task.generator, run, task.source, task.trusted_planners)
        linear = twin if twin is not None and "linear" in task.worlds and twin_view(scn) == view else None
        hits = start_memo.hits if start_memo is not None else 0
        rep = execute(scn, tmp, worlds=task.worlds, keep=task.keep, parallel=False, linear=linear,
                      start_memo=start_memo)
        rec = record_from_report(task, rep, time.perf_counter() - t0)
        rec["twin_shared"] = linear is not None  # its linear twin was flown once for its group
        # its JSBSim world's first planner step came from an earlier run of its group
        rec["start_shared"] = start_memo is not None and start_memo.hits > hits
    except Exception as exc:  # noqa: BLE001 - a failing run is recorded and the campaign goes on
        atomic_write(tmp / "error.txt", traceback.format_exc())
        rec = failure_record(task, one_line(exc), time.perf_counter() - t0)
    atomic_write(tmp / RECORD, json.dumps(rec, indent=1))
    publish(tmp, runs_dir / run.key)
    return rec


def run_group(group: TaskGroup) -> list[dict[str, Any]]:
    """Fly a group's runs with one linear twin (when they fly one) and their JSBSim worlds' first planner
    step shared where they start alike; their records, in the group's order."""

    first = group.tasks[0]
    twin = view = None
    if "linear" in first.worlds:
        try:
            scn = build_scenario(first.base_raw, first.generator, first.run, first.source, first.trusted_planners)
            twin, view = run_one_world(scn, "linear", load_profiles(scn)), twin_view(scn)
        except Exception:  # noqa: BLE001 - then every run flies its own twin, and fails with its own record
            twin = view = None
    memo = StartMemo() if "jsbsim" in first.worlds else None
    return [run_task(t, twin, view, memo) for t in group.tasks]


def run_unit(unit: Task | TaskGroup) -> dict[str, Any] | list[dict[str, Any]]:
    """What a worker is given: one run (its record) or a group (their records)."""
    return run_group(unit) if isinstance(unit, TaskGroup) else run_task(unit)
