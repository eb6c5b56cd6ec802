"""A campaign's report.md and its figures, read from summary.json's content and the runs' records (never
recomputed here): verdict rates per axis value, minimum separation against L, linear vs JSBSim minimum
separation, a table per axis-value combination and the worst runs with the commands that open them.

Figures use matplotlib's object API (Figure, not pyplot): no process-wide figure state.
"""
from __future__ import annotations

import io
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from harness.campaigns.summary import wilson
from harness.outputs.report import atomic_write

VERDICT_COLOURS = {"held": "#2e7d32", "held_although_assumption_broke": "#f9a825", "lost_assumption_broke": "#ef6c00",
                   "lost_assumptions_held": "#b71c1c", "lost_no_guarantee": "#7b1fa2", "diverged": "#424242"}


# An axis with more numeric values than this (a sampled, continuous axis: every run its own value) is drawn
# binned or per run: one bar or box per value is unreadable at a campaign's 60 samples.
MAX_VALUES = 12
BINS = 6


def _label(v: Any) -> str:
    if isinstance(v, float):
        return format(v, ".4g")  # a sampled value to 4 digits: 7.752, not 7.752040805590973
    return v if isinstance(v, str) else json.dumps(v)


def _numeric(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _continuous(values: Sequence[Any]) -> bool:
    """Many numeric values: drawn binned (rates) or per run (separation, colours), not one by one."""
    return len(values) > MAX_VALUES and all(_numeric(v) for v in values)


def _binned(rows: list[dict], worlds: Sequence[str]) -> list[dict]:
    """A continuous axis's per-value rows (summary marginals) summed into BINS equal-width bins of its range:
    rows of the same form, the value a "[lo, hi)" label, the held rate's Wilson interval of the bin."""

    vals = np.array([float(r["value"]) for r in rows])
    edges = np.linspace(vals.min(), vals.max(), BINS + 1)
    idx = np.clip(np.searchsorted(edges, vals, side="right") - 1, 0, BINS - 1)
    out = []
    for b in range(BINS):
        members = [r for r, i in zip(rows, idx) if i == b]
        if not members:
            continue
        ws = {}
        for w in worlds:
            verdicts: dict[str, int] = {}
            for r in members:
                for k, c in r["worlds"][w]["verdicts"].items():
                    verdicts[k] = verdicts.get(k, 0) + c
            n = sum(r["worlds"][w]["n"] for r in members)
            held = sum(r["worlds"][w]["held"] for r in members)
            ci = wilson(held, n)
            ws[w] = {"n": n, "verdicts": verdicts, "held": held, "held_rate": held / n if n else None,
                     "held_wilson95": list(ci) if ci else None}
        close = "]" if b == BINS - 1 else ")"
        out.append({"value": f"[{edges[b]:.3g}, {edges[b + 1]:.3g}{close}", "binned": True,
                    "failed": sum(r.get("failed", 0) for r in members), "worlds": ws})
    return out


def _png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, dpi=90, format="png")
    return buf.getvalue()


