"""The `harness` command: parses, loads and calls; the work is in harness.run and friends."""
from __future__ import annotations

import argparse
import sys


def _build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="harness", description="Fly linear-model planners around JSBSim 6-DOF aircraft.")
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="run a scenario: linear twin + JSBSim, report, recording, tlog")
    r.add_argument("scenario")
    r.add_argument("--out", default=None, help="run directory (default: <outputs.dir>/<name>-<seed>)")
    r.add_argument("--world", choices=["linear", "jsbsim", "both"], default="both")
    r.add_argument("--set", action="append", default=[], metavar="KEY.PATH=VALUE", help="override a scenario value")
    r.add_argument("--mavlink", default=None, metavar="udpout:HOST:PORT", help="mirror the link to a ground station")
    r.add_argument("--realtime", action="store_true", help="pace the run to the wall clock")
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    c = sub.add_parser("compare", help="linear vs 6-DOF separation of a run, or two runs side by side")
    c.add_argument("runs", nargs="+")
    v = sub.add_parser("view", help="open a run's rerun recording")
    v.add_argument("run")
    return p


def main(argv: list[str] | None = None) -> int:
    args = _build_parser().parse_args(argv)
    print(f"harness {args.cmd}: not implemented yet", file=sys.stderr)
    return 1


if __name__ == "__main__":
    sys.exit(main())
