"""Long-route benchmark: random crossings from tools/gen_crossings.py flown in the linear twin with the
shipped planner defaults.

    python tools/bench_routes.py --aircraft 5 --length-km 20-200 --seeds 0-9 --out tools/results/bench_routes.json
    python tools/bench_routes.py --aircraft 5 --length-km 50-50 --seeds 0-4        # per-step time at one length

Per crossing: the verdict, arrivals, planner health (infeasible, budget stops), mean and max extra path
(% of the route), simulated seconds per wall second of the linear world, and the planner's mean and max
step time (s) and deterministic work per step. Timings are this machine's wall clock: run it alone on an
idle machine. The verdicts and the work do not depend on the machine.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def _range(text: str) -> list[int]:
    lo, _, hi = text.partition("-")
    return list(range(int(lo), int(hi or lo) + 1))


def fly(path: Path) -> dict:
    """One crossing in the linear world: its figures (s, m, %)."""
    from harness.analysis.audit import solve_timing
    from harness.analysis.world_analysis import analyse_run
    from harness.scenario import model as sc
    from harness.sim.run_worlds import load_profiles, run_scenario, vehicle_limits

    scn = sc.load(path)
    limits = vehicle_limits(load_profiles(scn))
    t0 = time.perf_counter()
    res = run_scenario(scn, worlds=("linear",))
    wall = time.perf_counter() - t0
    an = analyse_run(res, limits)["linear"]
    w = res.worlds["linear"]
    rep = an.to_dict()
    pe = rep["path_efficiency"]
    h = rep["planner_health"]
    timing = solve_timing(w)
    routes_km = [float(np.sum(np.linalg.norm(np.diff(np.array([[a.start.x_m, a.start.y_m]] +
                                                              [[p.x_m, p.y_m] for p in a.route]), axis=0), axis=1)))
                 / 1000.0 for a in scn.aircraft]
    return {"file": path.name, "aircraft": len(scn.aircraft), "route_km": [round(r, 1) for r in routes_km],
            "verdict": rep["verdict"], "arrived": sum(1 for a in rep["arrivals"].values() if a["reached"]),
            "infeasible": h["infeasible"], "candidate_infeasible": h["candidate_infeasible"], "timeouts": h["timeouts"],
            "fallbacks": h["fallbacks"], "steps": h["steps"],
            "extra_pct_mean": statistics.fmean(p["extra_pct"] for p in pe.values()),
            "extra_pct_max": max(p["extra_pct"] for p in pe.values()),
            "sim_s": w.info["sim_time_s"], "wall_s": wall, "x_real_time": w.info["sim_time_s"] / wall,
            "step_mean_s": timing["step_time_s"]["mean"], "step_max_s": timing["step_time_s"]["max"],
            "work_per_step": h["work_total"] / max(h["steps"], 1)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--aircraft", default="5", help="count or range lo-hi (gen_crossings)")
    ap.add_argument("--length-km", default="20-200")
    ap.add_argument("--seeds", default="0-4", help="generator seeds lo-hi")
    ap.add_argument("--out", default="bench_routes.json")
    args = ap.parse_args()
    from tools import gen_crossings

    rows = []
    with tempfile.TemporaryDirectory() as d:
        for seed in _range(args.seeds):
            p = Path(d) / f"crossing-{seed}.yaml"
            gen_crossings.main(["--aircraft", args.aircraft, "--length-km", args.length_km, "--seed", str(seed),
                                "--out", str(p)])
            r = fly(p)
            r["seed"] = seed
            rows.append(r)
            print(f"  seed {seed}: {r['aircraft']} aircraft, {min(r['route_km']):.0f}-{max(r['route_km']):.0f} km: "
                  f"{r['verdict']}, arrived {r['arrived']}/{r['aircraft']}, infeasible {r['infeasible']}, budget stops "
                  f"{r['timeouts']}, extra path mean {r['extra_pct_mean']:.3f} % max {r['extra_pct_max']:.3f} %, "
                  f"{r['sim_s']:.0f} sim s in {r['wall_s']:.1f} s = {r['x_real_time']:.0f}x real time, "
                  f"step mean {r['step_mean_s'] * 1000:.0f} ms max {r['step_max_s'] * 1000:.0f} ms, "
                  f"work/step {r['work_per_step']:.0f}", flush=True)
    x = sorted(r["x_real_time"] for r in rows)
    summary = {"runs": len(rows), "held": sum(r["verdict"] == "held" for r in rows),
               "all_arrived": sum(r["arrived"] == r["aircraft"] for r in rows),
               "infeasible": sum(r["infeasible"] for r in rows), "timeouts": sum(r["timeouts"] for r in rows),
               "x_real_time_min": x[0], "x_real_time_median": statistics.median(x),
               "x_real_time_aggregate": sum(r["sim_s"] for r in rows) / sum(r["wall_s"] for r in rows),
               "extra_pct_mean": statistics.fmean(r["extra_pct_mean"] for r in rows)}
    print(f"{summary['held']}/{len(rows)} held, {summary['all_arrived']} with every aircraft arrived, "
          f"{summary['infeasible']} infeasible, {summary['timeouts']} budget stops; real-time factor min "
          f"{x[0]:.0f}x, median {summary['x_real_time_median']:.0f}x, aggregate {summary['x_real_time_aggregate']:.0f}x; "
          f"mean extra path {summary['extra_pct_mean']:.3f} %")
    out = {"machine": platform.processor() or platform.machine(), "cpus": os.cpu_count(),
           "python": platform.python_version(), "load_avg_at_start": list(os.getloadavg()),
           "args": vars(args), "summary": summary, "runs": rows}
    Path(args.out).write_text(json.dumps(out, indent=1))
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