def rates_figure(summary: dict) -> bytes | None:
    """Stacked verdict fractions per axis value (one row per world, one column per axis), with the
    Wilson 95 % interval of the held rate as an error bar."""
    from matplotlib.figure import Figure

    worlds, axes = summary["worlds"], summary["axes"] or [None]
    fig = Figure(figsize=(4.2 * len(axes), 2.8 * len(worlds)), constrained_layout=True)
    grid = fig.subplots(len(worlds), len(axes), squeeze=False)
    for i, w in enumerate(worlds):
        for j, a in enumerate(axes):
            ax = grid[i][j]
            rows = summary["marginals"][a] if a else [{"value": "all", **summary["all"]}]
            if a and all(_numeric(r["value"]) for r in rows):
                rows = sorted(rows, key=lambda r: r["value"])  # a numeric axis reads left to right
                if _continuous([r["value"] for r in rows]):
                    rows = _binned(rows, worlds)
            x = np.arange(len(rows))
            bottom = np.zeros(len(rows))
            for verdict, colour in VERDICT_COLOURS.items():
                frac = np.array([(r["worlds"][w]["verdicts"].get(verdict, 0) / r["worlds"][w]["n"])
                                 if r["worlds"][w]["n"] else 0.0 for r in rows])
                if frac.any():
                    ax.bar(x, frac, bottom=bottom, color=colour, label=verdict, width=0.7)
                bottom += frac
            for k, r in enumerate(rows):
                st = r["worlds"][w]
                if st["held_wilson95"]:
                    lo, hi = st["held_wilson95"]
                    ax.errorbar(k, st["held_rate"], yerr=[[st["held_rate"] - lo], [hi - st["held_rate"]]],
                                color="black", capsize=3, lw=1)
                ax.text(k, 1.02, f"n={st['n']}" + (f", {r['failed']} failed" if r.get("failed") else ""), ha="center", fontsize=7)
            binned = any(r.get("binned") for r in rows)
            ax.set_xticks(x, [_label(r["value"]) for r in rows], fontsize=7 if binned else 8,
                          rotation=25 if binned else 0, ha="right" if binned else "center")
            ax.set_ylim(0, 1.1)
            ax.set_xlabel(a.rsplit(".", 1)[-1] if a else "")
            ax.set_ylabel(f"{w}: fraction of runs")
            if i == 0 and j == len(axes) - 1:
                ax.legend(fontsize=6, loc="lower right")
    fig.suptitle("Verdicts per axis value (error bar: held rate, Wilson 95 %)", fontsize=10)
    return _png(fig)


def _group_label(axes: dict) -> str:
    return ", ".join(f"{k.rsplit('.', 1)[-1]}={_label(v)}" for k, v in axes.items()) or "all"


def separation_figure(summary: dict, records: Sequence[dict]) -> bytes | None:
    """Minimum separation minus L per group and world (0 = exactly L): a box per group, runs as dots."""
    from matplotlib.figure import Figure

    worlds = summary["worlds"]
    groups = summary["groups"]
    sampled = [a for a in summary["axes"] if _continuous([r["value"] for r in summary["marginals"][a]])]
    if sampled:
        return _separation_per_run(summary, records, sampled[0])
    fig = Figure(figsize=(max(5.0, 0.7 * len(groups) + 2), 2.8 * len(worlds)), constrained_layout=True)
    grid = fig.subplots(len(worlds), 1, squeeze=False)
    labels = [_group_label(g["axes"]) for g in groups]
    keyed = [json.dumps(g["axes"], sort_keys=True) for g in groups]
    for i, w in enumerate(worlds):
        ax = grid[i][0]
        data: list[list[float]] = [[] for _ in groups]
        for r in records:
            ws = r.get("worlds", {}).get(w)
            if r.get("failure") or ws is None or ws["min_separation_m"] is None:
                continue
            data[keyed.index(json.dumps(r["axes"], sort_keys=True))].append(ws["min_separation_m"] - r["separation_L_m"])
        pos = [k for k, d in enumerate(data) if d]
        if pos:
            ax.boxplot([data[k] for k in pos], positions=pos, widths=0.5, showfliers=False)
            for k in pos:
                jitter = np.linspace(-0.15, 0.15, len(data[k])) if len(data[k]) > 1 else [0.0]
                ax.plot(np.asarray(jitter) + k, data[k], ".", color="#1565c0", ms=4, alpha=0.7)
        ax.axhline(0.0, color="#b71c1c", lw=1, ls="--", label="L (separation required)")
        ax.set_xticks(range(len(groups)), labels, rotation=30 if len(groups) > 4 else 0, ha="right" if len(groups) > 4 else "center", fontsize=7)
        ax.set_ylabel(f"{w}: min sep - L (m)")
        ax.legend(fontsize=7)
    fig.suptitle("Minimum separation against L, per axis-value combination", fontsize=10)
    return _png(fig)


