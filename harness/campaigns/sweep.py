"""``harness sweep CAMPAIGN``: fly every run of a campaign on local worker processes or a Dask cluster,
record each as it finishes, and write the campaign's summary and report.

The sweep process is the only writer of runs.jsonl; workers fly runs (harness/campaigns/worker.py), or
groups of runs that share their linear twin or first planner step (harness/campaigns/groups.py), and
return records. The same loop drives either executor (harness/campaigns/backends.py): keep a window of runs
submitted, take the first finished, record it durably, submit the next. A run's own failure is a
record; a run whose worker process dies under it is flown again alone and recorded as a failure when
it kills its process again (see drive); any other executor error (a lost scheduler, an unwritable disk)
stops the sweep with the finished runs kept for ``--resume``.

Exit codes: 0 every run finished without failure, 1 some runs failed or the sweep stopped early,
2 bad input (campaign, --out, --dask), 130 interrupted.
"""
from __future__ import annotations

import argparse
import concurrent.futures as cf
import json
import os
import sys
from collections import Counter, deque
from collections.abc import Callable
from pathlib import Path
from typing import IO, TYPE_CHECKING

from harness.campaigns import spec as cmp
from harness.campaigns import summary_report
from harness.campaigns.backends import check_backend_args, open_backend
from harness.campaigns.groups import group_tasks
from harness.campaigns.spec import CampaignError, CampaignPlan, Generator
from harness.campaigns.store import open_out_dir
from harness.campaigns.summary import summarize
from harness.campaigns.sweep_progress import RunProgress
from harness.campaigns.worker import Task, TaskGroup, failure_record, one_line, publish_death, run_unit
from harness.outputs.report import atomic_write
from harness.outputs.run_directory import label_for_path

if TYPE_CHECKING:
    from harness.campaigns.backends import Backend


class SweepStopped(RuntimeError):
    """The executor failed (not a run): the sweep stops; finished runs stay recorded."""


def add_parser(sub) -> argparse.ArgumentParser:
    """Add the ``sweep`` sub-command to the harness CLI's sub-parsers."""
    s = sub.add_parser("sweep", help="fly a campaign (seeds x axes) on local workers or a Dask cluster")
    s.add_argument("campaign", help="campaign YAML (see campaigns/)")
    s.add_argument("--out", default=None, help="sweep directory (default: runs/sweep-<campaign name>)")
    s.add_argument("--workers", type=int, default=1, help="local worker processes (default 1)")
    s.add_argument("--dask", default=None, metavar="ADDRESS|local:N",
                   help="run on a Dask cluster: a scheduler address (tcp://127.0.0.1:8786) or local:N workers")
    s.add_argument("--resume", action="store_true", help="continue the sweep in --out: skip finished runs")
    s.add_argument("--trust-planner", action="append", default=[], metavar="MODULE",
                   help="allow the campaign's scenarios to import planner code from MODULE (module:Class planners)")
    s.add_argument("--quiet", action="store_true", help="no progress output")
    s.add_argument("--max-runs", type=int, default=cmp.MAX_RUNS, metavar="N",
                   help=f"refuse a campaign of more than N runs before expanding it (default {cmp.MAX_RUNS:,})")
    return s


def tasks_for(plan: CampaignPlan, runs_dir: Path) -> list[Task]:
    """One task per run of the plan, in its order (harness.campaigns.groups.group_tasks groups them)."""
    gen = plan.campaign.base if isinstance(plan.campaign.base, Generator) else None
    return [Task(r, plan.base_raw, gen, plan.worlds, plan.campaign.keep, str(runs_dir.resolve()),
                 f"{plan.source}: run {r.key}", plan.task_hash(r), plan.trusted_planners) for r in plan.runs]


