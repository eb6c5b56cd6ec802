"""Mutation testing of the modules that decide verdicts and guarantees, with cosmic-ray.

    flock /tmp/bench.lock python tools/mutation_run.py [--module PATH ...] [--out tools/results/mutation.json]

Each module is mutated by cosmic-ray (``cosmic-ray init`` / ``exec``, its local distributor) in a scratch
copy of the tree (cosmic-ray edits the file in place: never in the working tree), and after each mutation
its targeted selection of fast tests runs (:data:`MODULES`). Only the operators that model a plausible
one-line mistake run (:data:`OPERATORS`: a sign, a scale, a boundary, a negated or dropped condition, a
constant off by one, a loop that never runs); the rest of cosmic-ray's operators are skipped. A surviving
mutant that cannot change any result is listed in :data:`EQUIVALENT` with why, and left out of the score
(killed / (killed + survived)). The report (JSON) gives per module the counts, the survivors (line, operator,
diff) and the equivalents with their reasons. Slow (minutes per module): not part of the test suite.
Needs the ``mutation`` extra (pip install -e '.[mutation]').
"""
from __future__ import annotations

import argparse
import json
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "tools" / "results" / "mutation.json"

_T = "tests/"
MODULES: dict[str, tuple[str, ...]] = {  # in the order they run (the largest, separation, after the others)
    "harness/analysis/verdict.py": (_T + "analysis/test_analysis.py", _T + "analysis/test_off_nominal.py"),
    "harness/analysis/audit.py": (_T + "analysis/test_analysis.py", _T + "analysis/test_off_nominal.py"),
    "planners/model/margins.py": (_T + "planners/test_planner_margins.py", _T + "planners/test_margins_edges.py",
                                  _T + "planners/test_candidate_checks.py"),
    "harness/analysis/separation.py": (_T + "analysis/test_analysis.py", _T + "analysis/test_off_nominal.py",
                                       _T + "sim/test_linear_world.py"),
    "planners/dmpc/candidate.py": (_T + "planners/test_candidate_checks.py",),
    "harness/campaigns/store.py": (_T + "campaigns/test_store_resume.py",),
}

OPERATORS = re.compile(
    r"core/(ReplaceBinaryOperator_(Add_Sub|Sub_Add|Mul_Div|Div_Mul|Add_Mul|Mul_Add|Pow_Mul)"
    r"|ReplaceComparisonOperator_(Lt_LtE|LtE_Lt|Gt_GtE|GtE_Gt|Lt_Gt|Gt_Lt|LtE_GtE|GtE_LtE|Eq_NotEq|NotEq_Eq"
    r"|Is_IsNot|IsNot_Is|In_NotIn|NotIn_In)"
    r"|ReplaceUnaryOperator_(USub_UAdd|Delete_USub|Delete_Not)"
    r"|NumberReplacer|ZeroIterationForLoop|ReplaceAndWithOr|ReplaceOrWithAnd|AddNot|ReplaceTrueWithFalse"
    r"|ReplaceFalseWithTrue|ReplaceBreakWithContinue|ReplaceContinueWithBreak)$")

# (module, operator, the mutated line as written, stripped) -> why no result can change
_NONEMPTY = "a series row exists only once a step was audited, so r.size >= 1 wherever this is read"
EQUIVALENT: dict[tuple[str, str, str], str] = {
    ("harness/analysis/audit.py", "core/ReplaceComparisonOperator_Lt_LtE", "if abs(t_s - first_t_s) < 1e-9:"):
        "step times are multiples of T_s: a difference of exactly 1e-9 s never occurs",
    ("harness/analysis/audit.py", "core/ReplaceComparisonOperator_Lt_LtE",
     "if last_t_s is not None and abs(t_s - last_t_s) < 1e-9:"):
        "step times are multiples of T_s: a difference of exactly 1e-9 s never occurs",
    ("harness/analysis/audit.py", "core/NumberReplacer",
     "lo = np.flatnonzero(sp < lim.v_min_mps * (1 - SPEED_TOL)) if lim.v_min_mps > 0 else np.zeros(0, int)"):
        "v_min >= 0 (VehicleLimits is validated); with v_min = 0 no speed is below it either way",
    ("harness/analysis/audit.py", "core/NumberReplacer",
     '"max_w_inf_mps2": float(s["w_inf_mps2"].max()) if r.size else 0.0,'): _NONEMPTY,
    ("harness/analysis/audit.py", "core/NumberReplacer", '"max_ratio": float(r.max()) if r.size else 0.0,'): _NONEMPTY,
    ("harness/analysis/audit.py", "core/NumberReplacer",
     '"max_accel_inf_mps2": float(s["accel_inf_mps2"].max()) if r.size else 0.0,'): _NONEMPTY,
    ("planners/model/margins.py", "core/NumberReplacer", "n = M.shape[1]"):
        "every matrix it is given is 2 x 2 (P, S, K times L_K^i B)",
    ("planners/model/margins.py", "core/ReplaceTrueWithFalse", "@dataclass(frozen=True)"):
        "nothing assigns to a Margins after it is built; frozen only guards against that",
    ("planners/model/margins.py", "core/NumberReplacer", "return float(self.a[min(j, len(self.a) - 1)])"):
        "the margins are constant from j = 2 and have n_steps + 3 >= 4 entries: the last two are equal",
    ("planners/model/margins.py", "core/NumberReplacer", "return float(self.d[min(j, len(self.d) - 1)])"):
        "the margins are constant from j = 2 and have n_steps + 3 >= 4 entries: the last two are equal",
    ("harness/campaigns/store.py", "core/NumberReplacer",
     '"runs": len(plan.runs), "keys": [r.key for r in plan.runs]}, indent=1))'):
        "the JSON indentation of campaign.json: the same document",
    ("harness/campaigns/store.py", "core/ReplaceTrueWithFalse", '(out / "runs").mkdir(parents=True, exist_ok=True)'):
        "DIR itself exists by then (campaign.json was just written into it)",
}