def _separation_per_run(summary: dict, records: Sequence[dict], axis: str) -> bytes:
    """Minimum separation minus L of every run against a sampled axis's value, coloured by verdict (with a
    continuous axis every run is its own axis-value combination)."""
    from matplotlib.figure import Figure

    worlds = summary["worlds"]
    fig = Figure(figsize=(7.0, 2.8 * len(worlds)), constrained_layout=True)
    grid = fig.subplots(len(worlds), 1, squeeze=False)
    for i, w in enumerate(worlds):
        ax = grid[i][0]
        seen = set()
        for r in records:
            ws = r.get("worlds", {}).get(w)
            if r.get("failure") or ws is None or ws["min_separation_m"] is None:
                continue
            v = ws["verdict"]
            ax.plot(r["axes"][axis], ws["min_separation_m"] - r["separation_L_m"], "o", ms=4,
                    color=VERDICT_COLOURS.get(v, "#000000"), label=None if v in seen else v)
            seen.add(v)
        ax.axhline(0.0, color="#b71c1c", lw=1, ls="--", label="L (separation required)")
        ax.set_xlabel(axis.rsplit(".", 1)[-1])
        ax.set_ylabel(f"{w}: min sep - L (m)")
        ax.legend(fontsize=7)
    fig.suptitle("Minimum separation against L, per run", fontsize=10)
    return _png(fig)


def scatter_figure(summary: dict, records: Sequence[dict]) -> bytes | None:
    """JSBSim vs linear minimum separation per run (only when both worlds flew)."""
    from matplotlib.figure import Figure

    if set(summary["worlds"]) != {"linear", "jsbsim"}:
        return None
    pts = [(r["worlds"]["linear"]["min_separation_m"], r["worlds"]["jsbsim"]["min_separation_m"], r)
           for r in records if not r.get("failure") and r["worlds"]["linear"]["min_separation_m"] is not None
           and r["worlds"]["jsbsim"]["min_separation_m"] is not None]
    if not pts:
        return None
    fig = Figure(figsize=(5.2, 4.6), constrained_layout=True)
    ax = fig.subplots()
    first = summary["axes"][0] if summary["axes"] else None
    cmap = __import__("matplotlib").colormaps["viridis"]
    distinct = {json.dumps(p[2]["axes"][first]): p[2]["axes"][first] for p in pts} if first else {}
    if _continuous(list(distinct.values())):
        # a sampled axis: its value as a colour scale, not one legend entry per run
        sc = ax.scatter([p[0] for p in pts], [p[1] for p in pts], s=14, c=[p[2]["axes"][first] for p in pts],
                        cmap=cmap)
        fig.colorbar(sc, ax=ax, label=str(first).rsplit(".", 1)[-1])
        values = []
    else:
        values = sorted({json.dumps(p[2]["axes"][first]) for p in pts}) if first else ["all"]
    for n, v in enumerate(values):
        sel = [p for p in pts if not first or json.dumps(p[2]["axes"][first]) == v]
        ax.scatter([p[0] for p in sel], [p[1] for p in sel], s=14, color=cmap(n / max(1, len(values) - 1)),
                   label=f"{first.rsplit('.', 1)[-1]}={v}" if first else "runs")
    Ls = sorted({p[2]["separation_L_m"] for p in pts})
    lo = min(min(p[0] for p in pts), min(p[1] for p in pts), Ls[0]) * 0.95
    hi = max(max(p[0] for p in pts), max(p[1] for p in pts)) * 1.05
    ax.plot([lo, hi], [lo, hi], color="grey", lw=0.8, label="jsbsim = linear")
    for L in Ls:
        ax.axvline(L, color="#b71c1c", lw=0.8, ls="--")
        ax.axhline(L, color="#b71c1c", lw=0.8, ls="--")
    ax.set_xlabel("linear twin: min separation (m)")
    ax.set_ylabel("JSBSim: min separation (m)")
    ax.set_title("Per run; dashed: L", fontsize=9)
    ax.legend(fontsize=7)
    return _png(fig)


def _fmt(x: float | None, spec: str = ".1f") -> str:
    return "n/a" if x is None else format(x, spec)


def failed_note(group: dict) -> str:
    return f" (+{group['failed']} failed)" if group["failed"] else ""


