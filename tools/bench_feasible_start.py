"""Feasible starts on random geometry: N random short crossings flown in the linear twin, counted as held
(every assumption holding), held although an assumption broke, lost, or refused before flight with the
reason the planner gave (planners/dmpc/start_diagnosis.py).

    python tools/bench_feasible_start.py --count 100 --seed 1000
    python -m tools.bench_feasible_start --count 20 --aircraft 3-4 --out /tmp/fs.json

Crossing k (seed + k) is tools/gen_crossings.py's geometry (direct routes, no waypoints) of 3-6 aircraft on
6-12 km routes through a disc of --area-km, each aircraft c172p or c182 at random at its profile's cruise
speed, a steady wind of 0-8 m/s from a random direction (the JSBSim world's air; the twin flies in still
air), the generated planner settings (T 5 s, horizon 30, L 500 m, G 300 m). A crossing is *refused* when
its first planning problem has no feasible plan: what ``harness run`` refuses before flight (exit 2), here
read from the flown twin's first step, which is the same problem (harness/sim/start_check.py). Every
figure comes from one seed; the wall times are measurements of this machine.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from aircraft.profile import load_profile  # noqa: E402
from harness.analysis.world_analysis import analyse, context_for  # noqa: E402
from harness.scenario.model import load  # noqa: E402
from harness.sim.run_worlds import load_profiles, run_one_world, vehicle_limits  # noqa: E402
from tools.gen_crossings import crossing, scenario  # noqa: E402

PROFILES = ("c172p", "c182")


def crossing_doc(seed: int, n_range: tuple[int, int], length_km: tuple[float, float], area_km: float,
                 wind_max: float) -> dict:
    """The scenario document of crossing ``seed`` (plain data)."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(n_range[0], n_range[1] + 1))
    profs = [PROFILES[int(i)] for i in rng.integers(0, len(PROFILES), n)]
    routes = crossing(rng, n, length_km, area_km, False, None, 50.0, 0, 15.0, 500.0)
    loaded = {p: load_profile(p) for p in set(profs)}
    v_min = min(p.v_min_mps or p.stall_mps for p in loaded.values())
    doc = scenario(f"feasible-start-{seed}", seed, routes, profs[0], 50.0, v_min, 5.0, 30, 500.0, 300.0, "random")
    for a, p in zip(doc["aircraft"], profs):
        a["profile"], a["speed_mps"] = p, float(loaded[p].cruise_mps)
    w, brg = float(rng.uniform(0.0, wind_max)), float(rng.uniform(0.0, 2 * math.pi))
    doc["simulation"]["wind"] = {"east_mps": round(w * math.sin(brg), 2), "north_mps": round(w * math.cos(brg), 2)}
    return doc


def fly(path: Path) -> dict:
    """One crossing in the linear twin: its outcome and figures."""
    scn = load(str(path), [], ())
    profiles = load_profiles(scn)
    limits = vehicle_limits(profiles)
    t0 = time.perf_counter()
    world = run_one_world(scn, "linear", profiles)
    wall = time.perf_counter() - t0
    first = next((st for st in world.steps if not st.skipped and not st.final), None)
    stuck = [] if first is None else sorted({s.vehicle for s in first.stats if s.infeasible})
    base = {"name": scn.name, "aircraft": len(scn.aircraft), "profiles": [a.profile for a in scn.aircraft],
            "init_time_s": None if first is None else first.info.get("step_time_s"),
            "init": None if first is None else first.info.get("init"),
            "holding": bool(first is not None and first.info.get("init_holding")), "wall_time_s": wall}
    if stuck:
        start = first.info.get("start") or {}
        return {**base, "outcome": "refused", "vehicles": stuck, "binding": start.get("binding"),
                "proven": start.get("proven"), "fix": start.get("fix"), "reason": start.get("message")}
    wa = analyse(world, context_for(scn, limits))
    n_inf = sum(1 for st in world.steps for s in st.stats if s.infeasible)
    n_cand = sum(1 for st in world.steps for s in st.stats if s.candidate_feasible is False)
    v = wa.verdict.verdict
    outcome = "held" if v == "held" else ("held_assumption_broke" if v.startswith("held") else "lost")
    return {**base, "outcome": outcome, "verdict": v, "min_separation_m": wa.min_separation_m,
            "infeasible_subproblems": n_inf, "infeasible_candidates": n_cand,
            "broken": [b.assumption for b in wa.verdict.broken]}


def _write_atomic(path: Path, doc: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    with os.fdopen(fd, "w") as f:
        json.dump(doc, f, indent=1, default=float)
    os.replace(tmp, path)


def _range(text: str, kind=float) -> tuple:
    lo, _, hi = str(text).partition("-")
    return kind(lo), kind(hi) if hi else kind(lo)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--count", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1000, help="crossing k has seed + k")
    ap.add_argument("--aircraft", default="3-6")
    ap.add_argument("--length-km", default="6-12")
    ap.add_argument("--area-km", type=float, default=2.0)
    ap.add_argument("--wind-max", type=float, default=8.0, help="steady wind up to this (m/s)")
    ap.add_argument("--out", default=str(Path(__file__).resolve().parent / "results" / "feasible_start.json"))
    a = ap.parse_args(argv)
    runs = []
    with tempfile.TemporaryDirectory() as d:
        for k in range(a.count):
            seed = a.seed + k
            doc = crossing_doc(seed, _range(a.aircraft, int), _range(a.length_km), a.area_km, a.wind_max)
            path = Path(d) / f"{doc['name']}.yaml"
            path.write_text(yaml.safe_dump(doc, sort_keys=False))
            r = {"seed": seed, **fly(path)}
            runs.append(r)
            extra = (f"{r['binding']}: {r['reason']}" if r["outcome"] == "refused" else
                     f"min sep {r['min_separation_m']:.1f} m, {r['infeasible_subproblems']} infeasible")
            print(f"{seed}: {r['aircraft']} aircraft {r['outcome']:<22} init {r['init_time_s']:.1f} s "
                  f"wall {r['wall_time_s']:.1f} s  {extra}", flush=True)
    counts = {k: sum(1 for r in runs if r["outcome"] == k) for k in ("held", "held_assumption_broke", "lost", "refused")}
    flown = [r for r in runs if r["outcome"] != "refused"]
    summary = {
        "crossings": len(runs), **counts,
        "refused_proven": sum(1 for r in runs if r["outcome"] == "refused" and r.get("proven")),
        "refused_by_binding": {b: sum(1 for r in runs if r["outcome"] == "refused" and r["binding"] == b)
                               for b in sorted({r.get("binding") or "none" for r in runs if r["outcome"] == "refused"})},
        "started_holding": sum(1 for r in runs if r["holding"]),
        "infeasible_subproblems_flown": sum(r["infeasible_subproblems"] for r in flown),
        "init_time_s_max": max((r["init_time_s"] or 0.0) for r in runs) if runs else None,
        "init_time_s_max_6": max(((r["init_time_s"] or 0.0) for r in runs if r["aircraft"] == 6), default=None),
    }
    doc = {"command": "python tools/bench_feasible_start.py " + " ".join(argv if argv is not None else sys.argv[1:]),
           "settings": {"count": a.count, "seed": a.seed, "aircraft": a.aircraft, "length_km": a.length_km,
                        "area_km": a.area_km, "wind_max_mps": a.wind_max, "profiles": list(PROFILES),
                        "planner": "dmpc, T 5 s, horizon 30, L 500 m, G 300 m", "world": "linear"},
           "summary": summary, "runs": runs}
    _write_atomic(Path(a.out), doc)
    print(json.dumps(summary, indent=1))
    print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
