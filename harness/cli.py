"""The `harness` command: parses, loads and calls; the work is in harness.sim.run_worlds, harness.outputs.report and friends.

Exit codes: see EXIT_CODES (``harness run`` gives the verdict as its status: CI can gate on it).
"""
from __future__ import annotations

import argparse
import os
import signal
import sys
from pathlib import Path

# harness run's statuses (the other commands: 0, 1, 2, 130). A verdict's status is the worst world's.
EXIT_HELD = 0  # separation held in every world flown, every audited assumption holding
EXIT_LOST = 3  # separation was lost in a world (whether or not an assumption broke, or the planner claims it)
EXIT_ASSUMPTION_BROKE = 4  # separation held in every world, but an assumption of the guarantee broke
EXIT_DIVERGED = 5  # an aircraft's state could not be trusted (NaN, stall, ground contact, upset)
EXIT_CODES = """exit status of harness run:
  0    separation held in every world flown, every audited assumption holding
  3    separation was lost in a world (lost_assumption_broke, lost_assumptions_held, lost_no_guarantee)
  4    separation held, but an assumption of the guarantee broke (held_although_assumption_broke)
  5    an aircraft diverged (its state could not be trusted), separation not lost
  2    bad input (scenario, profile, planner, arguments): one line, nothing written
  1    a run that could not complete (internal error)
  130  interrupted (Ctrl-C): the partial run is kept, marked PARTIAL
--exit-zero turns 3, 4 and 5 into 0 (the verdict is still printed and in report.json)."""


def _version() -> str:
    import harness

    return str(harness.__version__)


def _build_parser() -> argparse.ArgumentParser:
    from harness.worlds import WORLD_CHOICES, WORLDS

    p = argparse.ArgumentParser(prog="harness", description="Fly linear-model planners around JSBSim 6-DOF aircraft.")
    p.add_argument("--version", action="version", version=f"harness {_version()}")
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="run a scenario: linear twin + JSBSim, report, recording, tlog",
                       epilog=EXIT_CODES, formatter_class=argparse.RawDescriptionHelpFormatter)
    r.add_argument("scenario")
    r.add_argument("--out", default=None, help="run directory, new or empty (default: <outputs.dir>/<name>-<time>-<id>)")
    r.add_argument("--world", choices=list(WORLD_CHOICES), default="both")
    r.add_argument("--set", action="append", default=[], metavar="KEY.PATH=VALUE",
                   help="override a scenario value, e.g. --set planner.T_s=3 (value parsed as YAML)")
    r.add_argument("--mavlink", default=None, metavar="udpout:HOST:PORT", help="mirror the link to a ground station")
    r.add_argument("--mavlink-control", action="store_true",
                   help="let a ground station on the mirror change the rates the planner reads (link.watcher.control: "
                        "each change logged, the run then not reproducible from its seed)")
    r.add_argument("--realtime", action="store_true", help="pace the JSBSim world to the wall clock")
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    r.add_argument("--overwrite", action="store_true", help="clear a non-empty --out directory first")
    r.add_argument("--dry-run", action="store_true", help="validate the scenario (and everything it names) and exit")
    r.add_argument("--trust-planner", action="append", default=[], metavar="MODULE",
                   help="allow the scenario's planner.name to import MODULE:Class (a scenario file is data)")
    r.add_argument("--allow-infeasible-start", action="store_true",
                   help="fly even when the first planning problem has no feasible plan (the report says the "
                        "guarantee never began)")
    r.add_argument("--exit-zero", action="store_true",
                   help="exit 0 whatever the verdict (default: 3 lost, 4 an assumption broke, 5 diverged)")
    c = sub.add_parser("compare", help="linear vs 6-DOF separation of a run, or two runs side by side")
    c.add_argument("runs", nargs="+", metavar="RUN")
    c.add_argument("--world", choices=list(WORLDS), default=None,
                   help="with two runs: the world to compare (default jsbsim when present)")
    v = sub.add_parser("view", help="open a run's rerun recording")
    v.add_argument("run")
    from harness import airframe_calibration as calibrate
    from harness.campaigns import sweep

    sweep.add_parser(sub)
    from harness.falsify import search as falsify

    falsify.add_parser(sub)
    calibrate.add_parser(sub)
    return p


def cmd_run(args) -> int:
    from harness.outputs.run_directory import default_run_dir, execute, prepare_run_dir
    from harness.scenario.model import load
    from harness.scenario.preflight import preflight
    from harness.sim.progress import Progress
    from harness.worlds import worlds_for

    if args.trust_planner and os.getcwd() not in sys.path:
        # A module the user trusts is looked for where they are, as `python -m` would (the installed
        # `harness` script's path holds only its own directory); a spawned linear twin inherits sys.path.
        sys.path.insert(0, os.getcwd())
    sets = args.set + (["link.watcher.control=true"] if args.mavlink_control else [])
    scn = load(args.scenario, sets, tuple(args.trust_planner))
    preflight(scn, args.scenario, args.mavlink)  # nothing runs or is written before the input is known good
    if args.dry_run:
        print(f"{args.scenario}: valid ({len(scn.aircraft)} aircraft, planner {scn.planner.name})")
        return 0
    if not args.allow_infeasible_start:
        from harness.sim.start_check import check_start

        chk = check_start(scn, tuple(args.trust_planner))  # before anything is written
        if not chk.feasible:
            print(f"harness run: {args.scenario}: {chk.message} Not flown: the guarantee would never begin "
                  "(--allow-infeasible-start flies it anyway).", file=sys.stderr)
            return 2
    worlds = worlds_for(args.world)
    run_dir = prepare_run_dir(Path(args.out) if args.out else default_run_dir(scn), overwrite=args.overwrite)
    try:
        rep = execute(scn, run_dir, worlds=worlds, progress_factory=None if args.quiet else Progress,
                      mirror=args.mavlink, realtime=args.realtime)
    except KeyboardInterrupt:
        print(f"harness run: interrupted; the partial run is in {run_dir} (marked PARTIAL)", file=sys.stderr)
        return 130
    _summary(rep, run_dir)
    return 0 if args.exit_zero else verdict_status(rep)


