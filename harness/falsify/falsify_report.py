"""A finished search's outputs: the worst case flown again as a complete run directory (``worst/``, with
the command that replays it), summary.json, convergence.png (best robustness against evaluations, per
arm) and report.md (what was searched, the verdict, the worst case in words, its counterfactual).
"""
from __future__ import annotations

import json
import math
import os
import shutil
import uuid
from pathlib import Path
from typing import IO, Any

from harness.falsify.search_spec import SearchPlan


def _worst(records: list[dict[str, Any]]) -> dict[str, Any] | None:
    ok = [r for r in records if r.get("loss") is not None]
    return min(ok, key=lambda r: r["loss"]) if ok else None


def replay_command(run_dir: Path, world: str) -> str:
    return f"harness run {run_dir / 'scenario.resolved.yaml'} --world {world} --out {run_dir.parent / 'replay'}"


def fly_worst(plan: SearchPlan, out: Path, records: list[dict[str, Any]], quiet: bool, stream: IO[str]) -> dict | None:
    """Fly the worst evaluation again into out/worst (every output: recording, report, tlog) unless it is
    there already; its worst.json: key, robustness logged and replayed, the replay command."""
    from harness.campaigns.spec import RunSpec, build_scenario
    from harness.falsify.requirements import robustness
    from harness.outputs.report import atomic_write
    from harness.outputs.run_directory import execute, prepare_run_dir

    w = _worst(records)
    if w is None:
        return None
    dest = out / "worst"
    meta = dest / "worst.json"
    if meta.is_file():
        old = json.loads(meta.read_text())
        if old.get("key") == w["key"] and old.get("task") == w["task"]:
            return old
    s = plan.search
    if not quiet:
        print(f"harness falsify: flying the worst case {w['key']} again with every output", file=stream, flush=True)
    gen = {k.removeprefix("generator."): v for k, v in w["parameters"].items() if k.startswith("generator.")}
    gen.update({k.removeprefix("generator."): v for k, v in s.set.items() if k.startswith("generator.")})
    run = RunSpec(w["key"], w["parameters"], w["seed"], tuple(w["overrides"]), gen)
    scn = build_scenario(plan.base_raw, plan.generator, run, f"{plan.source}: worst {w['key']}", plan.trusted_planners)
    tmp = out / f".worst-partial-{uuid.uuid4().hex[:6]}"
    prepare_run_dir(tmp)
    execute(scn, tmp, worlds=(s.world,), keep="full", parallel=False)
    rob, margins = robustness(s.requirement, tmp, s.world, scn)
    info = {"key": w["key"], "task": w["task"], "arm": w["arm"], "robustness_logged": w["robustness"],
            "robustness_replayed": rob if math.isfinite(rob) else None, "margins": margins,
            "command": replay_command(dest, s.world)}
    atomic_write(tmp / "worst.json", json.dumps(info, indent=1))
    atomic_write(tmp / "REPLAY", info["command"] + "\n")
    if dest.exists():
        shutil.rmtree(dest)
    os.replace(tmp, dest)
    return info


def arm_summary(recs: list[dict[str, Any]]) -> dict[str, Any]:
    best, curve, first_false, best_at = None, [], None, None
    for r in recs:
        lo = r.get("loss")
        if lo is not None and (best is None or lo < best):
            best, best_at = lo, r["index"]
        curve.append(best)
        if r.get("falsified") and first_false is None:
            first_false = r["index"]
    worst = _worst(recs)
    return {"evaluations": len(recs), "failed": sum(1 for r in recs if r.get("loss") is None),
            "falsified": sum(1 for r in recs if r.get("falsified")), "first_falsified_at": first_false,
            "best_loss": best, "best_at": best_at, "worst_key": worst["key"] if worst else None,
            "worst_robustness": worst.get("robustness_text") if worst else None, "curve": curve}


def reach(curve: list[float | None], target: float | None) -> int | None:
    """The first evaluation (1-based) at which the best-so-far reached target (<=), or None."""
    if target is None:
        return None
    return next((i for i, b in enumerate(curve, 1) if b is not None and b <= target), None)


