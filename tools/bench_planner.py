"""Planner benchmark: per-step DMPC time against team size, centralized for comparison, same instances.

    python tools/bench_planner.py [--sizes 2-7,10,15,20] [--centralized 2-5] [--instances 3] [--seed 0]
                                  [--gap 0] [--abs-gap 0.99] [--time-limit S] [--out bench_planner.json] [--no-fixed-wing]
                                  [--solver-compare] [--levers [--repeat N] [--levers-out F]]

Instances: the paper's geometry (tools/reproduce_paper.py) for P <= 7; for larger teams the start segment is
stretched to keep the paper's 7-vehicle spacing (10/6 m) and each goal is drawn within +-5 m in y of its
start, so the local traffic density and flight length (~15 steps) stay those of the paper. Each instance's
initial solution is computed once (sequential) and given to both planners. A step's time is the sum of the
sequential sub-problems (DMPC) or the one solve (centralized), wall clock, including model building.

Fixed-wing case: scenarios/cross5.yaml flown in the linear world (see fixed_wing_case), with the 3 m/s
wind given to the planner (the speed band in airspeed terms) and without (the band in ground speed).

--solver-compare: the same 7-vehicle sub-problem MILP solved through highspy directly and through
cvxpy + HiGHS (the measurement behind the choice documented in planners/milp/container.py).

--levers: what each way of solving less gives on the paper protocol (tools/reproduce_paper.py, random
disturbance, the same instances for every lever): DMPC step-2 time at 5 and 7 vehicles (wall and CPU,
the fastest of --repeat identical runs), centralized / DMPC at 5, and the arrival steps given up per
vehicle against today's full solves. Writes --levers-out (default tools/results/levers.json).

Figures are printed and written to --out (JSON). Targets (issue 13), ratios on one machine: DMPC step-2
mean <= 0.1 s and max <= 1 s at 7 vehicles, centralized / DMPC >= 20x at 5.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from harness.sim.linear_twin import exact_min_separation, run_linear_world  # noqa: E402
from planners.contract import PlannerSetup, VehicleLimits  # noqa: E402
from planners.dmpc.centralized import CentralizedPlanner  # noqa: E402
from planners.dmpc.decentralized import DMPCPlanner  # noqa: E402
from tools.reproduce_paper import PARAMS, CpuTimed, initial_plans, paper_instance, paper_setup, parse_teams  # noqa: E402


def scaled_instance(P: int, rng: np.random.Generator):
    if P <= 7:
        return paper_instance(P, rng)
    half = 10.0 / 6.0 * (P - 1) / 2.0
    ys = np.linspace(half, -half, P)
    names = [f"v{i + 1}" for i in range(P)]
    x0 = {n: np.array([-5.0, ys[i], PARAMS["v0_mps"], 0.0]) for i, n in enumerate(names)}
    goals = {n: np.array([5.0, float(np.clip(ys[i] + rng.uniform(-5, 5), -half, half))]) for i, n in enumerate(names)}
    return x0, goals


def fly(planner_cls, setup, x0, goals, plans0, seed, duration_s=80.0, disturbance="random", init=None):
    opts = dict(setup.options)
    if plans0 is not None:
        opts["initial_plans"] = plans0
    if init:
        opts["init"] = init
    s = replace(setup, options=opts)
    pl = CpuTimed(planner_cls(s))
    res = run_linear_world(s, pl, x0, goals, altitudes_m={v: 0.0 for v in s.vehicles}, goal_changes={},
                           disturbance=disturbance, fraction=1.0, rng=np.random.default_rng(seed),
                           duration_s=duration_s, truth_hz=1.0 / s.T_s)
    times = [float(st.info.get("solve_time_s", sum(x.time_s for x in st.stats))) for st in res.steps[1:]]
    cpu = pl.cpu_s
    stats = [x for st in res.steps[1:] for x in st.stats]
    seps = exact_min_separation(res, s)
    return dict(step_times_s=times, step_cpu_s=cpu[1:], init_cpu_s=cpu[0],
                init_timed_out=sum(x.timed_out for x in res.steps[0].stats),
                init_time_s=float(res.steps[0].info.get("step_time_s", 0.0)),
                init=res.steps[0].info.get("init"),
                reached_all=all(t is not None for t in res.arrivals_s.values()),
                min_separation=min((m for m, _ in seps.values()), default=float("inf")),
                infeasible=sum(x.infeasible for x in stats), fallbacks=sum(x.fallback for x in stats),
                timeouts=sum(x.timed_out for x in stats), work=[int(sum(x.work for x in st.stats)) for st in res.steps[1:]],
                candidate_infeasible=sum(x.candidate_feasible is False for x in stats))


def summarize(runs):
    t = [x for r in runs for x in r["step_times_s"]]
    return dict(n_runs=len(runs), n_steps=len(t), mean_s=float(np.mean(t)) if t else float("nan"),
                max_s=float(np.max(t)) if t else float("nan"),
                step2_mean_s=float(np.mean([r["step_times_s"][0] for r in runs if r["step_times_s"]])),
                reached_all=all(r["reached_all"] for r in runs),
                min_separation=min(r["min_separation"] for r in runs),
                infeasible=sum(r["infeasible"] for r in runs), fallbacks=sum(r["fallbacks"] for r in runs),
                timeouts=sum(r["timeouts"] for r in runs),
                candidate_infeasible=sum(r["candidate_infeasible"] for r in runs))


def fixed_wing_case(wind=(3.0, 0.0), horizon=30, time_limit_s=None, gap=0.05, seed=0, use_wind=True):
    """scenarios/cross5.yaml in the linear world: five c172p (band 44..56 m/s, F 0.78, F_w 0.05 m/s^2) on a
    3.5 km circle, bearings 72 deg apart, 50 m/s airspeed towards the opposite point, a steady wind
    (east, north) m/s; the planner gets the wind (options.wind_mps) unless use_wind is False."""
    names = tuple(f"a{i + 1}" for i in range(5))
    lim = VehicleLimits(v_max_mps=56.0, f_max_mps2=0.78, f_w_mps2=0.05, v_min_mps=44.0)
    opts = {"wind_mps": list(wind)} if use_wind else {}
    setup = PlannerSetup(vehicles=names, limits={n: lim for n in names}, T_s=5.0, horizon=horizon,
                         separation_L_m=500.0, goal_tolerance_m=300.0, time_limit_s=time_limit_s, mip_rel_gap=gap,
                         order=names, options=opts)
    x0, goals = {}, {}
    for i, n in enumerate(names):
        b = np.deg2rad(i * 72.0)  # start bearing from the centre, clockwise from north
        start = 3500.0 * np.array([np.sin(b), np.cos(b)])
        x0[n] = np.r_[start, -50.0 * start / 3500.0 + np.asarray(wind)]
        goals[n] = -start
    r = fly(DMPCPlanner, setup, x0, goals, None, seed, duration_s=400.0, init="sequential")
    r.update(summarize([r]))
    return r


def solver_compare(seed=0):
    """The same sub-problem through highspy directly and through cvxpy + HiGHS."""
    import cvxpy as cp

    import planners.milp.container as pm

    captured = []
    orig = pm.Milp.solve

    def grab(self, *a, **k):
        captured.append((self, k.get("start")))
        return orig(self, *a, **k)

    rng = np.random.default_rng(seed)
    x0, goals = paper_instance(7, rng)
    setup = paper_setup(list(x0), time_limit_s=30.0, mip_rel_gap=0.05)
    plans0, _, _ = initial_plans(setup, x0, goals, "sequential")
    pm.Milp.solve = grab
    try:
        fly(DMPCPlanner, replace(setup), x0, goals, plans0, 1, duration_s=2.0)
    finally:
        pm.Milp.solve = orig
    out = []
    for m, start in captured[-7:]:
        t = time.perf_counter()
        r1 = m.solve(pm.Budget(), 0.05, start=start)
        t_highspy = time.perf_counter() - t
        t = time.perf_counter()
        A = m.matrix().tocsr()
        lo, hi = m.row_bounds()
        integ = np.array(m.integer, bool)
        x = cp.Variable(m.n_cols, integer=False)
        zb = cp.Variable(int(integ.sum()), boolean=True)
        P = np.zeros((m.n_cols, int(integ.sum())))
        P[np.nonzero(integ)[0], np.arange(int(integ.sum()))] = 1.0
        lb, ub = np.array(m.lb), np.array(m.ub)
        cons = [A @ x <= np.where(np.isfinite(hi), hi, 1e30), A @ x >= np.where(np.isfinite(lo), lo, -1e30),
                x[integ] == zb]
        fin_l, fin_u = np.isfinite(lb), np.isfinite(ub)
        cons += [x[fin_l] >= lb[fin_l], x[fin_u] <= ub[fin_u]]
        prob = cp.Problem(cp.Minimize(np.array(m.cost) @ x), cons)
        prob.solve(solver=cp.HIGHS, mip_rel_gap=0.05, time_limit=30.0)
        t_cvx = time.perf_counter() - t
        out.append(dict(n_cols=m.n_cols, n_rows=m.n_rows, n_int=int(integ.sum()), highspy_s=t_highspy,
                        cvxpy_s=t_cvx, objective_highspy=r1.objective, objective_cvxpy=float(prob.value),
                        cvxpy_status=prob.status))
    return out


# (label, DMPC strategy, planner options), each lever added to the ones above it
LEVERS = (
    ("today: full MILP, HiGHS restarts and symmetry detection on", "full",
     {"highs_options": {"mip_allow_restart": True, "mip_detect_symmetry": True}, "local_radius": None,
      "mip_min_gain": 1}),
    ("full MILP, no restarts / symmetry detection", "full", {"local_radius": None, "mip_min_gain": 1}),
    ("+ anchored path (own bound, anchored LPs, relaxation bound): exact", "anchored",
     {"local_radius": None, "mip_min_gain": 1}),
    ("+ MILP only with >= 2 steps to gain (mip_min_gain 2)", "anchored", {"local_radius": None, "mip_min_gain": 2}),
    ("+ neighbourhood MILP (local_radius 0.5): the defaults", "anchored", {}),
)


def levers(instances: int, repeat: int, seed: int, out: Path, raw_dir: Path) -> dict:
    """Run the paper protocol once per lever (see LEVERS) and tabulate; the first lever (today's solver)
    and the last (the defaults) also fly centralized MPC at 5 vehicles, with the same HiGHS settings."""
    from tools import reproduce_paper

    raw_dir.mkdir(parents=True, exist_ok=True)
    rows = []
    ref = raw_dir / "lever0.json"
    for i, (label, strategy, opts) in enumerate(LEVERS):
        path = raw_dir / f"lever{i}.json"
        argv = ["--teams", "5,7", "--instances", str(instances), "--seed", str(seed), "--repeat", str(repeat),
                "--strategy", strategy, "--out", str(path),
                "--centralized-max", "5" if i in (0, len(LEVERS) - 1) else "0"]
        argv += [a for k, v in opts.items() for a in ("--option", f"{k}={json.dumps(v)}")]
        if i:
            argv += ["--compare-to", str(ref)]
        reproduce_paper.main(argv)
        doc = json.loads(path.read_text())["summary"]
        t = doc["table1"]
        row = dict(lever=label, strategy=strategy, options=opts)
        for P in (5, 7):
            d = t.get(f"{P}/dmpc", {})
            row[f"P{P}"] = {k: d.get(k) for k in ("mean", "max", "step2_cpu_mean", "step2_cpu_max", "step2_work_mean",
                                                  "all_steps_mean", "all_steps_cpu_mean")}
        if "5/centralized" in t:
            row["centralized_P5"] = {k: t["5/centralized"].get(k) for k in ("mean", "max", "step2_cpu_mean")}
        row["given_up"] = doc.get("arrival_given_up", {})
        row["path_given_up"] = doc.get("path_given_up", {})
        row["totals"] = doc["totals"]
        rows.append(row)
    cen = {i: r["centralized_P5"] for i, r in enumerate(rows) if "centralized_P5" in r}
    for r in rows:
        r["centralized_over_dmpc_P5_cpu"] = {f"vs centralized of lever {i}": c["step2_cpu_mean"] / r["P5"]["step2_cpu_mean"]
                                             for i, c in cen.items()}
    result = dict(machine=dict(cpus=os.cpu_count(), platform=platform.platform(), load_avg=os.getloadavg()),
                  protocol=dict(teams="5,7", instances=instances, seed=seed, repeat=repeat, disturbance="random"),
                  levers=rows)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(result, indent=1, default=float))
    print("\nlever | P=7 step-2 CPU mean / max (s) | P=7 wall mean / max (s) | P=5 CPU mean | "
          "centralized/DMPC P=5 (CPU) | arrival given up per vehicle P=5 / P=7 | extra path per vehicle P=5 / P=7")
    for r in rows:
        g = r["given_up"]
        gu = " / ".join(f"{g[P]['mean_per_vehicle']:+.3f}" if P in g else "ref" for P in ("5", "7"))
        ratio = ", ".join(f"{v:.1f}x" for v in r["centralized_over_dmpc_P5_cpu"].values())
        pg = r["path_given_up"]
        pth = " / ".join(f"{pg[P]['mean_extra_pct']:+.2f} % (max {pg[P]['max_extra_pct']:+.2f} %)" if P in pg else "ref"
                         for P in ("5", "7"))
        print(f"{r['lever']} | {r['P7']['step2_cpu_mean']:.3f} / {r['P7']['step2_cpu_max']:.3f} | "
              f"{r['P7']['mean']:.3f} / {r['P7']['max']:.3f} | {r['P5']['step2_cpu_mean']:.3f} | {ratio} | {gu} | {pth}")
    print(f"wrote {out}")
    return result


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", default="2-7,10,15,20")
    ap.add_argument("--centralized", default="2-5")
    ap.add_argument("--instances", type=int, default=3)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--gap", type=float, default=0.0, help="mip_rel_gap (0 with --abs-gap 0.99: optimal arrival)")
    ap.add_argument("--abs-gap", type=float, default=0.99, help="mip_abs_gap in arrival steps")
    ap.add_argument("--time-limit", type=float, default=None,
                    help="wall-clock limit per DMPC sub-problem (s); default none: deterministic node budgets")
    ap.add_argument("--centralized-time-limit", type=float, default=None)
    ap.add_argument("--out", default="bench_planner.json")
    ap.add_argument("--no-fixed-wing", action="store_true")
    ap.add_argument("--solver-compare", action="store_true")
    ap.add_argument("--levers", action="store_true", help="the per-lever table on the paper protocol (only that)")
    ap.add_argument("--repeat", type=int, default=2, help="--levers: identical runs per lever, fastest step kept")
    ap.add_argument("--levers-out", default=str(Path(__file__).resolve().parent / "results" / "levers.json"))
    ap.add_argument("--raw-dir", default=None, help="--levers: where the per-lever runs go (default: a temp dir)")
    args = ap.parse_args(argv)
    if args.solver_compare:
        try:
            import cvxpy  # noqa: F401
        except ImportError:
            print("bench_planner: --solver-compare needs cvxpy: pip install -e '.[bench]'", file=sys.stderr)
            return 2
    if args.levers:
        import tempfile

        raw = Path(args.raw_dir) if args.raw_dir else Path(tempfile.mkdtemp(prefix="levers_"))
        levers(args.instances, args.repeat, args.seed, Path(args.levers_out), raw)
        return 0
    sizes = parse_teams(args.sizes)
    csizes = parse_teams(args.centralized) if args.centralized else []
    rng = np.random.default_rng(args.seed)
    result = {"machine": dict(cpus=os.cpu_count(), platform=platform.platform(), python=platform.python_version()),
              "settings": vars(args), "dmpc": {}, "centralized": {}}
    for P in sorted(set(sizes) | set(csizes)):
        druns, cruns = [], []
        for _inst in range(args.instances):
            x0, goals = scaled_instance(P, rng)
            seed = int(rng.integers(2**31))
            setup = paper_setup(list(x0), time_limit_s=args.time_limit, mip_rel_gap=args.gap,
                                options={"mip_abs_gap": args.abs_gap})
            plans0, used, t_init = initial_plans(setup, x0, goals, "sequential")
            if P in sizes:
                r = fly(DMPCPlanner, setup, x0, goals, plans0, seed)
                r["init_time_s"] = t_init
                druns.append(r)
            if P in csizes:
                cs = replace(setup, time_limit_s=args.centralized_time_limit)
                cruns.append(fly(CentralizedPlanner, cs, x0, goals, plans0, seed))
        if druns:
            result["dmpc"][str(P)] = dict(summarize(druns), runs=druns)
            s = result["dmpc"][str(P)]
            print(f"DMPC        P={P:2d}: mean {s['mean_s']:.3f} s  max {s['max_s']:.3f} s  step-2 mean "
                  f"{s['step2_mean_s']:.3f} s  ({s['n_steps']} steps; reached {s['reached_all']}, min sep "
                  f"{s['min_separation']:.3f}, infeasible {s['infeasible']}, time-outs {s['timeouts']})", flush=True)
        if cruns:
            result["centralized"][str(P)] = dict(summarize(cruns), runs=cruns)
            s = result["centralized"][str(P)]
            print(f"centralized P={P:2d}: mean {s['mean_s']:.3f} s  max {s['max_s']:.3f} s  step-2 mean "
                  f"{s['step2_mean_s']:.3f} s  ({s['n_steps']} steps; reached {s['reached_all']})", flush=True)
    ratio = {}
    for P in csizes:
        d, c = result["dmpc"].get(str(P)), result["centralized"].get(str(P))
        if d and c:
            ratio[str(P)] = dict(mean_ratio=c["mean_s"] / d["mean_s"], step2_ratio=c["step2_mean_s"] / d["step2_mean_s"])
    result["centralized_over_dmpc"] = ratio
    for P, r in ratio.items():
        print(f"centralized / DMPC at P={P}: mean per step {r['mean_ratio']:.1f}x, step 2 {r['step2_ratio']:.1f}x")
    if not args.no_fixed_wing:
        for use_wind in (True, False):
            fw = fixed_wing_case(time_limit_s=args.time_limit, gap=args.gap, seed=args.seed, use_wind=use_wind)
            result["cross5_linear" + ("" if use_wind else "_no_wind_band")] = fw
            print(f"cross5 in the linear world (c172p 44..56 m/s, 3 m/s wind{'' if use_wind else ' not given'}): "
                  f"step CPU mean {np.mean(fw['step_cpu_s']):.3f} s max {np.max(fw['step_cpu_s']):.3f} s, init "
                  f"{fw['init_cpu_s']:.2f} s CPU ({fw['init']}, {fw['init_timed_out']} stopped on budget), reached "
                  f"{fw['reached_all']}, min sep {fw['min_separation']:.0f} m, infeasible {fw['infeasible']}, "
                  f"fallbacks {fw['fallbacks']}, budget stops {fw['timeouts']}", flush=True)
    if args.solver_compare:
        sc = solver_compare(args.seed)
        result["solver_compare"] = sc
        for r in sc:
            print(f"sub-problem {r['n_cols']} cols {r['n_int']} binaries: highspy {r['highspy_s']:.3f} s, "
                  f"cvxpy+HiGHS {r['cvxpy_s']:.3f} s (objectives {r['objective_highspy']:.2f} / {r['objective_cvxpy']:.2f})")
    Path(args.out).write_text(json.dumps(result, indent=1, default=float))
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
