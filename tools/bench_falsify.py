"""Measure `harness falsify` on shipped search files: per search, the verdict, the worst robustness of each
arm and where it was reached, how soon the search reached random search's final worst value, and the wall
time, written to tools/results/falsify_<name>.json with the command and the machine's load.

    python -m tools.bench_falsify searches/cross5_robust_twin.yaml [more.yaml ...] [--budget N] [--workers 2]

Run it under `flock /tmp/bench.lock` on a shared machine. Each search runs into a fresh directory
(runs/bench-falsify-<name>); nothing here changes the searches' results, which are fixed by their seeds.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def bench(search: Path, budget: int | None, workers: int) -> dict:
    name = search.stem
    out = ROOT / "runs" / f"bench-falsify-{name}"
    shutil.rmtree(out, ignore_errors=True)
    # this checkout's harness (python -m from ROOT), so that a frozen worktree measures its own code
    cmd = [sys.executable, "-m", "harness.cli", "falsify", str(search.relative_to(ROOT)), "--out",
           str(out.relative_to(ROOT)), "--workers", str(workers), "--quiet"]
    if budget is not None:
        cmd += ["--budget", str(budget)]
    load0 = os.getloadavg()
    t0 = time.perf_counter()
    code = subprocess.run(cmd, cwd=ROOT).returncode
    wall = time.perf_counter() - t0
    if not (out / "summary.json").is_file():
        return {"search": name, "command": " ".join(["harness"] + cmd[3:]), "exit_code": code, "wall_s": round(wall, 1),
                "statement": f"{name}: the search stopped (exit {code}) before its summary"}
    summary = json.loads((out / "summary.json").read_text())
    trials = [json.loads(line) for line in (out / "trials.jsonl").read_text().splitlines()]
    arms = {a: {k: v for k, v in s.items() if k != "curve"} for a, s in summary["arms"].items()}
    for a in arms:
        rs = [t for t in trials if t["arm"] == a]
        arms[a]["min_margins"] = {m: min((t["margins"][m] for t in rs if t.get("margins") and t["margins"][m] is not None),
                                         default=None) for m in ("separation", "assumption", "arrival_spread")}
    return {"search": name, "command": " ".join(["harness"] + cmd[3:]), "exit_code": code, "budget": summary["budget"],
            "falsified": summary["falsified"], "statement": summary["statement"], "arms": arms,
            "worst": summary["worst"], "wall_s": round(wall, 1),
            "evaluations": len(trials), "s_per_evaluation": round(wall / max(1, len(trials)), 2),
            "loadavg_before": load0, "loadavg_after": os.getloadavg(), "cpus": os.cpu_count()}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("searches", nargs="+", type=Path)
    ap.add_argument("--budget", type=int, default=None)
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args(argv)
    for s in args.searches:
        res = bench((ROOT / s).resolve() if not s.is_absolute() else s, args.budget, args.workers)
        dest = ROOT / "tools" / "results" / f"falsify_{s.stem}.json"
        dest.write_text(json.dumps(res, indent=1) + "\n")
        print(f"{res['statement']} ({res.get('evaluations')} evaluations, {res['wall_s']} s) -> {dest.relative_to(ROOT)}",
              flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