def _plot(path: Path, arms: dict[str, dict[str, Any]], what: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from harness.outputs.report import atomic_write

    fig, ax = plt.subplots(figsize=(7, 4))
    for name, a in arms.items():
        xs = [i for i, b in enumerate(a["curve"], 1) if b is not None]
        ax.step(xs, [a["curve"][i - 1] for i in xs], where="post", label=f"{name} ({a['optimizer']})")
    ax.axhline(0.0, color="k", lw=0.8, ls="--")
    ax.set_xlabel("evaluations")
    ax.set_ylabel(f"best robustness so far ({what})")
    ax.legend()
    ax.grid(alpha=0.3)
    import io

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    atomic_write(path, buf.getvalue())


def _words(plan: SearchPlan, out: Path, w: dict[str, Any]) -> tuple[str, str | None]:
    """The worst case in words, and its counterfactual statement (JSBSim world) when there is one."""
    import numpy as np

    from harness.falsify.adversary import adversary_for
    from harness.falsify.search_spec import build

    rep = json.loads((out / "worst" / "report.json").read_text())
    world = rep["worlds"][plan.search.world]
    scn = build(plan, {}, None, "check", f"{plan.source}: base")
    adv = adversary_for(plan, scn)
    text = []
    if w["parameters"]:
        text.append("with " + ", ".join(f"{k} = {v}" for k, v in w["parameters"].items()))
    if adv is not None and w.get("adversary") is not None:
        text.append(adv.describe(np.asarray(w["adversary"]), world, scn.planner.T_s))
    text.append(f"verdict {world['verdict']}; " + " ".join(world.get("explanation", [])[:2]))
    cf = world.get("counterfactual") or {}
    return "; ".join(text), cf.get("statement")


def write_outputs(plan: SearchPlan, out: Path, budget: int, records: list[dict[str, Any]], worst: dict | None) -> dict:
    """summary.json, convergence.png and report.md; the summary (with its one-sentence statement)."""
    from harness.outputs.report import atomic_write

    s = plan.search
    what = s.requirement.stl and "STL" or s.requirement.builtin
    arms = {}
    for arm in dict.fromkeys(r["arm"] for r in records):
        recs = [r for r in records if r["arm"] == arm]
        arms[arm] = {"optimizer": recs[0]["optimizer"], **arm_summary(recs)}
    if "search" in arms and "random" in arms:
        target = arms["random"]["best_loss"]
        arms["search"]["reaches_random_final_at"] = reach(arms["search"]["curve"], target)
    w = _worst(records)
    falsified = bool(w and w.get("falsified"))
    if w is None:
        statement = f"{s.name}: no evaluation finished"
    else:
        verdict = "FALSIFIED" if falsified else "not falsified"
        statement = (f"{s.name}: {verdict} in {len(records)} evaluations ({what}): the worst robustness "
                     f"{w.get('robustness_text')} at evaluation {w['key']}")
    summary = {"search": s.name, "world": s.world, "requirement": s.requirement.model_dump(), "budget": budget,
               "falsified": falsified, "statement": statement, "arms": arms, "worst": worst,
               "failed": sum(1 for r in records if r.get("loss") is None)}
    atomic_write(out / "summary.json", json.dumps(summary, indent=1))
    if records:
        _plot(out / "convergence.png", arms, what)
    atomic_write(out / "report.md", _markdown(plan, out, summary, w))
    return summary


def _markdown(plan: SearchPlan, out: Path, summary: dict, w: dict | None) -> str:
    s = plan.search
    lines = [f"# Search {s.name}", "", s.description.strip(), "", f"**{summary['statement']}.**", "",
             f"World `{s.world}`; requirement `{s.requirement.stl or s.requirement.builtin}`; "
             f"space: {', '.join(f'`{k}`' for k in s.space) or 'none'}; adversary: "
             f"{s.adversary.kind if s.adversary else 'none'}; seed {s.seed} ({s.seed_pairing} scenario seeds); "
             f"budget {summary['budget']} per arm.", "",
             "| arm | optimizer | evaluations | failed | falsified | first falsified at | worst robustness | at |",
             "|---|---|---|---|---|---|---|---|"]
    for name, a in summary["arms"].items():
        lines.append(f"| {name} | {a['optimizer']} | {a['evaluations']} | {a['failed']} | {a['falsified']} | "
                     f"{a['first_falsified_at'] or '-'} | {a['worst_robustness']} | {a['worst_key']} |")
    if "reaches_random_final_at" in summary["arms"].get("search", {}):
        r = summary["arms"]["search"]["reaches_random_final_at"]
        lines += ["", f"The search reached random search's final worst value at evaluation {r} of {summary['budget']}."
                  if r else "The search did not reach random search's final worst value."]
    lines += ["", "![convergence](convergence.png)", ""]
    if w is not None and summary.get("worst"):
        words, cf = _words(plan, out, w)
        wi = summary["worst"]
        lines += ["## The worst case", "", f"Evaluation `{w['key']}` ({w['arm']}): robustness {w.get('robustness_text')} "
                  f"(replayed: {wi.get('robustness_replayed')}); margins: "
                  + ", ".join(f"{k} {v if v is None else round(v, 4)}" for k, v in (w.get("margins") or {}).items()),
                  "", words.rstrip(".") + ".", ""]
        if cf:
            lines += [f"Counterfactual: {cf}", ""]
        lines += ["Replay it (a complete run directory is in `worst/`):", "", f"    {wi['command']}", ""]
    return "\n".join(lines)
