"""A campaign's statistics, a pure function of its runs' records (runs.jsonl): summary.json's content.

Per axis-value combination (a group: every seed of one grid point) and per world: the verdict counts,
the rate of runs ``held`` with every assumption holding and its Wilson 95 % interval (honest at the
small counts and the 0 % / 100 % rates campaigns produce, where the normal approximation is not),
quantiles of the minimum separation and of the disturbance ratio ||w||/F_w, and the planner's solve
times. Marginals per axis value feed the report's rate plot; the worst runs are listed so they can be
opened or flown again.
"""
from __future__ import annotations

import math
from collections import Counter
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from harness.campaigns.spec import CampaignPlan, canonical

Z95 = 1.959963984540054  # two-sided 95 % normal quantile
QUANTILES = {"min": 0.0, "p05": 0.05, "p50": 0.5, "p95": 0.95, "max": 1.0}
WORST_N = 5


def wilson(k: int, n: int, z: float = Z95) -> tuple[float, float] | None:
    """Wilson score interval for k successes in n trials (None when n = 0)."""
    if n <= 0:
        return None
    p = k / n
    den = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    # The interval holds p; at k = 0 or k = n its end meets p only up to rounding (0 of 3: a lower end of
    # 1e-17), and an end on the wrong side of p is a negative error bar, which matplotlib refuses.
    return min(p, max(0.0, centre - half)), max(p, min(1.0, centre + half))


def quantiles(values: Iterable[float | None]) -> dict[str, float] | None:
    xs = np.array([v for v in values if v is not None and math.isfinite(v)], dtype=float)
    if xs.size == 0:
        return None
    return {name: float(np.quantile(xs, q)) for name, q in QUANTILES.items()}


def _mean(values: Iterable[float | None]) -> float | None:
    xs = [v for v in values if v is not None]
    return float(np.mean(xs)) if xs else None


def world_stats(recs: Sequence[dict], world: str) -> dict[str, Any]:
    """Statistics of one world over the finished (not failed) runs that flew it."""
    ws = [r["worlds"][world] for r in recs if world in r.get("worlds", {})]
    held = sum(1 for w in ws if w["verdict"] == "held")
    ci = wilson(held, len(ws))
    margins = [(w["min_separation_m"] - r["separation_L_m"]) if w["min_separation_m"] is not None
               and r.get("separation_L_m") is not None else None
               for r in recs for w in [r.get("worlds", {}).get(world)] if w is not None]
    return {
        "n": len(ws),
        "verdicts": dict(sorted(Counter(w["verdict"] for w in ws).items())),
        "held": held,
        "held_rate": held / len(ws) if ws else None,
        "held_wilson95": list(ci) if ci else None,
        "min_separation_m": quantiles(w["min_separation_m"] for w in ws),
        "margin_over_L_m": quantiles(margins),
        "max_ratio": quantiles(w["max_ratio"] for w in ws),
        "runs_exceeding_F_w": sum(1 for w in ws if w["steps_exceeding"] > 0),
        # the counterfactual over the runs (records written before it existed have neither key)
        "covering_f_w_mps2": quantiles(w.get("covering_f_w_mps2") for w in ws),
        "runs_needing_larger_f_w": sum(1 for w in ws if w.get("covering_bound_feasible") is not None),
        "runs_feasible_with_covering_f_w": sum(1 for w in ws if w.get("covering_bound_feasible")),
        "runs_infeasible": sum(1 for w in ws if w["infeasible"] > 0),
        "runs_all_arrived": sum(1 for w in ws if w["arrived"] == w["aircraft"]),
        "solve": {
            "step_time_mean_s": _mean(w.get("step_time_mean_s") for w in ws),
            "step_time_max_s": max((w["step_time_max_s"] for w in ws if w.get("step_time_max_s") is not None), default=None),
            "timeouts": sum(w.get("timeouts", 0) for w in ws),
            "work_mean": _mean(w.get("work") for w in ws),
            "work_max": max((w["work"] for w in ws if w.get("work") is not None), default=None),
        },
        "wall_s_mean": _mean(w.get("wall_s") for w in ws),
    }