def _copy_tree(dst: Path) -> None:
    """The working tree's tracked and new (not ignored) files, as they are now, into dst."""
    names = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"], cwd=ROOT,
                           check=True, capture_output=True).stdout.decode().split("\0")
    for n in filter(None, names):
        src = ROOT / n
        if src.is_file():
            (dst / n).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst / n)


def _test_command(tests: tuple[str, ...]) -> str:
    # pytest's plugin autoload costs about half of each short run; these tests need none of the plugins
    return " ".join(["env", "PYTEST_DISABLE_PLUGIN_AUTOLOAD=1", sys.executable, "-m", "pytest", "-x", "-q",
                     "-p", "no:cacheprovider", "-m", "'not slow'", *tests])


def _config(module: str, tests: tuple[str, ...], timeout_s: float) -> str:
    return (f'[cosmic-ray]\nmodule-path = "{module}"\ntimeout = {timeout_s}\nexcluded-modules = []\n'
            f'test-command = "{_test_command(tests)}"\n\n[cosmic-ray.distributor]\nname = "local"\n')


def _skip_other_operators(db: Path, limit: int | None, sample: int | None, seed: int) -> int:
    """Mark every work item whose operator is not in OPERATORS as skipped, and of the rest all but the
    first ``limit`` (a smoke check) or all but a random ``sample`` (drawn with ``seed``: the same mutants
    every run); returns how many run."""
    from cosmic_ray.work_db import WorkDB, use_db
    from cosmic_ray.work_item import WorkerOutcome, WorkResult

    with use_db(str(db), WorkDB.Mode.open) as wdb:
        items = sorted(wdb.work_items, key=lambda i: (i.mutations[0].start_pos, i.mutations[0].operator_name,
                                                      i.mutations[0].occurrence))
        run = [i.job_id for i in items if all(OPERATORS.match(m.operator_name) for m in i.mutations)]
        if limit is not None:
            run = run[:limit]
        if sample is not None and sample < len(run):
            run = random.Random(seed).sample(run, sample)
        keep = set(run)
        wdb.set_multiple_results([i.job_id for i in items if i.job_id not in keep],
                                 WorkResult(worker_outcome=WorkerOutcome.SKIPPED))
    return len(keep)


def _collect(db: Path, module: str, source: list[str]) -> dict[str, Any]:
    from cosmic_ray.work_db import WorkDB, use_db
    from cosmic_ray.work_item import TestOutcome, WorkerOutcome

    killed, survived, equivalent, other = 0, [], [], []
    with use_db(str(db), WorkDB.Mode.open) as wdb:
        for item, res in wdb.completed_work_items:
            if res.worker_outcome == WorkerOutcome.SKIPPED:
                continue
            m = item.mutations[0]
            line = source[m.start_pos[0] - 1].strip()
            entry = {"line": m.start_pos[0], "operator": m.operator_name, "occurrence": m.occurrence, "code": line}
            if res.worker_outcome != WorkerOutcome.NORMAL or res.test_outcome == TestOutcome.INCOMPETENT:
                other.append({**entry, "outcome": str(res.worker_outcome), "test_outcome": str(res.test_outcome)})
            elif res.test_outcome == TestOutcome.KILLED:
                killed += 1
            elif (module, m.operator_name, line) in EQUIVALENT:
                equivalent.append({**entry, "why": EQUIVALENT[(module, m.operator_name, line)]})
            else:
                survived.append({**entry, "diff": res.diff})
    # a mutant that crashes the tests or times out is caught: it counts as killed
    killed += len(other)
    live = killed + len(survived)
    return {"killed": killed, "survived": len(survived), "equivalent": len(equivalent),
            "caught_by_error_or_timeout": other, "score": round(killed / live, 4) if live else None,
            "survivors": sorted(survived, key=lambda e: e["line"]), "equivalents": equivalent}


