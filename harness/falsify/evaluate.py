"""One evaluation of a search, as a worker executes it (a local process or a Dask worker): fly the point
as an ordinary run into a private directory, judge it against the requirement, move the finished
directory under its key, return the record.

The campaign's contract (harness/campaigns/worker.py) holds: a picklable task in, a JSON-ready record
out, never an exception for a run that fails, and the directory appears under ``trials/<key>/`` only
when complete, so a search killed mid-evaluation leaves only ``.partial-*`` directories.
"""
from __future__ import annotations

import math
import shutil
import time
import traceback
import uuid
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from harness.campaigns.spec import RunSpec
from harness.campaigns.worker import RECORD, Task, failure_record, one_line, publish, record_from_report
from harness.falsify.search_spec import Requirement

# What an evaluation keeps of its run directory: the report and the scenario it flew (the truth and
# the rest are read before they go; the worst case is flown again whole).
KEPT = ("report.json", "report.md", "scenario.resolved.yaml", RECORD)


@dataclass(frozen=True)
class EvalTask:
    """An evaluation: the campaign task that flies it (one world, keep full) and the requirement."""

    task: Task
    requirement: Requirement
    world: str
    prune: bool = True

    # the attributes the campaign's driver and its failure records read
    @property
    def run(self) -> RunSpec:
        return self.task.run

    @property
    def runs_dir(self) -> str:
        return self.task.runs_dir

    @property
    def task_hash(self) -> str:
        return self.task.task_hash


def judged(rec: dict[str, Any], rob: float | None, margins: dict[str, Any] | None) -> dict[str, Any]:
    """The record with its robustness (None for -inf and for a failed run), margins and verdict."""
    from harness.falsify.requirements import loss

    finite = rob is not None and math.isfinite(rob)
    rec["robustness"] = rob if finite else None
    rec["robustness_text"] = None if rob is None else ("-inf" if not finite else f"{rob:.6g}")
    rec["loss"] = None if rob is None else loss(rob)
    rec["margins"] = margins
    rec["falsified"] = None if rob is None else bool(rob < 0)
    return rec


def _prune(run_dir: Path) -> None:
    for p in run_dir.iterdir():
        if p.name in KEPT:
            continue
        shutil.rmtree(p) if p.is_dir() else p.unlink()


def evaluate_unit(et: EvalTask) -> dict[str, Any]:
    """Fly and judge one evaluation; its record (failure set, never raised, when the run fails)."""
    import json

    from harness.campaigns.spec import build_scenario
    from harness.falsify.requirements import robustness
    from harness.outputs.report import atomic_write
    from harness.outputs.run_directory import execute, prepare_run_dir

    task, run = et.task, et.task.run
    runs_dir = Path(task.runs_dir)
    tmp = runs_dir / f".partial-{run.key}-{uuid.uuid4().hex[:6]}"
    t0 = time.perf_counter()
    prepare_run_dir(tmp)
    try:
        scn = build_scenario(task.base_raw, task.generator, run, task.source, task.trusted_planners)
        rep = execute(scn, tmp, worlds=(et.world,), keep="full", parallel=False)
        rob, margins = robustness(et.requirement, tmp, et.world, scn)
        rec = judged(record_from_report(task, rep, time.perf_counter() - t0), rob, margins)
        if et.prune:
            _prune(tmp)
    except Exception as exc:  # noqa: BLE001 - a failing evaluation is recorded and the search goes on
        atomic_write(tmp / "error.txt", traceback.format_exc())
        rec = judged(failure_record(task, one_line(exc), time.perf_counter() - t0), None, None)
    atomic_write(tmp / RECORD, json.dumps(rec, indent=1))
    publish(tmp, runs_dir / run.key)
    return rec