def _group(recs: Sequence[dict], worlds: Sequence[str], axes: dict[str, Any]) -> dict[str, Any]:
    ok = [r for r in recs if not r.get("failure")]
    return {"axes": axes, "n": len(recs), "failed": len(recs) - len(ok),
            "worlds": {w: world_stats(ok, w) for w in worlds}}


def worst_runs(recs: Sequence[dict], world: str, out_dir: str, keep_full: bool) -> list[dict[str, Any]]:
    """The WORST_N runs with the smallest margin over L, then any more among the highest ratios."""
    ok = [r for r in recs if not r.get("failure") and world in r["worlds"]
          and r["worlds"][world]["min_separation_m"] is not None]
    by_margin = sorted(ok, key=lambda r: (r["worlds"][world]["min_separation_m"] - r["separation_L_m"], r["key"]))
    by_ratio = sorted((r for r in ok if r["worlds"][world]["max_ratio"] is not None),
                      key=lambda r: (-r["worlds"][world]["max_ratio"], r["key"]))
    picked: list[dict] = []
    for r in by_margin[:WORST_N] + by_ratio[:WORST_N]:
        if r not in picked:
            picked.append(r)
    rows = []
    for r in picked:
        w = r["worlds"][world]
        run_dir, full_dir = f"{out_dir}/runs/{r['key']}", f"{out_dir}/reruns/{r['key']}"
        rows.append({"key": r["key"], "axes": r["axes"], "seed": r["seed"], "verdict": w["verdict"],
                     "min_separation_m": w["min_separation_m"],
                     "margin_over_L_m": w["min_separation_m"] - r["separation_L_m"], "max_ratio": w["max_ratio"],
                     "run_dir": run_dir,
                     # every run is deterministic given its resolved scenario: fly it again in full
                     "reproduce": f"harness run {run_dir}/scenario.resolved.yaml --world {world} --out {full_dir}",
                     "view": f"harness view {run_dir}" if keep_full else f"harness view {full_dir}"})
    return rows


def summarize(plan: CampaignPlan, records: Sequence[dict], out_dir: str) -> dict[str, Any]:
    """summary.json: records are runs.jsonl's lines of this plan's keys (any order)."""
    c = plan.campaign
    worlds = plan.worlds
    order = {r.key: i for i, r in enumerate(plan.runs)}
    recs = sorted((r for r in records if r["key"] in order), key=lambda r: order[r["key"]])
    axes = list(c.axes)
    groups: dict[str, list[dict]] = {}
    group_axes: dict[str, dict] = {}
    for run in plan.runs:  # groups in the campaign's order, even those with no finished run yet
        g = canonical(run.axes)
        groups.setdefault(g, [])
        group_axes.setdefault(g, run.axes)
    for r in recs:
        groups[canonical(r["axes"])].append(r)
    marginals = {}
    for a in axes:
        vals: dict[str, tuple[Any, list[dict]]] = {}
        for run in plan.runs:
            vals.setdefault(canonical(run.axes[a]), (run.axes[a], []))
        for r in recs:
            vals[canonical(r["axes"][a])][1].append(r)
        marginals[a] = [{"value": v, **_group(rs, worlds, {a: v})} for v, rs in vals.values()]
    failed = [r for r in recs if r.get("failure")]
    return {
        "campaign": c.name, "source": str(plan.source), "worlds": list(worlds), "keep": c.keep,
        "seed": c.seed, "seed_pairing": c.seed_pairing, "axes": axes,
        "runs_total": len(plan.runs), "runs_done": len(recs), "runs_failed": len(failed),
        "runs_pending": len(plan.runs) - len(recs),
        "all": _group(recs, worlds, {}),
        "groups": [_group(groups[g], worlds, group_axes[g]) for g in groups],
        "marginals": marginals,
        "worst": {w: worst_runs(recs, w, out_dir, c.keep == "full") for w in worlds},
        "failures": [{"key": r["key"], "failure": r["failure"]} for r in failed],
    }
