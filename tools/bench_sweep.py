"""Benchmark of campaign execution: runs per hour with 1 and 2 local workers and a 2-worker Dask cluster,
parallel efficiency, and the per-run overhead of each executor against the run itself.

    python tools/bench_sweep.py [--runs 24] [--scenario scenarios/headon2.yaml] [--world linear]
                                [--duration S] [--set KEY.PATH=VALUE ...] [--out tools/results/bench_sweep.json]

Each configuration flies the same campaign (the scenario, --runs seeds) through the sweep's own loop
(harness.campaigns.sweep.drive, the code path of ``harness sweep``), into a fresh directory. Figures:

- startup_s: opening the executor (starting the LocalCluster and its workers; a process pool spawns
  its workers at the first submission, so its start is in the first runs);
- steady runs per hour: after every worker's first run (which pays the imports), completions per
  hour between the slots-th and the last completion;
- efficiency_2 = steady rate with 2 workers / (2 x steady rate with 1 worker);
- overhead_per_run_s = slots x (steady time between completions) - mean time a run spends inside
  its worker (steady runs): what the executor adds to each run (pickling, scheduling, the sweep's own bookkeeping),
  also as a percentage of the mean run.
- with the JSBSim world: jsbsim_vs_bare, the median over the steady runs of the world's wall time per
  simulated second over bare JSBSim stepping's (the scenario's aircraft alone, tools/bench_harness.py,
  measured before and after the sweeps, their mean): what one run of a campaign costs against the FDM it
  flies, planner included.

Wall-clock figures: run it on a quiet machine (they mean little while other work shares the cores);
loadavg at start and end is recorded beside them.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from harness.campaigns import spec as cmp  # noqa: E402
from harness.campaigns.backends import open_backend  # noqa: E402
from harness.campaigns.groups import group_tasks  # noqa: E402
from harness.campaigns.store import open_out_dir  # noqa: E402
from harness.campaigns.sweep import drive, tasks_for  # noqa: E402


def bench_one(camp: Path, out: Path, workers: int, dask: str | None) -> dict:
    plan = cmp.load(camp)
    log, _, _ = open_out_dir(out, plan, resume=False)
    tasks = group_tasks(tasks_for(plan, out / "runs"))
    t0 = time.perf_counter()
    backend = open_backend(workers, dask)
    startup = time.perf_counter() - t0
    done_at: list[float] = []
    recs: list[dict] = []

    def on_record(rec: dict) -> None:
        log.append(rec)
        recs.append(rec)
        done_at.append(time.perf_counter())

    t1 = time.perf_counter()
    try:
        drive(backend, tasks, on_record)
    finally:
        backend.close()
    total = time.perf_counter() - t1
    slots = backend.slots
    failed = sum(1 for r in recs if r.get("failure"))
    steady_n = len(done_at) - slots
    steady_span = done_at[-1] - done_at[slots - 1] if steady_n > 0 else None
    interval = steady_span / steady_n if steady_n > 0 and steady_span > 0 else None
    # the runs of the steady part: each worker's first run also pays the imports
    steady = recs[slots:] if steady_n > 0 else recs
    run_mean = sum(r["wall_s"] for r in steady) / len(steady)
    overhead = slots * interval - run_mean if interval is not None else None
    cost = _world_cost(out / "runs", steady, "jsbsim")
    return {"executor": backend.description, "slots": slots, "runs": len(recs), "failed": failed,
            "jsbsim_wall_per_sim_s": cost,
            "startup_s": startup, "flying_s": total,
            "runs_per_hour_total": 3600.0 * len(recs) / (startup + total),
            "runs_per_hour_steady": 3600.0 / interval if interval else None,
            "run_mean_s": run_mean, "overhead_per_run_s": overhead,
            "overhead_pct_of_run": 100.0 * overhead / run_mean if overhead is not None else None}


def _world_cost(runs_dir: Path, recs: list[dict], world: str) -> float | None:
    """Median over ``recs`` of ``world``'s wall seconds per simulated second (its report's sim_time_s)."""
    per = []
    for r in recs:
        w = (r.get("worlds") or {}).get(world)
        if r.get("failure") or not w:
            continue
        sim = json.loads((runs_dir / r["key"] / "report.json").read_text())["worlds"][world]["sim_time_s"]
        if sim > 0:
            per.append(w["wall_s"] / sim)
    return float(statistics.median(per)) if per else None


def _bare_s_per_sim_s(scenario: Path, repeat: int = 3) -> float:
    """Bare JSBSim stepping of the scenario's aircraft, wall seconds per simulated second (fastest of
    ``repeat`` runs of 300 simulated seconds)."""
    from harness.scenario import model as sc
    from harness.sim.run_worlds import load_profiles
    from tools.bench_harness import bare

    scn = sc.load(scenario)
    profiles = load_profiles(scn)
    return min(bare(scn, profiles, 300.0) for _ in range(repeat)) / 300.0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=24, help="runs per configuration (seeds of the scenario)")
    ap.add_argument("--scenario", default="scenarios/headon2.yaml")
    ap.add_argument("--world", choices=["linear", "jsbsim", "both"], default="linear")
    ap.add_argument("--duration", type=float, default=None, help="override simulation.duration_s (s)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY.PATH=VALUE",
                    help="a fixed override of every run (the campaign's set:), value parsed as YAML; repeatable")
    ap.add_argument("--configs", default="local:1,local:2,dask:2",
                    help="comma list of local:N (process pool) and dask:N (LocalCluster) to measure")
    ap.add_argument("--out", default="tools/results/bench_sweep.json")
    args = ap.parse_args(argv)
    try:
        import distributed  # noqa: F401
    except ImportError:
        if "dask:" in args.configs:
            print("bench_sweep: the dask configurations need Dask distributed: pip install -e '.[dask]'", file=sys.stderr)
            return 2
    scenario = Path(args.scenario).resolve()
    fixed = {}
    for item in args.set:
        key, sep, value = item.partition("=")
        if not sep or not key:
            print(f"bench_sweep: --set {item!r}: expected KEY.PATH=VALUE", file=sys.stderr)
            return 2
        fixed[key] = yaml.safe_load(value)
    if args.duration:
        fixed["simulation.duration_s"] = args.duration
    results = {"scenario": str(args.scenario), "world": args.world, "runs": args.runs, "set": fixed,
               "cpus": os.cpu_count(), "loadavg_start": os.getloadavg(), "configs": {}}
    # bare stepping before and after the sweeps, their mean the reference: this machine's speed drifts by
    # 20 % within minutes, and a sweep takes some
    bare_before = _bare_s_per_sim_s(scenario) if args.world in ("jsbsim", "both") else None
    with tempfile.TemporaryDirectory(prefix="bench_sweep-") as tmp:
        camp = Path(tmp) / "bench.yaml"
        data = {"name": "bench_sweep", "base": str(scenario), "seeds": args.runs, "worlds": args.world,
                "keep": "report"}
        if fixed:
            data["set"] = fixed
        camp.write_text(yaml.safe_dump(data))
        for cfg in args.configs.split(","):
            kind, n = cfg.split(":")
            n = int(n)
            res = bench_one(camp, Path(tmp) / cfg.replace(":", "_"), n if kind == "local" else 1,
                            f"local:{n}" if kind == "dask" else None)
            results["configs"][cfg] = res
            print(f"{cfg:>8}: {res['runs']} runs ({res['failed']} failed), startup {res['startup_s']:.1f} s, "
                  f"steady {res['runs_per_hour_steady'] or float('nan'):.0f} runs/h, run {res['run_mean_s']:.2f} s, "
                  f"overhead {res['overhead_per_run_s'] if res['overhead_per_run_s'] is not None else float('nan'):+.3f} s/run "
                  f"({res['overhead_pct_of_run'] if res['overhead_pct_of_run'] is not None else float('nan'):+.1f} %)", flush=True)
    if bare_before is not None:
        bare_after = _bare_s_per_sim_s(scenario)
        bare_s = (bare_before + bare_after) / 2.0
        results["bare_jsbsim_s_per_sim_s"] = {"before": bare_before, "after": bare_after, "mean": bare_s}
        for cfg, res in results["configs"].items():
            if res["jsbsim_wall_per_sim_s"]:
                res["jsbsim_vs_bare"] = res["jsbsim_wall_per_sim_s"] / bare_s
                print(f"{cfg:>8}: the JSBSim world {res['jsbsim_wall_per_sim_s'] * 1000:.1f} ms wall per simulated s at "
                      f"the median, {res['jsbsim_vs_bare']:.1f}x bare stepping ({bare_before * 1000:.1f} ms before the "
                      f"sweeps, {bare_after * 1000:.1f} ms after)", flush=True)
    c = results["configs"]
    r1, r2 = (c.get("local:1") or {}).get("runs_per_hour_steady"), (c.get("local:2") or {}).get("runs_per_hour_steady")
    rd = (c.get("dask:2") or {}).get("runs_per_hour_steady")
    results["efficiency_local_2"] = r2 / (2 * r1) if r1 and r2 else None
    results["efficiency_dask_2"] = rd / (2 * r1) if r1 and rd else None
    results["loadavg_end"] = os.getloadavg()
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(results, indent=1))
    fmt = lambda x: "n/a" if x is None else f"{100 * x:.0f} %"  # noqa: E731
    print(f"parallel efficiency at 2 workers: local {fmt(results['efficiency_local_2'])}, "
          f"dask {fmt(results['efficiency_dask_2'])}; loadavg {results['loadavg_start'][0]:.1f} -> "
          f"{results['loadavg_end'][0]:.1f}; written {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
