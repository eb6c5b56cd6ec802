"""Reproduce the robust DMPC paper's experiment (Richards & How, Table I and Fig. 5) on the linear world.

    python tools/reproduce_paper.py --teams 2-7 --instances 50 --seed S --out results.json

Protocol (the paper's experiment): per team size P, random instances: vehicles start evenly spaced on the
segment (-5, 5)-(-5, -5) flying +x, goals uniform on (5, 5)-(5, -5); disturbance uniform random with
per-axis bound F_w = 10 % of F. DMPC for every size, centralized MPC for P <= --centralized-max, on the
same instances, from the same initial solution (computed once per instance, centralized for P <= 3,
sequential above; recorded as ``init``). Both run to the goals in harness.sim.linear_twin.
``--disturbance worst_case`` replaces the random disturbance by the bound's vertex that pushes each
vehicle towards its nearest neighbour (the realised separation then meets the tightened bound exactly).

The paper's lost parameters, chosen here (units are the paper's non-dimensional ones, treated as m, s):
  T = 1 s, V = 0.8 m/s, F = 0.2 m/s^2 (so F_w = 0.02 m/s^2), L = 0.6 m, goal tolerance G = 0.3 m,
  horizon 24 steps, 8-sided speed/force polygons, initial velocity (0.5, 0) m/s.
  L' = L + (F_axis + F_w + F_axis + F_w) T^2 / 8 = 0.655 m (F_axis = 0.2 m/s^2, the force polygon's
  per-axis extent) is the sampled separation the MILP enforces.
  Straight flights are 10-14 m at <= 0.74 m/s: about 15 steps per vehicle, as in the paper.

Printed: Table I (min, mean, max, std of the second planner step's computation time per team size and
planner: step k = 1, the first on-line step after the initialisation at k = 0; for DMPC the sum of the
sequential sub-problems), the arrival-time differences DMPC - centralized per vehicle (Fig. 5), and the
counts of goals reached, separation losses, infeasible sub-problems, fallbacks and time-outs (solves
stopped by their budget: nodes by default, the wall clock only with --time-limit).

Output ``--out results.json``: {"parameters": {...}, "records": [...], "summary": {...}}. One record per
instance and planner with keys: instance, team_size, planner, step2_time_s, step_times_s (every step;
wall clock), step2_cpu_s, step_cpu_s (the same in CPU seconds of this process, what the planner itself
costs on a shared machine),
arrival_steps ({vehicle: step k of arrival or null}), min_separation (exact continuous-time minimum of
||r_p - r_q||_inf over all pairs while both are active, m), reached_all, infeasible (count of infeasible
sub-problems), fallbacks, timeouts, candidate_infeasible, work (HiGHS nodes + simplex iterations over
the run's on-line steps), step_work (per step), path_m ({vehicle: length of the path flown, m}), init,
trajectory_prefix. With ``--compare-to REF.json`` the summary also has arrival_given_up (arrival steps per
vehicle against REF's same instances) and path_given_up (path flown per vehicle against REF's, %).

Trajectories: ``<out without .json>_trajectories.npz`` (numpy savez_compressed, no pickles). For every
record, one array per vehicle under the key ``"<trajectory_prefix>/<vehicle>"``, shape (n, 7), one row
per planner step while the vehicle is in the problem: columns t_s, x_m, y_m, vx_mps, vy_mps, ax_mps2,
ay_mps2, where (ax, ay) is the total acceleration (plan input + disturbance) held over [t, t + T) (the
last row, at arrival, has zeros). The motion between rows is the exact ZOH parabola
r(t + tau) = r + v tau + a tau^2 / 2, so separation can be recomputed exactly by anyone (e.g. with
harness.sim.linear_twin.min_separation_exact on each step of each pair).
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from harness.sim.linear_twin import min_separation_exact, run_linear_world  # noqa: E402
from planners.contract import PlannerInput, PlannerSetup, VehicleLimits, VehicleState  # noqa: E402
from planners.dmpc.centralized import CentralizedPlanner  # noqa: E402
from planners.dmpc.decentralized import DMPCPlanner  # noqa: E402
from planners.dmpc.initialisation import initial_solution  # noqa: E402
from tools.paper_summary import compare_arrivals, compare_paths, fastest_of, path_length_m, print_summary, summarize  # noqa: E402

PARAMS = dict(T_s=1.0, V_mps=0.8, F_mps2=0.2, Fw_fraction=0.1, L_m=0.6, goal_tolerance_m=0.3, horizon=24,
              v0_mps=0.5, polygon_sides=8, disturbance="random")


def paper_instance(P: int, rng: np.random.Generator, params: dict = PARAMS) -> tuple[dict, dict]:
    """x0 (4,) and goals (2,) per vehicle 'v1'..'vP' (planning order = start order, top to bottom)."""
    ys = np.linspace(5.0, -5.0, P)
    names = [f"v{i + 1}" for i in range(P)]
    x0 = {n: np.array([-5.0, ys[i], params["v0_mps"], 0.0]) for i, n in enumerate(names)}
    goals = {n: np.array([5.0, rng.uniform(-5.0, 5.0)]) for n in names}
    return x0, goals


def paper_setup(names, params: dict = PARAMS, time_limit_s: float | None = None, mip_rel_gap: float = 0.05,
                options: dict | None = None) -> PlannerSetup:
    F = params["F_mps2"]
    lim = VehicleLimits(v_max_mps=params["V_mps"], f_max_mps2=F, f_w_mps2=params["Fw_fraction"] * F)
    return PlannerSetup(vehicles=tuple(names), limits={n: lim for n in names}, T_s=params["T_s"],
                        horizon=params["horizon"], separation_L_m=params["L_m"],
                        goal_tolerance_m=params["goal_tolerance_m"], time_limit_s=time_limit_s,
                        mip_rel_gap=mip_rel_gap, options=dict(options or {}))


def initial_plans(setup: PlannerSetup, x0: dict, goals: dict, method: str):
    """The initial feasible solution, computed once and handed to both planners."""
    pl = DMPCPlanner(replace(setup, options={"init": method, **setup.options}))
    names = list(setup.vehicles)
    inp = PlannerInput(0.0, 0, {n: VehicleState(x0[n][:2], x0[n][2:]) for n in names}, goals, {}, tuple(names))
    t = time.perf_counter()
    plans, stats, used = initial_solution(pl, inp, names, {n: x0[n] for n in names}, goals)
    return plans, used, time.perf_counter() - t


def trajectory_rows(res, setup: PlannerSetup, v: str) -> np.ndarray:
    rows = []
    steps = [s for s in res.steps if v in s.states]
    for s0, s1 in zip(steps, steps[1:] + [None]):
        x = s0.states[v]
        if s1 is not None and v in s1.states:
            a = (s1.states[v][2:] - x[2:]) / (s1.t_s - s0.t_s)
        else:
            a = np.zeros(2)
        rows.append([s0.t_s, *x, *a])
    return np.array(rows, float).reshape(-1, 7)


def min_sep_from_rows(rows: dict[str, np.ndarray], T: float) -> float:
    """Exact continuous-time minimum of ||r_p - r_q||_inf (m) over all pairs while both fly."""
    names = list(rows)
    best = float("inf")
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            ra, rb = rows[a], rows[b]
            ib = {round(r[0], 9): k for k, r in enumerate(rb)}
            for ka, q in enumerate(ra):
                kb = ib.get(round(q[0], 9))
                if kb is None:
                    continue
                r = rb[kb]
                if ka == len(ra) - 1 or kb == len(rb) - 1:
                    m = float(np.max(np.abs(q[1:3] - r[1:3])))  # arrival sample: that vehicle leaves here
                else:
                    m, _ = min_separation_exact(q[1:5], q[5:7], r[1:5], r[5:7], T)
                best = min(best, m)
    return best


class CpuTimed:
    """A planner whose steps are also timed in CPU seconds of this process (HiGHS runs on the calling
    thread): on a machine shared with other work the wall clock measures the load, the CPU time the
    planner."""

    def __init__(self, planner) -> None:
        self.planner = planner
        self.cpu_s: list[float] = []

    def step(self, inp):
        t = time.process_time()
        out = self.planner.step(inp)
        self.cpu_s.append(time.process_time() - t)
        return out


def run_one(planner_name: str, setup: PlannerSetup, x0, goals, plans0, init_used: str, rng_seed: int,
            duration_s: float, disturbance: str = PARAMS["disturbance"]):
    opts = {"initial_plans": plans0, **setup.options}
    s = replace(setup, options=opts)
    pl = CpuTimed(DMPCPlanner(s) if planner_name == "dmpc" else CentralizedPlanner(s))
    names = list(setup.vehicles)
    res = run_linear_world(s, pl, x0, goals, altitudes_m={n: 0.0 for n in names}, goal_changes={},
                           disturbance=disturbance, fraction=1.0,
                           rng=np.random.default_rng(rng_seed), duration_s=duration_s, truth_hz=1.0 / setup.T_s)
    rows = {v: trajectory_rows(res, setup, v) for v in names}
    step_times = [float(st.info.get("solve_time_s", sum(x.time_s for x in st.stats))) for st in res.steps]
    all_stats = [x for st in res.steps[1:] for x in st.stats]
    rec = dict(
        team_size=len(names), planner=planner_name,
        step2_time_s=step_times[1] if len(step_times) > 1 else float("nan"),
        step_times_s=step_times,
        step2_cpu_s=pl.cpu_s[1] if len(pl.cpu_s) > 1 else float("nan"),
        step_cpu_s=pl.cpu_s,
        arrival_steps={v: (None if res.arrivals_s[v] is None else int(round(res.arrivals_s[v] / setup.T_s)))
                       for v in names},
        min_separation=min_sep_from_rows(rows, setup.T_s),
        reached_all=all(res.arrivals_s[v] is not None for v in names),
        infeasible=int(sum(x.infeasible for x in all_stats)),
        fallbacks=int(sum(x.fallback for x in all_stats)),
        timeouts=int(sum(x.timed_out for x in all_stats)),
        work=int(sum(x.work for x in all_stats)),
        step_work=[int(sum(x.work for x in st.stats)) for st in res.steps],
        candidate_infeasible=int(sum(x.candidate_feasible is False for x in all_stats)),
        path_m={v: path_length_m(rows[v]) for v in names},
        init=init_used, wall_time_s=res.wall_time_s,
    )
    return rec, rows


def parse_options(items: list[str]) -> dict:
    """--option KEY=VALUE pairs; VALUE as JSON (numbers, true/false, null, objects) or else a string."""
    out = {}
    for item in items:
        k, sep, v = item.partition("=")
        if not sep or not k:
            raise SystemExit(f"--option: expected KEY=VALUE, got {item!r}")
        try:
            out[k] = json.loads(v)
        except json.JSONDecodeError:
            out[k] = v
    return out


def parse_teams(s: str) -> list[int]:
    out = []
    for part in s.split(","):
        if "-" in part:
            a, b = part.split("-")
            out += list(range(int(a), int(b) + 1))
        else:
            out.append(int(part))
    if not out or min(out) < 1:
        raise SystemExit(f"--teams: bad team sizes {s!r} (e.g. 2-7 or 2,3,5)")
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--teams", default="2-7")
    ap.add_argument("--instances", type=int, default=50)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", default="results.json")
    ap.add_argument("--centralized-max", type=int, default=5, help="largest team also run centralized")
    ap.add_argument("--max-nodes", type=int, default=100_000,
                    help="branch-and-bound node budget per DMPC sub-problem (deterministic; the default "
                         "does not bind: full solves, as the paper)")
    ap.add_argument("--centralized-max-nodes", type=int, default=100_000, help="node budget per centralized solve")
    ap.add_argument("--time-limit", type=float, default=None,
                    help="wall-clock limit per DMPC sub-problem (s); default none (runs are deterministic)")
    ap.add_argument("--centralized-time-limit", type=float, default=None, help="wall-clock limit per centralized solve (s)")
    ap.add_argument("--gap", type=float, default=0.0, help="mip_rel_gap (0: solve to optimality, as the paper)")
    ap.add_argument("--abs-gap", type=float, default=0.99,
                    help="mip_abs_gap in arrival steps (< 1: optimal, the cost is a whole number of steps)")
    ap.add_argument("--duration", type=float, default=60.0, help="simulated seconds per run (upper bound)")
    ap.add_argument("--strategy", choices=("anchored", "full"), default="anchored",
                    help="DMPC sub-problems with a feasible candidate: bounds and candidate-anchored LPs first "
                         "(anchored, the planner's default) or the whole MILP every step (full)")
    ap.add_argument("--option", action="append", default=[], metavar="KEY=VALUE",
                    help="a planner option for both planners (value parsed as JSON, else a string), e.g. "
                         "--option init_mip_rel_gap=0 --option mip_max_nodes=20; repeatable")
    ap.add_argument("--repeat", type=int, default=1,
                    help="fly every run this many times and keep each step's smallest wall and CPU time (the "
                         "runs are deterministic: checked; on a shared machine the minimum is the planner's cost)")
    ap.add_argument("--compare-to", default=None,
                    help="results.json of a run on the same instances (e.g. --strategy full): report the "
                         "arrival steps given up per vehicle, DMPC here minus DMPC there")
    ap.add_argument("--disturbance", choices=("random", "worst_case"), default=PARAMS["disturbance"],
                    help="random: uniform in the bound (the paper); worst_case: a vertex of the bound pushing "
                         "each vehicle towards its nearest neighbour, so the realised separation meets the "
                         "tightened bound exactly")
    args = ap.parse_args(argv)
    teams = parse_teams(args.teams)
    rng = np.random.default_rng(args.seed)
    records = []
    traj = {}
    t_start = time.perf_counter()
    for P in teams:
        for inst in range(args.instances):
            x0, goals = paper_instance(P, rng)
            run_seed = int(rng.integers(2**31))
            names = list(x0)
            setup = paper_setup(names, time_limit_s=args.time_limit, mip_rel_gap=args.gap,
                                options={"mip_abs_gap": args.abs_gap, "speed_polygon": "circumscribed",
                                         "mip_max_nodes": args.max_nodes, "mip_max_leaves": args.max_nodes,
                                         "strategy": args.strategy, **parse_options(args.option)})
            method = "centralized" if P <= 3 else "sequential"
            plans0, used, t_init = initial_plans(setup, x0, goals, method)
            planners = ["dmpc"] + (["centralized"] if P <= args.centralized_max else [])
            for pn in planners:
                s = setup if pn == "dmpc" else replace(
                    setup, time_limit_s=args.centralized_time_limit,
                    options={**setup.options, "mip_max_nodes": args.centralized_max_nodes,
                             "mip_max_leaves": args.centralized_max_nodes})
                rec, rows = run_one(pn, s, x0, goals, plans0, used, run_seed, args.duration, args.disturbance)
                for _ in range(args.repeat - 1):
                    rec = fastest_of(rec, run_one(pn, s, x0, goals, plans0, used, run_seed, args.duration,
                                                  args.disturbance)[0])
                prefix = f"P{P}/i{inst}/{pn}"
                rec.update(instance=inst, trajectory_prefix=prefix, init_time_s=t_init,
                           goals={v: goals[v].tolist() for v in names}, x0={v: x0[v].tolist() for v in names})
                records.append(rec)
                for v, r in rows.items():
                    traj[f"{prefix}/{v}"] = r
                print(f"P={P} inst={inst:2d} {pn:11s} step2={rec['step2_time_s']:.3f}s "
                      f"arrive={list(rec['arrival_steps'].values())} minsep={rec['min_separation']:.3f} "
                      f"reached={rec['reached_all']} infeas={rec['infeasible']} fb={rec['fallbacks']} "
                      f"init={used}", flush=True)
    summary = summarize(records, teams, PARAMS["L_m"])
    if args.compare_to:
        ref_records = json.loads(Path(args.compare_to).read_text())["records"]
        summary["arrival_given_up"] = compare_arrivals(records, ref_records)
        summary["path_given_up"] = compare_paths(records, ref_records)
    out = Path(args.out)
    params = dict(PARAMS, F_w_mps2=PARAMS["Fw_fraction"] * PARAMS["F_mps2"], seed=args.seed,
                  disturbance=args.disturbance,
                  instances=args.instances, teams=teams, time_limit_s=args.time_limit,
                  centralized_time_limit_s=args.centralized_time_limit, mip_rel_gap=args.gap,
                  max_nodes=args.max_nodes, centralized_max_nodes=args.centralized_max_nodes,
                  strategy=args.strategy, compare_to=args.compare_to, options=parse_options(args.option),
                  repeat=args.repeat,
                  mip_abs_gap=args.abs_gap,
                  centralized_max=args.centralized_max, wall_time_s=time.perf_counter() - t_start,
                  machine=f"{os.cpu_count()} cores")
    doc = {"parameters": params, "records": records, "summary": summary}
    tmp = out.with_suffix(out.suffix + ".tmp")
    tmp.write_text(json.dumps(doc, indent=1, default=float))
    os.replace(tmp, out)
    npz = out.with_name(out.stem + "_trajectories.npz")
    np.savez_compressed(npz, **traj)
    print_summary(summary)
    print(f"wrote {out} and {npz}")
    bad = summary["totals"]
    # the guarantee: every goal reached, no loss, no infeasible sub-problem or candidate, no fallback
    return 0 if all(bad[k] == 0 for k in ("not_reached", "separation_losses", "infeasible", "fallbacks",
                                          "candidate_infeasible")) else 1


if __name__ == "__main__":
    raise SystemExit(main())
