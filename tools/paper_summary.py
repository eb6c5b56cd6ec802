"""The summary of a tools/reproduce_paper.py run: Table I (step-2 times, wall and CPU, and HiGHS work),
Fig. 5 (DMPC - centralized arrival steps), the totals the guarantee is judged on, the arrival steps given
up against a reference run, and the merge of repeated runs (fastest step times of identical runs).
"""
from __future__ import annotations

import numpy as np


def stats4(xs):
    xs = np.array([x for x in xs if np.isfinite(x)], float)
    if xs.size == 0:
        return (float("nan"),) * 4
    return float(xs.min()), float(xs.mean()), float(xs.max()), float(xs.std())


def fastest_of(a: dict, b: dict) -> dict:
    """Record a with each step's time the smaller of a's and b's; b must be the same run (same arrivals,
    separation and per-step work): the planner is deterministic."""
    for k in ("arrival_steps", "min_separation", "step_work", "fallbacks", "infeasible"):
        if a[k] != b[k]:
            raise SystemExit(f"--repeat: two runs of the same instance differ in {k}: {a[k]} vs {b[k]}")
    out = dict(a)
    for k in ("step_times_s", "step_cpu_s"):
        out[k] = [min(x, y) for x, y in zip(a[k], b[k])]
    out["step2_time_s"] = out["step_times_s"][1] if len(out["step_times_s"]) > 1 else float("nan")
    out["step2_cpu_s"] = out["step_cpu_s"][1] if len(out["step_cpu_s"]) > 1 else float("nan")
    return out


def summarize(records, teams, L_m: float):
    """Table I, Fig. 5, the totals and the speed-ups of a run's records; L_m: the separation L (m)."""
    L = L_m
    table = {}
    for P in teams:
        for pn in ("dmpc", "centralized"):
            rs = [r for r in records if r["team_size"] == P and r["planner"] == pn]
            if rs:
                mn, me, mx, sd = stats4([r["step2_time_s"] for r in rs])
                allsteps = [t for r in rs for t in r["step_times_s"][1:]]
                w2 = [r["step_work"][1] for r in rs if len(r["step_work"]) > 1]
                c2 = [r["step2_cpu_s"] for r in rs if np.isfinite(r["step2_cpu_s"])]
                call = [t for r in rs for t in r["step_cpu_s"][1:]]
                table[f"{P}/{pn}"] = dict(team_size=P, planner=pn, n=len(rs), min=mn, mean=me, max=mx, std=sd,
                                          all_steps_mean=float(np.mean(allsteps)) if allsteps else float("nan"),
                                          all_steps_max=float(np.max(allsteps)) if allsteps else float("nan"),
                                          step2_work_mean=float(np.mean(w2)) if w2 else float("nan"),
                                          step2_work_max=int(max(w2)) if w2 else 0,
                                          step2_cpu_mean=float(np.mean(c2)) if c2 else float("nan"),
                                          step2_cpu_max=float(np.max(c2)) if c2 else float("nan"),
                                          all_steps_cpu_mean=float(np.mean(call)) if call else float("nan"),
                                          all_steps_cpu_max=float(np.max(call)) if call else float("nan"))
    diffs = {}
    for P in teams:
        d = []
        for r in records:
            if r["team_size"] != P or r["planner"] != "dmpc":
                continue
            c = [x for x in records if x["planner"] == "centralized" and x["team_size"] == P
                 and x["instance"] == r["instance"]]
            if not c:
                continue
            for v, k in r["arrival_steps"].items():
                kc = c[0]["arrival_steps"][v]
                if k is not None and kc is not None:
                    d.append(k - kc)
        if d:
            vals, counts = np.unique(d, return_counts=True)
            diffs[str(P)] = dict(mean=float(np.mean(d)), histogram={str(int(a)): int(b) for a, b in zip(vals, counts)},
                                 mean_total_per_instance=float(np.sum(d)) / max(1, len(d) / P))
    totals = dict(
        runs=len(records),
        not_reached=sum(not r["reached_all"] for r in records),
        separation_losses=sum(r["min_separation"] < L - 1e-9 for r in records),
        infeasible=sum(r["infeasible"] for r in records),
        fallbacks=sum(r["fallbacks"] for r in records),
        timeouts=sum(r["timeouts"] for r in records),
        candidate_infeasible=sum(r["candidate_infeasible"] for r in records),
        min_separation=min((r["min_separation"] for r in records), default=float("nan")),
        L_m=L,
    )
    speedup, speedup_cpu = {}, {}
    for P in teams:
        a, b = table.get(f"{P}/dmpc"), table.get(f"{P}/centralized")
        if a and b and a["mean"] > 0:
            speedup[str(P)] = b["mean"] / a["mean"]
            speedup_cpu[str(P)] = b["step2_cpu_mean"] / a["step2_cpu_mean"]
    return {"table1": table, "fig5_arrival_diff": diffs, "totals": totals, "speedup_centralized_over_dmpc": speedup,
            "speedup_cpu_centralized_over_dmpc": speedup_cpu}


def compare_arrivals(records, reference) -> dict:
    """Per team size: arrival step of each DMPC vehicle here minus in ``reference`` (same instance: same
    starts and goals), mean / max / histogram, and the mean per-instance total."""
    ref = {(r["team_size"], r["instance"]): r for r in reference if r["planner"] == "dmpc"}
    out: dict = {}
    for r in records:
        if r["planner"] != "dmpc":
            continue
        q = ref.get((r["team_size"], r["instance"]))
        if q is None or q["x0"] != r["x0"] or q["goals"] != r["goals"]:
            continue
        d = out.setdefault(str(r["team_size"]), {"diffs": [], "instances": 0})
        d["instances"] += 1
        d["diffs"] += [r["arrival_steps"][v] - q["arrival_steps"][v] for v in r["arrival_steps"]
                       if r["arrival_steps"][v] is not None and q["arrival_steps"][v] is not None]
    for _P, d in out.items():
        x = np.array(d.pop("diffs"), float)
        vals, counts = np.unique(x, return_counts=True)
        d.update(n_vehicles=int(x.size), mean_per_vehicle=float(x.mean()) if x.size else float("nan"),
                 max_per_vehicle=float(x.max()) if x.size else float("nan"),
                 histogram={str(int(a)): int(b) for a, b in zip(vals, counts)})
    return out