def run_module(work: Path, module: str, timeout_s: float, limit: int | None = None, sample: int | None = None,
               seed: int = 0) -> dict[str, Any]:
    """Mutate one module in the scratch copy ``work`` and run its tests after each mutation."""
    tests = MODULES[module]
    base = subprocess.run(_test_command(tests), shell=True, cwd=work, capture_output=True, text=True)
    if base.returncode != 0:
        raise SystemExit(f"mutation_run: the tests of {module} fail unmutated:\n{base.stdout[-2000:]}")
    stem = module.replace("/", "_").removesuffix(".py")
    cfg, db = work / f"cr-{stem}.toml", work / f"cr-{stem}.sqlite"
    cfg.write_text(_config(module, tests, timeout_s))
    subprocess.run(["cosmic-ray", "init", str(cfg), str(db)], cwd=work, check=True, capture_output=True)
    kept = _skip_other_operators(db, limit, sample, seed)
    print(f"{module}: {kept} mutants, tests: {' '.join(tests)}", flush=True)
    subprocess.run(["cosmic-ray", "exec", str(cfg), str(db)], cwd=work, check=True, capture_output=True)
    out = _collect(db, module, (work / module).read_text().splitlines())
    out["tests"] = list(tests)
    out["mutants_run"] = kept
    out["sampled"] = sample is not None or limit is not None
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--module", action="append", choices=sorted(MODULES),
                    help="a module to mutate (repeatable; default: every module of MODULES)")
    ap.add_argument("--out", type=Path, default=OUT)
    ap.add_argument("--timeout", type=float, default=120.0, help="per mutant test run (s)")
    ap.add_argument("--limit", type=int, default=None, help="only the first N mutants per module (a smoke check)")
    ap.add_argument("--sample", type=int, default=None,
                    help="a random sample of N mutants per module (an estimate of the score in less time)")
    ap.add_argument("--seed", type=int, default=0, help="the sample's seed")
    args = ap.parse_args(argv)
    if shutil.which("cosmic-ray") is None:
        print("mutation_run: cosmic-ray is not installed: pip install -e '.[mutation]'", file=sys.stderr)
        return 2
    modules = args.module or list(MODULES)
    report: dict[str, Any] = {"tool": "cosmic-ray", "operators": OPERATORS.pattern, "modules": {}}
    old = json.loads(args.out.read_text()) if args.out.is_file() else {}
    report["modules"] = {k: v for k, v in old.get("modules", {}).items() if k in MODULES and k not in modules}
    with tempfile.TemporaryDirectory(prefix="mutation-") as tmp:
        work = Path(tmp)
        _copy_tree(work)
        for m in modules:
            t0 = time.monotonic()
            r = run_module(work, m, args.timeout, args.limit, args.sample, args.seed)
            # conditions of the measurement (the counts do not depend on them)
            r["wall_s"], r["load_avg_1min"] = round(time.monotonic() - t0, 1), round(os.getloadavg()[0], 2)
            report["modules"][m] = r
            print(f"{m}: killed {r['killed']}, survived {r['survived']}, equivalent {r['equivalent']}, "
                  f"score {r['score']}", flush=True)
            _write(report, args.out)  # after each module: a run stopped part-way keeps what it measured
    t = report["total"]
    print(f"mutation score {t['score']} ({t['killed']} killed / {t['killed'] + t['survived']} non-equivalent) -> {args.out}")
    return 0


def _write(report: dict[str, Any], out: Path) -> None:
    """The totals over the modules measured so far, and the report written atomically."""
    mods = report["modules"].values()
    k, s = sum(r["killed"] for r in mods), sum(r["survived"] for r in mods)
    report["total"] = {"killed": k, "survived": s, "equivalent": sum(r["equivalent"] for r in mods),
                       "score": round(k / (k + s), 4) if k + s else None}
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp_out = out.with_suffix(".json.tmp")
    tmp_out.write_text(json.dumps(report, indent=1) + "\n")
    tmp_out.replace(out)

if __name__ == "__main__":
    sys.exit(main())
