"""The report's figures, drawn from the run's analyses (never recomputed here): top-down trajectories
with goals and the closest approach, separation per pair against L, and the disturbance audit.
Returns PNG bytes; harness/outputs/report.py writes them."""
from __future__ import annotations

import io
from collections.abc import Mapping

import numpy as np

from harness.analysis.world_analysis import WorldAnalysis
from harness.sim.results import RunResult


def _png(fig) -> bytes:
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    # zlib level 1 instead of the default 6: as lossless, 8 % larger for cross5's three figures, and about
    # 0.1 s less of the drawing a run waits for at its end (1.0 against 1.1 s for the three)
    fig.savefig(buf, dpi=90, format="png", pil_kwargs={"compress_level": 1})
    plt.close(fig)
    return buf.getvalue()


def _tight(fig) -> None:
    """fig.tight_layout()'s subplot parameters, set without leaving a layout engine on the figure: with one
    set (tight_layout leaves a placeholder), savefig runs the whole figure's draw once more, not rendering,
    before it renders it: 0.80-0.81 against 0.86-0.97 s for cross5's three figures. The same PNG bytes."""
    from matplotlib.layout_engine import TightLayoutEngine

    TightLayoutEngine().execute(fig)


def figures(result: RunResult, analyses: Mapping[str, WorldAnalysis]) -> list[tuple[str, bytes]]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    scn = result.scenario
    L = scn.planner.separation_L_m
    G = scn.planner.goal_tolerance_m
    names = list(result.worlds)
    out = []

    fig, axes = plt.subplots(1, len(names), figsize=(6 * len(names), 5.5), squeeze=False, sharex=True, sharey=True)
    for ax, name in zip(axes[0], names):
        an = analyses[name]
        for vid, tr in result.worlds[name].tracks.items():
            m = tr.active
            (ln,) = ax.plot(tr.pos_m[m, 0] / 1000, tr.pos_m[m, 1] / 1000, lw=1.2, label=vid)
            ax.plot(tr.pos_m[0, 0] / 1000, tr.pos_m[0, 1] / 1000, "o", color=ln.get_color())
        for a in scn.aircraft:
            for gx, gy in [(a.goal.x_m, a.goal.y_m)] + [(c.x_m, c.y_m) for c in a.goal_changes]:
                ax.add_patch(plt.Rectangle(((gx - G) / 1000, (gy - G) / 1000), 2 * G / 1000, 2 * G / 1000,
                                           fill=False, ec="k", lw=0.8))
        for th in scn.planner.options.get("threats", []) or []:
            ax.add_patch(plt.Circle((th["x_m"] / 1000, th["y_m"] / 1000), th["radius_m"] / 1000, color="r", alpha=0.2))
        if an.worst_pair and an.t_closest_s is not None:
            a, b = an.worst_pair
            pts = []
            for v in (a, b):
                tr = result.worlds[name].tracks[v]
                i = int(np.argmin(np.abs(tr.t_s - an.t_closest_s)))
                pts.append(tr.pos_m[i, :2] / 1000)
            ax.plot([pts[0][0], pts[1][0]], [pts[0][1], pts[1][1]], "k-", lw=2)
            ax.annotate(f"closest {a}-{b}: {an.min_separation_m:.0f} m at {an.t_closest_s:.0f} s", pts[0],
                        fontsize=8, xytext=(5, 5), textcoords="offset points")
        ax.set_title(f"{name}: top-down (ENU)")
        ax.set_xlabel("east (km)")
        ax.set_ylabel("north (km)")
        ax.set_aspect("equal")
        ax.legend(fontsize=7, loc="best")
    _tight(fig)
    out.append(("trajectories.png", _png(fig)))

    fig, axes = plt.subplots(len(names), 1, figsize=(10, 3.8 * len(names)), squeeze=False, sharex=True)
    lo = min((an.min_separation_m for an in analyses.values() if an.min_separation_m is not None), default=L)
    for ax, name in zip(axes[:, 0], names):
        an = analyses[name]
        for (a, b), s in an.series.items():
            ax.plot(s["t_s"], np.where(s["active"], s["sep_inf_m"], np.nan), lw=1, label=f"{a}-{b}")
        ax.axhline(L, color="r", ls="--", label=f"L = {L:g} m")
        if an.worst_pair and an.t_closest_s is not None:
            ax.plot([an.t_closest_s], [an.min_separation_m], "kv")
            ax.annotate(f"{'-'.join(an.worst_pair)} {an.min_separation_m:.0f} m", (an.t_closest_s, an.min_separation_m),
                        fontsize=8, xytext=(4, -12), textcoords="offset points")
        ax.set_ylim(max(0.0, min(lo, L) - 0.5 * L), 4 * L)
        ax.set_title(f"{name}: separation per pair, ||r_a - r_b||_inf (horizontal)")
        ax.set_ylabel("separation (m)")
        ax.legend(fontsize=7, ncol=2 if len(an.series) > 6 else 1, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    axes[-1, 0].set_xlabel("t (s)")
    _tight(fig)
    out.append(("separation.png", _png(fig)))

    fig, axes = plt.subplots(len(names), 1, figsize=(10, 3.4 * len(names)), squeeze=False, sharex=True)
    for ax, name in zip(axes[:, 0], names):
        for vid, d in analyses[name].disturbance.items():
            ax.plot(d["t_s"], d["ratio"], ".-", lw=0.8, label=vid)
        ax.axhline(1.0, color="r", ls="--", label="bound F_w")
        ax.set_title(f"{name}: equivalent disturbance per planner step")
        ax.set_ylabel("||w||_inf / F_w")
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    axes[-1, 0].set_xlabel("t (s)")
    _tight(fig)
    out.append(("disturbance.png", _png(fig)))
    return out