def drive(backend: Backend, tasks: list[Task | TaskGroup], on_record: Callable[[dict], None],
          fn: Callable = run_unit) -> None:
    """Fly tasks (runs, or groups of runs that share a linear twin) on the backend's executor, calling
    on_record(record) in the sweep process as each run ends.

    A local pool whose worker process dies fails every run it held; those runs are flown again one at a
    time, so that a run dying alone is the one that kills its process: it is recorded as failed after
    dying alone twice. Dask retries a run whose worker died on other workers by itself and reports it
    only when it keeps killing them: it is recorded as failed at once. A group under a dying worker is
    split into its runs first, so that only the run that kills its process is recorded so."""
    queue: deque[Task | TaskGroup] = deque(tasks)
    inflight: dict[cf.Future, Task | TaskGroup] = {}
    solo: set[str] = set()  # runs held by a pool that broke: flown alone until they finish
    deaths: Counter[str] = Counter()

    def dead(t: Task, exc: BaseException) -> None:
        rec = failure_record(t, f"the worker process died while flying this run ({one_line(exc)})", 0.0)
        publish_death(t, rec)
        on_record(rec)

    def runs_of(u: Task | TaskGroup) -> tuple[Task, ...]:
        return u.tasks if isinstance(u, TaskGroup) else (u,)

    while queue or inflight:
        while queue and len(inflight) < backend.window:
            if inflight and (queue[0].run.key in solo or any(t.run.key in solo for t in inflight.values())):
                break
            t = queue.popleft()
            inflight[backend.executor.submit(fn, t)] = t
        finished, _ = cf.wait(inflight, return_when=cf.FIRST_COMPLETED)
        broken: list[tuple[Task | TaskGroup, BaseException]] = []
        for fut in finished:
            t = inflight.pop(fut)
            try:
                rec = fut.result()
            except Exception as exc:  # noqa: BLE001 - sorted into worker deaths and executor failures
                from harness.campaigns.backends import is_worker_death

                if not is_worker_death(exc):
                    raise SweepStopped(f"the executor failed on run {t.run.key}: {one_line(exc)}") from exc
                broken.append((t, exc))
                continue
            for r in (rec if isinstance(rec, list) else [rec]):
                on_record(r)
        if not broken:
            continue
        if backend.restart is None:
            for t, err in broken:
                if isinstance(t, TaskGroup):  # which of its runs killed the worker: fly them one by one
                    queue.extendleft(reversed(t.tasks))
                else:
                    dead(t, err)
            continue
        # the pool is gone, and with it every run it held
        lost = [(r, err) for u, err in broken for r in runs_of(u)]
        lost += [(r, broken[0][1]) for u in inflight.values() for r in runs_of(u)]
        inflight.clear()
        if len(lost) == 1:  # it was flying alone: its own death
            t, err = lost[0]
            deaths[t.run.key] += 1
            if deaths[t.run.key] >= 2:
                dead(t, err)
            else:
                solo.add(t.run.key)
                queue.appendleft(t)
        else:
            for t, _ in reversed(lost):
                solo.add(t.run.key)
                queue.appendleft(t)
        backend.executor = _restart(backend)


def _restart(backend: Backend) -> cf.Executor:
    if backend.restart is None:
        raise SweepStopped("the executor has no workers left")
    backend.executor.shutdown(wait=False, cancel_futures=True)
    return backend.restart()