def markdown(summary: dict, plots: Sequence[str]) -> str:
    s = summary
    lines = [f"# Campaign {s['campaign']}", "",
             f"From `{s['source']}`; worlds {', '.join(s['worlds'])}; campaign seed {s['seed']} "
             f"({s['seed_pairing']} seeds across axis values).", "",
             f"Runs: {s['runs_done']} of {s['runs_total']} done, {s['runs_failed']} failed, {s['runs_pending']} pending.",
             "", "'held' counts runs whose separation held with every audited assumption holding (disturbance "
             "within F_w, feasible sub-problems, fresh states, speeds in the band). 'covering F_w': the smallest "
             "bound that covers every planner step of a run (its largest ||w||_inf); 'feasible with it': of the runs "
             "that needed more than the bound they flew with, those whose linear twin, flown again with their "
             "covering bound, has no infeasible sub-problem and every aircraft arriving (the counterfactual).", ""]
    for w in s["worlds"]:
        lines += [f"## {w}", "",
                  "| axes | n | held | rate (Wilson 95 %) | min sep p05 / p50 (m) | margin over L min (m) | "
                  "max ratio p50 / max | runs over F_w | covering F_w p50 / max (m/s^2) | "
                  "feasible with it | runs infeasible | all arrived | step time mean / max (s) |",
                  "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for g in [*s["groups"], {**s["all"], "axes": {"all": "runs"}}]:
            st = g["worlds"][w]
            ci = st["held_wilson95"]
            ms, mg, mr = st["min_separation_m"] or {}, st["margin_over_L_m"] or {}, st["max_ratio"] or {}
            cov = st.get("covering_f_w_mps2") or {}
            label = "**all**" if g["axes"] == {"all": "runs"} else _group_label(g["axes"])
            lines.append(
                f"| {label} | {st['n']}{failed_note(g)} "
                f"| {st['held']} | {_fmt(st['held_rate'], '.0%')} ({_fmt(ci[0] if ci else None, '.0%')}-{_fmt(ci[1] if ci else None, '.0%')}) "
                f"| {_fmt(ms.get('p05'))} / {_fmt(ms.get('p50'))} | {_fmt(mg.get('min'))} "
                f"| {_fmt(mr.get('p50'), '.2f')} / {_fmt(mr.get('max'), '.2f')} | {st['runs_exceeding_F_w']} "
                f"| {_fmt(cov.get('p50'), '.3f')} / {_fmt(cov.get('max'), '.3f')} "
                f"| {st.get('runs_feasible_with_covering_f_w', 0)} of {st.get('runs_needing_larger_f_w', 0)} "
                f"| {st['runs_infeasible']} | {st['runs_all_arrived']} "
                f"| {_fmt(st['solve']['step_time_mean_s'], '.3f')} / {_fmt(st['solve']['step_time_max_s'], '.3f')} |")
        lines.append("")
    lines += [f"![{p}]({p})" for p in plots] + [""]
    for w in s["worlds"]:
        if not s["worst"][w]:
            continue
        lines += [f"## Worst runs, {w} (smallest margin over L, highest ratio)", "",
                  "| run | verdict | min sep (m) | margin (m) | max ratio | open |", "|---|---|---|---|---|---|"]
        for r in s["worst"][w]:
            lines.append(f"| `{r['key']}` | {r['verdict']} | {_fmt(r['min_separation_m'])} | {_fmt(r['margin_over_L_m'])} "
                         f"| {_fmt(r['max_ratio'], '.2f')} | `{r['view'] if s['keep'] == 'full' else r['reproduce']}` |")
        lines.append("")
    if s["failures"]:
        lines += ["## Failed runs", "", *[f"- `{f['key']}`: {f['failure']}" for f in s["failures"]], "",
                  "Each failed run's traceback is in `runs/<key>/error.txt`.", ""]
    return "\n".join(lines)


def write_report(out: Path, summary: dict, records: Sequence[dict]) -> list[str]:
    """Write DIR/plots/*.png and DIR/report.md; records: this campaign's runs.jsonl lines. Returns the
    plot paths relative to DIR."""

    plots = []
    done = list(records)
    for name, make in (("rates.png", lambda: rates_figure(summary)),
                       ("separation.png", lambda: separation_figure(summary, done)),
                       ("linear_vs_jsbsim.png", lambda: scatter_figure(summary, done))):
        if summary["runs_done"] == summary["runs_failed"]:
            break  # nothing flown to plot
        png = make()
        if png:
            atomic_write(out / "plots" / name, png)
            plots.append(f"plots/{name}")
    atomic_write(out / "report.md", markdown(summary, plots))
    return plots
