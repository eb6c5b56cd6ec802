"""A search's output directory: what is done, and nothing lost or repeated across kills and resumes.

Layout of DIR: ``search.json`` (the search's name, file and fingerprint, written first), ``trials.jsonl``
(one record per finished evaluation, appended by the search process only, flushed and fsync'ed:
campaigns' RunLog), ``trials/<key>/`` (each evaluation's report and resolved scenario, moved there whole
by its worker), ``worst/`` (the worst case flown again as a complete run directory), ``report.md``,
``convergence.png`` and ``summary.json``.

trials.jsonl is the truth, as runs.jsonl is for sweeps: after a kill -9 the torn last line is dropped,
``.partial-*`` directories are cleared, and so are finished directories whose line was not yet written
(their evaluations are flown again: the search is deterministic, so to the same result).
"""
from __future__ import annotations

import json
import shutil
from pathlib import Path
from typing import Any

from harness.campaigns.store import RunLog
from harness.falsify.search_spec import FalsifyError, SearchPlan

LOG = "trials.jsonl"
META = "search.json"


def open_search_dir(out: Path, plan: SearchPlan, budget: int, resume: bool) -> tuple[RunLog, dict[str, dict[str, Any]]]:
    """Prepare DIR: (the log, the records already done by key). Without resume DIR must be new or empty;
    with resume it must hold this search, made with the same settings."""
    from harness.outputs.report import atomic_write

    out = Path(out)
    meta_path = out / META
    try:
        if out.exists() and not out.is_dir():
            raise FalsifyError(f"--out {out}: exists and is not a directory")
        non_empty = out.is_dir() and any(out.iterdir())
        if non_empty and not resume:
            raise FalsifyError(f"--out {out}: directory is not empty; pass --resume to continue its search, "
                               "or choose another --out")
        if non_empty and not meta_path.is_file():
            raise FalsifyError(f"--out {out}: not a search directory (no {META}); choose another --out")
        fp = plan.fingerprint(budget)
        if meta_path.is_file():
            old = json.loads(meta_path.read_text())
            if old.get("name") != plan.search.name or old.get("fingerprint") != fp:
                raise FalsifyError(f"--out {out}: holds search {old.get('name')!r} made with other settings "
                                   f"(fingerprint {old.get('fingerprint')} against {fp}); choose another --out")
        (out / "trials").mkdir(parents=True, exist_ok=True)
        atomic_write(meta_path, json.dumps({"name": plan.search.name, "source": str(plan.source),
                                            "fingerprint": fp}, indent=1))
    except OSError as exc:
        raise FalsifyError(f"--out {out}: cannot write there ({exc.strerror or exc})") from None
    log = RunLog(out / LOG)
    done: dict[str, dict[str, Any]] = {}
    for rec in log.read():
        done.setdefault(rec["key"], rec)
    _clear_half_written(out / "trials", done, log)
    return log, done


def _clear_half_written(trials: Path, done: dict[str, dict], log: RunLog) -> None:
    """Remove the directories of evaluations in flight when the search died, and of those finished but not
    yet logged (at most a batch: they are flown again, to the same result)."""
    for d in sorted(trials.iterdir()):
        if d.name in done or not d.is_dir():
            continue
        shutil.rmtree(d, ignore_errors=True)