def verdict_status(rep: dict) -> int:
    """harness run's exit status for a report (see EXIT_CODES): the worst of its worlds' verdicts."""
    verdicts = [w["verdict"] for w in rep["worlds"].values()]
    if any(v.startswith("lost") for v in verdicts):
        return EXIT_LOST
    if "diverged" in verdicts:
        return EXIT_DIVERGED
    if any(v != "held" for v in verdicts):
        return EXIT_ASSUMPTION_BROKE
    return EXIT_HELD


def _summary(rep: dict, run_dir: Path) -> None:
    L = rep["separation_L_m"]
    print(f"{rep['scenario']} (seed {rep['seed']}), L = {L:g} m")
    for name, w in rep["worlds"].items():
        ms = w["min_separation_m"]
        ms_txt = "n/a" if ms is None else f"{ms:8.1f} m ({ms - L:+.1f} vs L)"
        wp = "-".join(w["worst_pair"]) if w["worst_pair"] else "n/a"
        reached = sum(1 for a in w["arrivals"].values() if a["reached"])
        wall = rep.get("timing", {}).get("per_world", {}).get(name, {}).get("wall_time_s")
        print(f"  {name:>6}: {w['verdict']:<32} min sep {ms_txt}, inside L {w['time_inside_L_s']:.1f} s, "
              f"worst pair {wp}, arrived {reached}/{len(w['arrivals'])}, sim {w['sim_time_s']:.0f} s"
              + (f" in {wall:.1f} s wall" if wall is not None else ""))
        if w["verdict"] != "held":
            for line in w["explanation"]:
                print(f"          {line}")
        if "arrival" in w:
            b = rep.get("baseline", {}).get("worlds", {}).get(name, {}).get("arrival", {})
            fmt = lambda x: "n/a" if x is None else f"{x:.2f} s"  # noqa: E731
            print(f"          arrival spread {fmt(w['arrival'].get('spread_s'))} coordinated, "
                  f"{fmt(b.get('spread_s'))} uncoordinated baseline")
    print(f"run directory: {run_dir}")


def cmd_compare(args) -> int:
    from harness.outputs.compare import compare

    print(compare(args.runs, args.world))
    return 0


def cmd_view(args) -> int:
    from harness.outputs.view import view

    return view(args.run)


def _cmd_sweep(args: argparse.Namespace) -> int:
    from harness.campaigns.sweep import cmd_sweep  # imported for its command only: the others need none of it

    return cmd_sweep(args)


def _cmd_falsify(args: argparse.Namespace) -> int:
    from harness.falsify.search import cmd_falsify

    return cmd_falsify(args)


def _cmd_calibrate(args: argparse.Namespace) -> int:
    from harness.airframe_calibration import cmd_calibrate

    return cmd_calibrate(args)


def _interrupt(signum: int, frame: object) -> None:
    raise KeyboardInterrupt


def main(argv: list[str] | None = None) -> int:
    from harness.scenario.model import ScenarioError

    parser = _build_parser()
    if not (sys.argv[1:] if argv is None else argv):
        parser.print_help()  # `harness` alone: what it can do, not "arguments are required"
        return 2
    # SIGTERM (timeout, a scheduler, systemd) ends a run as Ctrl-C does: the interrupted line, PARTIAL kept
    signal.signal(signal.SIGTERM, _interrupt)
    args = parser.parse_args(argv)
    handler = {"run": cmd_run, "compare": cmd_compare, "view": cmd_view, "sweep": _cmd_sweep, "falsify": _cmd_falsify,
               "calibrate": _cmd_calibrate}[args.cmd]
    try:
        return handler(args)
    except ScenarioError as exc:
        print(f"harness {args.cmd}: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        # Whoever read the output went away (`harness run ... | head`): nobody is left to tell. Point stdout
        # at /dev/null so that the interpreter's last flush does not fail again, and exit as a process that
        # SIGPIPE ended would (128 + 13). A run cut short this way leaves its directory marked partial.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141
    except Exception as exc:  # noqa: BLE001 - bad input from profiles/planners becomes one line, not a traceback
        if type(exc).__name__ in ("ProfileError", "UnknownPlannerError", "ValueError", "AircraftInitError"):
            print(f"harness {args.cmd}: {' '.join(str(exc).split())}", file=sys.stderr)
            return 2
        if os.environ.get("HARNESS_DEBUG"):
            raise
        print(f"harness {args.cmd}: internal error {type(exc).__name__}: {' '.join(str(exc).split())[:300]} "
              "(HARNESS_DEBUG=1 shows the traceback)", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