def path_length_m(rows: np.ndarray) -> float:
    """Length (m) of the path flown through trajectory rows (t_s, x, y, vx, vy, ax, ay): the exact ZOH
    parabola of each step, its speed |v + a tau| integrated by 8-point Gauss-Legendre on each side of
    the instant of least speed (where a reversal puts a kink in it), exact to well below a millimetre on
    the paper's scale."""
    if len(rows) < 2:
        return 0.0
    x, w = np.polynomial.legendre.leggauss(8)
    dt = np.diff(rows[:, 0])
    v, a = rows[:-1, 3:5], rows[:-1, 5:7]
    aa = np.sum(a * a, axis=1)
    t_min = np.clip(np.divide(-np.sum(v * a, axis=1), aa, out=np.zeros_like(aa), where=aa > 0), 0.0, dt)
    total = 0.0
    for lo, hi in ((np.zeros_like(dt), t_min), (t_min, dt)):
        h = (hi - lo)[:, None]
        tau = lo[:, None] + (x[None, :] + 1.0) / 2.0 * h
        speed = np.hypot(v[:, :1] + a[:, :1] * tau, v[:, 1:] + a[:, 1:] * tau)
        total += float(np.sum(speed * w[None, :] * h / 2.0))
    return total


def compare_paths(records, reference) -> dict:
    """Per team size: each DMPC vehicle's flown path here over the same vehicle's in ``reference`` (same
    instance), for vehicles that arrived in both: mean and max extra path (%), and the mean extra (m)."""
    ref = {(r["team_size"], r["instance"]): r for r in reference if r["planner"] == "dmpc"}
    out: dict = {}
    for r in records:
        q = ref.get((r["team_size"], r["instance"]))
        if r["planner"] != "dmpc" or q is None or q["x0"] != r["x0"] or q["goals"] != r["goals"] or "path_m" not in q:
            continue
        d = out.setdefault(str(r["team_size"]), {"rel": [], "abs": []})
        for v, m in r["path_m"].items():
            if r["arrival_steps"][v] is not None and q["arrival_steps"][v] is not None and q["path_m"][v] > 0:
                d["rel"].append(m / q["path_m"][v] - 1.0)
                d["abs"].append(m - q["path_m"][v])
    for _P, d in out.items():
        rel, ab = np.array(d.pop("rel")), np.array(d.pop("abs"))
        d.update(n_vehicles=int(rel.size), mean_extra_pct=float(100 * rel.mean()) if rel.size else float("nan"),
                 max_extra_pct=float(100 * rel.max()) if rel.size else float("nan"),
                 mean_extra_m=float(ab.mean()) if ab.size else float("nan"))
    return out


def print_summary(s):
    print("\nTable I: computation time of the second planner step (s)")
    print(f"{'P':>3} {'planner':12s} {'n':>3} {'min':>8} {'mean':>8} {'max':>8} {'std':>8} | all steps mean/max"
          " | step-2 CPU s mean / max | step-2 work (HiGHS nodes + simplex iterations) mean / max")
    for row in s["table1"].values():
        print(f"{row['team_size']:>3} {row['planner']:12s} {row['n']:>3} {row['min']:8.3f} {row['mean']:8.3f} "
              f"{row['max']:8.3f} {row['std']:8.3f} | {row['all_steps_mean']:.3f} / {row['all_steps_max']:.3f}"
              f" | cpu {row['step2_cpu_mean']:.3f} / {row['step2_cpu_max']:.3f}"
              f" | work {row['step2_work_mean']:.0f} / {row['step2_work_max']}")
    if s["speedup_centralized_over_dmpc"]:
        print("centralized / DMPC mean step-2 time: " +
              ", ".join(f"P={k}: {v:.1f}x" for k, v in s["speedup_centralized_over_dmpc"].items()) +
              "; CPU time: " + ", ".join(f"P={k}: {v:.1f}x" for k, v in s["speedup_cpu_centralized_over_dmpc"].items()))
    print("\nFig. 5: arrival step DMPC - centralized per vehicle (value: count)")
    for P, d in s["fig5_arrival_diff"].items():
        print(f"  P={P}: mean {d['mean']:+.2f}  " + "  ".join(f"{k}:{v}" for k, v in d["histogram"].items()))
    for P, d in s.get("arrival_given_up", {}).items():
        print(f"arrival steps given up vs the reference run, P={P} ({d['instances']} instances): mean "
              f"{d['mean_per_vehicle']:+.3f} per vehicle, max {d['max_per_vehicle']:+.0f}  "
              + "  ".join(f"{k}:{v}" for k, v in d["histogram"].items()))
    t = s["totals"]
    print(f"\nruns {t['runs']}: goals not reached in {t['not_reached']}, separation losses {t['separation_losses']} "
          f"(min separation {t['min_separation']:.4f} m vs L = {t['L_m']} m), infeasible sub-problems "
          f"{t['infeasible']}, fallbacks {t['fallbacks']}, time-outs {t['timeouts']}, "
          f"infeasible candidates {t['candidate_infeasible']}")
