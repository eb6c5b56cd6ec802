"""Regenerate the docs' scenario table (docs/results.md) from real runs: every scenario in scenarios/ (or those named)
flown with `harness run`, its verdicts, minima, arrivals, disturbance ratios and wall time, written to
tools/results/scenarios.json and .md, and (with --write-docs) between docs/results.md's
`<!-- scenarios:begin -->` / `<!-- scenarios:end -->` markers.

    python tools/readme_tables.py [scenarios/x.yaml ...] [--write-docs]

Wall times are whole-process (this machine, at the time of the run): the table says so.
"""
from __future__ import annotations

import argparse
import json
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BEGIN, END = "<!-- scenarios:begin -->", "<!-- scenarios:end -->"


def run(path: Path, out: Path) -> dict:
    t0 = time.perf_counter()
    p = subprocess.run([sys.executable, "-m", "harness.cli", "run", "--exit-zero", str(path), "--quiet", "--out", str(out)],
                       capture_output=True, text=True, cwd=ROOT)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        return {"scenario": path.stem, "error": p.stderr.strip().splitlines()[-1] if p.stderr else f"exit {p.returncode}"}
    rep = json.loads((out / "report.json").read_text())
    row = {"scenario": path.stem, "wall_s": wall, "worlds": {}}
    for w, d in rep["worlds"].items():
        arr = d["arrivals"]
        row["worlds"][w] = {"verdict": d["verdict"], "min_separation_m": d["min_separation_m"],
                            "arrived": f"{sum(a['reached'] for a in arr.values())}/{len(arr)}",
                            "max_ratio": d["disturbance_audit"]["max_ratio"],
                            "steps_exceeding": d["disturbance_audit"]["steps_exceeding"],
                            "infeasible": d["planner_health"]["infeasible"],
                            "spread_s": (d.get("arrival") or {}).get("spread_s")}
    return row


def _f(x, nd=1):
    return "n/a" if x is None else f"{x:.{nd}f}"


def markdown(rows: list[dict]) -> str:
    lines = [f"Measured with `python tools/readme_tables.py` ({platform.machine()}, {platform.python_version()}, "
             f"{time.strftime('%Y-%m-%d')}); min separation in the planner's metric (m); ratio = max ||w||/F_w; "
             "wall = whole `harness run` process.", "",
             "| scenario | world | verdict | min sep (m) | arrived | max ratio (steps over) | infeasible | arrival spread (s) | wall (s) |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if "error" in r:
            lines.append(f"| {r['scenario']} | | error: {r['error']} | | | | | | |")
            continue
        for i, (w, d) in enumerate(r["worlds"].items()):
            lines.append(f"| {r['scenario'] if i == 0 else ''} | {w} | {d['verdict']} | {_f(d['min_separation_m'])} | "
                         f"{d['arrived']} | {_f(d['max_ratio'], 2)} ({d['steps_exceeding']}) | {d['infeasible']} | "
                         f"{_f(d['spread_s'], 3)} | {_f(r['wall_s'], 0) if i == 0 else ''} |")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenarios", nargs="*", type=Path)
    ap.add_argument("--write-docs", "--write-readme", dest="write_docs", action="store_true",
                    help="write the table into docs/results.md between its markers")
    args = ap.parse_args(argv)
    paths = args.scenarios or sorted((ROOT / "scenarios").glob("*.yaml"))
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for p in paths:
            rows.append(run(p, Path(tmp) / p.stem))
            print(json.dumps(rows[-1]), flush=True)
    res = ROOT / "tools" / "results"
    res.mkdir(parents=True, exist_ok=True)
    (res / "scenarios.json").write_text(json.dumps(rows, indent=1))
    md = markdown(rows)
    (res / "scenarios.md").write_text(md)
    print(md)
    if args.write_docs:
        readme = ROOT / "docs" / "results.md"
        text = readme.read_text()
        if BEGIN not in text or END not in text:
            print(f"docs/results.md has no {BEGIN} ... {END} markers", file=sys.stderr)
            return 1
        head, rest = text.split(BEGIN, 1)
        _, tail = rest.split(END, 1)
        readme.write_text(head + BEGIN + "\n" + md + END + tail)
    return 0


if __name__ == "__main__":
    sys.exit(main())