def sweep(campaign: str | Path, out: str | Path | None = None, workers: int = 1, dask: str | None = None,
          resume: bool = False, quiet: bool = False, stream: IO[str] | None = None,
          trusted_planners: tuple[str, ...] = (), max_runs: int = cmp.MAX_RUNS) -> int:
    """Run a campaign into out; returns the exit code. Bad input raises ScenarioError (one line)."""

    stream = stream or sys.stderr
    plan = cmp.load(campaign, tuple(trusted_planners), max_runs)
    out = Path(out) if out else Path("runs") / f"sweep-{label_for_path(plan.campaign.name)}"
    check_backend_args(workers, dask)
    existed = out.exists()
    fresh = not existed or (out.is_dir() and not any(out.iterdir()))
    log, done, warnings = open_out_dir(out, plan, resume)
    for w in warnings:
        print(f"harness sweep: {w}", file=stream)
    pending = [t for t in tasks_for(plan, out / "runs") if t.run.key not in done]
    records = list(done.values())
    progress = RunProgress(len(plan.runs), len(done), sum(1 for r in records if r.get("failure")), stream, quiet)
    code = 0
    backend = None
    try:
        if pending:
            units = group_tasks(pending)
            try:
                # no more local workers than there is work for: each is a process with JSBSim and HiGHS loaded
                backend = open_backend(min(workers, len(units)), dask)
            except CampaignError:
                if fresh:  # nothing flown yet: leave no directory that a re-run would need --resume for
                    _undo_fresh(out, existed)
                raise
            groups = [u for u in units if isinstance(u, TaskGroup)]
            shared = f" ({sum(len(g.tasks) for g in groups)} of them in {len(groups)} groups that share their " \
                     f"linear twin or first planner step)" if groups else ""
            progress.note(f"harness sweep: {plan.campaign.name}: {len(pending)} of {len(plan.runs)} runs to fly{shared} "
                          f"on {backend.description}; output in {out}")

            def on_record(rec: dict) -> None:
                log.append(rec)
                records.append(rec)
                progress.update(rec)

            drive(backend, units, on_record)
    except KeyboardInterrupt:
        code = 130
    except SweepStopped as exc:
        print(f"harness sweep: stopped: {exc}; the finished runs are kept: continue with --resume", file=stream)
        code = 1
    finally:
        progress.close()
        if backend is not None:
            backend.close(cancel=code != 0)
    summary = summarize(plan, records, str(out))
    atomic_write(out / "summary.json", json.dumps(summary, indent=1))
    keys = {x.key for x in plan.runs}
    try:
        summary_report.write_report(out, summary, [r for r in records if r["key"] in keys])
    except Exception as exc:  # noqa: BLE001 - the runs are stored; a failing report must not read as bad input
        if os.environ.get("HARNESS_DEBUG"):
            raise
        print(f"harness sweep: internal error writing the report ({one_line(exc)[:240]}); "
              f"the {summary['runs_done']} finished runs are recorded in {out}: --resume writes the report again",
              file=stream)
        return 1
    if not quiet:
        print_summary(summary, out, stream=sys.stdout)
    if code == 130:
        print(f"harness sweep: interrupted; {summary['runs_done']} of {summary['runs_total']} runs are recorded in "
              f"{out}: continue with --resume", file=stream)
        return 130
    return code or (1 if summary["runs_failed"] or summary["runs_pending"] else 0)


def _undo_fresh(out: Path, existed: bool) -> None:
    """Remove what open_out_dir wrote into a directory that was new or empty."""
    import shutil

    for p in out.iterdir():
        shutil.rmtree(p) if p.is_dir() else p.unlink()
    if not existed:
        out.rmdir()


def print_summary(summary: dict, out: Path, stream: IO[str]) -> None:
    s = summary
    print(f"{s['campaign']}: {s['runs_done']}/{s['runs_total']} runs, {s['runs_failed']} failed", file=stream)
    for g in s["groups"]:
        label = ", ".join(f"{k.rsplit('.', 1)[-1]}={json.dumps(v)}" for k, v in g["axes"].items()) or "all"
        parts = []
        for w, st in g["worlds"].items():
            ci = st["held_wilson95"]
            rate = "n/a" if st["held_rate"] is None else f"{st['held_rate']:.0%} [{ci[0]:.0%}, {ci[1]:.0%}]"
            parts.append(f"{w} held {st['held']}/{st['n']} {rate}")
        print(f"  {label:<32} " + "; ".join(parts), file=stream)
    print(f"report: {out / 'report.md'}", file=stream)


def cmd_sweep(args) -> int:
    """The CLI handler: ``harness sweep`` arguments to :func:`sweep`."""
    return sweep(args.campaign, args.out, args.workers, args.dask, args.resume, args.quiet,
                 trusted_planners=tuple(args.trust_planner), max_runs=args.max_runs)
