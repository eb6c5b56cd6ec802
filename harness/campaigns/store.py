"""A sweep's output directory: what is done, and nothing lost or repeated across kills and resumes.

Layout of DIR: ``campaign.json`` (the campaign's name, file and run keys, written when the sweep
starts), ``runs.jsonl`` (one record per finished run, appended by the sweep process only, each line
flushed and fsync'ed before the next run is counted), ``runs/<key>/`` (each run's directory, moved there
whole by its worker), ``summary.json``, ``report.md`` and ``plots/``.

runs.jsonl is the truth: a run is done when its line is there. A kill -9 can leave a torn last line
(dropped on resume: that run is flown again), ``runs/.partial-*`` directories of runs in flight
(cleared), and finished directories whose line was not yet written (their record.json is adopted into
runs.jsonl when it was made with the same settings, else the directory is cleared and the run flown
again).
"""
from __future__ import annotations

import json
import os
import shutil
from pathlib import Path
from typing import Any

from harness.campaigns.spec import CampaignError, CampaignPlan
from harness.campaigns.worker import RECORD

LOG = "runs.jsonl"
META = "campaign.json"


class RunLog:
    """runs.jsonl: read tolerantly (a torn last line is cut off), appended durably."""

    def __init__(self, path: Path) -> None:
        self.path = Path(path)

    def read(self) -> list[dict[str, Any]]:
        if not self.path.exists():
            return []
        data = self.path.read_bytes()
        end = data.rfind(b"\n") + 1
        if end < len(data):
            # the sweep died while writing this line: the run it describes is not done
            with open(self.path, "r+b") as f:
                f.truncate(end)
                f.flush()
                os.fsync(f.fileno())
        out = []
        for n, line in enumerate(data[:end].splitlines(), 1):
            if not line.strip():
                continue
            try:
                out.append(json.loads(line))
            except json.JSONDecodeError:
                raise CampaignError(f"{self.path}: line {n} is not a JSON record; the log is damaged") from None
        return out

    def append(self, rec: dict[str, Any]) -> None:
        line = json.dumps(rec, sort_keys=True) + "\n"
        with open(self.path, "a", encoding="utf-8") as f:
            f.write(line)
            f.flush()
            os.fsync(f.fileno())


def _fsync_dir(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def open_out_dir(out: Path, plan: CampaignPlan, resume: bool) -> tuple[RunLog, dict[str, dict], list[str]]:
    """Prepare DIR for the plan: (the log, records already done by key, warnings to print).

    Without resume DIR must be new or empty; with resume it must hold this campaign's runs (made
    with the same settings, run by run), and half-written run directories are cleared."""
    out = Path(out)
    meta_path, log = out / META, RunLog(out / LOG)
    try:
        if out.exists() and not out.is_dir():
            raise CampaignError(f"--out {out}: exists and is not a directory")
        non_empty = out.is_dir() and any(out.iterdir())
        if non_empty and not resume:
            raise CampaignError(f"--out {out}: directory is not empty; pass --resume to continue its sweep, "
                                "or choose another --out")
        if non_empty and not meta_path.is_file():
            raise CampaignError(f"--out {out}: not a sweep directory (no {META}); choose another --out")
        if meta_path.is_file():
            old = json.loads(meta_path.read_text())
            if old.get("name") != plan.campaign.name:
                raise CampaignError(f"--out {out}: holds campaign {old.get('name')!r}, not "
                                    f"{plan.campaign.name!r}; choose another --out")
        from harness.outputs.report import atomic_write

        # the marker first: a directory holding runs is always recognisable as this sweep's
        atomic_write(meta_path, json.dumps({"name": plan.campaign.name, "source": str(plan.source),
                                            "runs": len(plan.runs), "keys": [r.key for r in plan.runs]}, indent=1))
        (out / "runs").mkdir(parents=True, exist_ok=True)
        _fsync_dir(out)
    except OSError as exc:
        raise CampaignError(f"--out {out}: cannot write there ({exc.strerror or exc})") from None
    warnings: list[str] = []
    hashes = {r.key: plan.task_hash(r) for r in plan.runs}
    done: dict[str, dict] = {}
    for rec in log.read():
        key = rec.get("key")
        if key not in hashes:
            warnings.append(f"run {key} in {LOG} is not in the campaign any more: left out of the summary")
            continue
        if rec.get("task") != hashes[key]:
            raise CampaignError(f"--out {out}: run {key} was flown with other settings (the campaign or its base "
                                "scenario changed); choose another --out")
        done.setdefault(key, rec)
    _clear_half_written(out / "runs", hashes, done, log)
    return log, done, warnings


def _clear_half_written(runs_dir: Path, hashes: dict[str, str], done: dict[str, dict], log: RunLog) -> None:
    """Remove directories of runs in flight when the sweep died; adopt finished ones not yet logged."""
    for d in sorted(runs_dir.iterdir()):
        if d.name.startswith(".partial-"):
            shutil.rmtree(d, ignore_errors=True)
            continue
        if d.name in done or d.name not in hashes or not d.is_dir():
            continue  # a finished run, or not a directory of this sweep's: never touched
        rec = None
        try:
            rec = json.loads((d / RECORD).read_text())
        except (OSError, json.JSONDecodeError):
            pass
        if rec and rec.get("key") == d.name and rec.get("task") == hashes.get(d.name):
            log.append(rec)
            done[d.name] = rec
        else:
            shutil.rmtree(d, ignore_errors=True)
