"""``harness falsify SEARCH``: search a scenario's envelope for the worst case of a requirement.

The optimizer (nevergrad, or uniform random search) is asked ``optimizer.batch`` points at a time; each
point becomes an ordinary run (the base scenario with the point's overrides and a seed derived as in
campaigns) flown on the campaign's executors (local worker processes or Dask: harness/campaigns/
backends.py and the sweep's driver), judged in the worker (harness/falsify/evaluate.py), logged in
trials.jsonl by this process, and told back in the batch's order once the batch is done, so the points
asked depend on the seed and the results only, never on which worker finished first. With
``baseline: random`` a uniform random search of the same budget follows. Then the worst evaluation is
flown again as a complete run directory, ``worst/``, with the command that replays it, and report.md
is written (harness/falsify/falsify_report.py).

Resume after a kill: the optimizer is deterministic given its seed and its tells, so the search is
replayed from the start; points already in trials.jsonl (the same key and task hash) are told their
logged result instead of being flown again.

Exit codes: 0 the search ran to its budget (falsified or not: report.md says), 1 it stopped early or
evaluations failed, 2 bad input, 130 interrupted.
"""
from __future__ import annotations

import argparse
import hashlib
import json
import sys
from pathlib import Path
from typing import IO, Any

from harness.campaigns.spec import RunSpec
from harness.campaigns.worker import Task
from harness.falsify.evaluate import EvalTask
from harness.falsify.search_spec import FalsifyError, SearchPlan

# Outputs an evaluation need not write (the flight is the same without them; the worst is flown whole)
QUIET_OUTPUTS = ("outputs.recording=false", "outputs.plots=false", "outputs.tlog=false")
PREFIX = {"search": "s", "random": "r"}


def add_parser(sub) -> argparse.ArgumentParser:
    """Add the ``falsify`` sub-command to the harness CLI's sub-parsers."""
    f = sub.add_parser("falsify", help="search a scenario's envelope for the worst case of a requirement")
    f.add_argument("search", help="search YAML (see searches/ and docs/falsification.md)")
    f.add_argument("--out", default=None, help="search directory (default: runs/falsify-<search name>)")
    f.add_argument("--budget", type=int, default=None, help="evaluations per arm (default: the file's budget)")
    f.add_argument("--workers", type=int, default=1, help="local worker processes (default 1)")
    f.add_argument("--dask", default=None, metavar="ADDRESS|local:N",
                   help="run on a Dask cluster: a scheduler address or local:N workers")
    f.add_argument("--resume", action="store_true", help="continue the search in --out")
    f.add_argument("--trust-planner", action="append", default=[], metavar="MODULE",
                   help="allow the base scenario's planner to be imported from MODULE (module:Class planners)")
    f.add_argument("--quiet", action="store_true", help="no progress output")
    return f


def trial_hash(fp: str, key: str, overrides: tuple[str, ...], gen: dict[str, Any], world: str) -> str:
    blob = {"fp": fp, "key": key, "overrides": list(overrides), "gen": gen, "world": world}
    return hashlib.sha256(json.dumps(blob, sort_keys=True, default=str).encode()).hexdigest()[:12]


def _collector(got: dict[str, dict]):
    def on_record(rec: dict) -> None:
        got[rec["key"]] = rec

    return on_record


class Searcher:
    """The state of one search: plan, adversary, log, records and the executor (opened when needed)."""

    def __init__(self, plan: SearchPlan, out: Path, budget: int, log, done: dict, workers: int, dask: str | None,
                 stream: IO[str], quiet: bool) -> None:
        from harness.falsify.adversary import adversary_for
        from harness.falsify.search_spec import build

        self.plan, self.out, self.budget, self.log, self.done = plan, out, budget, log, done
        self.workers, self.dask, self.stream, self.quiet = workers, dask, stream, quiet
        self.fp = plan.fingerprint(budget)
        self.adv = adversary_for(plan, build(plan, {}, None, "check", f"{plan.source}: base"))
        self.backend = None
        self.records: list[dict[str, Any]] = []

    def note(self, text: str) -> None:
        if not self.quiet:
            print(text, file=self.stream, flush=True)

    def eval_task(self, key: str, point: dict[str, Any], vec) -> tuple[EvalTask, list[str]]:
        from harness.falsify.search_spec import point_overrides

        adv_ovs = self.adv.overrides(vec) if self.adv is not None else None
        ovs, gen = point_overrides(self.plan, point, adv_ovs, key)
        s = self.plan.search
        run = RunSpec(key, dict(point), self.plan.scenario_seed(key), tuple(ovs) + QUIET_OUTPUTS, gen)
        h = trial_hash(self.fp, key, tuple(ovs), gen, s.world)
        task = Task(run, self.plan.base_raw, self.plan.generator, (s.world,), "full",
                    str((self.out / "trials").resolve()), f"{self.plan.source}: evaluation {key}", h,
                    self.plan.trusted_planners)
        return EvalTask(task, s.requirement, s.world), ovs

    def _backend(self):
        if self.backend is None:
            from harness.campaigns.backends import open_backend

            self.backend = open_backend(self.workers, self.dask)
            self.note(f"harness falsify: {self.plan.search.name}: flying on {self.backend.description}; "
                      f"output in {self.out}")
        return self.backend

    def run_arm(self, arm: str, optimizer: str) -> None:
        from harness.campaigns.spec import derive_seed
        from harness.campaigns.sweep import drive
        from harness.falsify.evaluate import evaluate_unit
        from harness.falsify.optimizers import make_arm

        s = self.plan.search
        opt = make_arm(optimizer, dict(s.space), self.adv.size if self.adv else 0,
                       derive_seed(s.seed, f"optimizer:{arm}"), self.budget, s.optimizer.batch)
        start = self.adv.heuristic() if self.adv is not None else None
        if start is not None and hasattr(opt, "suggest"):
            opt.suggest(start)  # the optimizer's first point: the known heuristic (random search takes none)
        best = None
        for n0 in range(0, self.budget, s.optimizer.batch):
            asked = [opt.ask() for _ in range(min(s.optimizer.batch, self.budget - n0))]
            batch, todo = [], []
            for i, (handle, point, vec) in enumerate(asked):
                key = f"{PREFIX[arm]}{n0 + i + 1:05d}"
                et, ovs = self.eval_task(key, point, vec)
                batch.append((key, handle, point, vec, et, ovs))
                old = self.done.get(key)
                if old is not None and old.get("task") != et.task_hash:
                    raise FalsifyError(f"--out {self.out}: evaluation {key} in trials.jsonl was flown with other "
                                       "settings (the search or its base scenario changed); choose another --out")
                if old is None:
                    todo.append(et)
            got: dict[str, dict] = {}
            if todo:
                drive(self._backend(), todo, _collector(got), fn=evaluate_unit)
            for n, (key, handle, point, vec, _et, ovs) in enumerate(batch, n0 + 1):
                rec = self.done.get(key)
                if rec is None:
                    rec = self._complete(got[key], arm, optimizer, n, point, vec, ovs)
                    self.log.append(rec)
                    self.done[key] = rec
                self.records.append(rec)
                loss = rec.get("loss")
                opt.tell(handle, 1.0e9 if loss is None else loss)  # a failed run teaches nothing: far off
                if loss is not None and (best is None or loss < best):
                    best = loss
            self.note(f"  {arm}: {min(n0 + s.optimizer.batch, self.budget)}/{self.budget} evaluations, "
                      f"best robustness {best if best is not None else 'n/a'}")

    def _complete(self, rec: dict, arm: str, optimizer: str, n: int, point: dict, vec, ovs: list[str]) -> dict:
        """The log line: the worker's record with the arm, the point and what the adversary chose."""
        rec = dict(rec)
        rec.update(arm=arm, optimizer=optimizer, index=n, parameters=point, overrides=list(ovs))
        rec.setdefault("robustness", None)
        rec.setdefault("loss", None)
        rec.setdefault("falsified", None)
        if self.adv is not None and vec is not None:
            rec["adversary"] = [round(float(x), 6) for x in vec]
            if hasattr(self.adv, "gusts"):
                rec["gusts"] = self.adv.gusts(vec)
        return rec

    def close(self, cancel: bool) -> None:
        if self.backend is not None:
            self.backend.close(cancel=cancel)


def falsify(search: str | Path, out: str | Path | None = None, budget: int | None = None, workers: int = 1,
            dask: str | None = None, resume: bool = False, quiet: bool = False, stream: IO[str] | None = None,
            trusted_planners: tuple[str, ...] = ()) -> int:
    """Run a search into out; returns the exit code. Bad input raises ScenarioError (one line)."""
    from harness.campaigns.backends import check_backend_args
    from harness.campaigns.sweep import SweepStopped
    from harness.falsify import search_spec
    from harness.falsify.falsify_report import fly_worst, write_outputs
    from harness.falsify.optimizers import make_arm, require_extra
    from harness.falsify.trial_log import open_search_dir
    from harness.outputs.run_directory import label_for_path

    stream = stream or sys.stderr
    require_extra()
    plan = search_spec.load(search, tuple(trusted_planners))
    s = plan.search
    budget = s.budget if budget is None else budget
    if budget < 1:
        raise FalsifyError(f"--budget {budget}: needs at least 1")
    check_backend_args(workers, dask)
    arms = [("search", s.optimizer.name)] + ([("random", "random")] if s.baseline == "random" else [])
    make_arm(s.optimizer.name, {}, 1, 0, budget, s.optimizer.batch)  # an unknown optimizer fails before any write
    out = Path(out) if out else Path("runs") / f"falsify-{label_for_path(s.name)}"
    log, done = open_search_dir(out, plan, budget, resume)
    searcher = Searcher(plan, out, budget, log, done, workers, dask, stream, quiet)
    code = 0
    try:
        for arm, name in arms:
            searcher.run_arm(arm, name)
    except KeyboardInterrupt:
        code = 130
    except SweepStopped as exc:
        print(f"harness falsify: stopped: {exc}; the finished evaluations are kept: continue with --resume", file=stream)
        code = 1
    finally:
        searcher.close(cancel=code != 0)
    if code:
        if code == 130:
            print(f"harness falsify: interrupted; {len(done)} evaluations are recorded in {out}: continue with --resume",
                  file=stream)
        return code
    worst = fly_worst(plan, out, searcher.records, quiet, stream)
    summary = write_outputs(plan, out, budget, searcher.records, worst)
    if not quiet:
        print(summary["statement"], file=sys.stdout)
        print(f"report: {out / 'report.md'}", file=sys.stdout)
    return 1 if summary["failed"] else 0


def cmd_falsify(args) -> int:
    """The CLI handler: ``harness falsify`` arguments to :func:`falsify`."""
    return falsify(args.search, args.out, args.budget, args.workers, args.dask, args.resume, args.quiet,
                   trusted_planners=tuple(args.trust_planner))
