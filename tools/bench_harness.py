"""Harness speed: simulated seconds per wall second, against bare JSBSim stepping of the same fleet.

The figures, for the same fleet and simulated time:
  bare     JSBSim stepping of the scenario's aircraft alone (the limit: nothing else runs); also with the
           aircraft stepped one autopilot period at a time in turn, as the loop must
  loop     the JSBSim world of the run loop with a closed-form planner (tests.user_planners:GoStraight):
           autopilot, link, truth logging, but no MILP
  planner link  the same loop with the link carrying only what the planner reads: GLOBAL_POSITION_INT and
           HEARTBEAT at the scenario's rates, plans and coordination values; the ATTITUDE, VFR_HUD,
           LOCAL_POSITION_NED and SYS_STATUS streams off (link.rates.*_hz=0). The ground builds its picture
           from GLOBAL_POSITION_INT only, so without impairments the flight is the same bit for bit
  no link  the same loop with link.enabled=false: what the MAVLink link (pymavlink encoding and decoding
           the telemetry at the scenario's rates, plan chunks, the tlog) adds to it
  quarter autopilot  the loop (with and without the link) with the autopilot at a quarter of its rate: the
           Python wake-ups that would be left if the autopilot ran inside JSBSim, every telemetry message
           still encoded and decoded. The flight differs: the figure is a floor, not a result
  full     `harness run SCENARIO` end to end in a subprocess (both worlds, DMPC, link, recording, report);
           also with the closed-form planner (no solver), the floor of the end-to-end ratio

    python tools/bench_harness.py scenarios/cross5.yaml --out bench_harness.json [--sim-s 200]

Prints the figures and writes them as JSON. Timings are wall-clock of this machine; run on an idle machine.
Bare stepping and each loop run --repeat times, alternating, and the fastest run of each is kept (a one-shot
figure moves by 25 % between identical runs here, and a slow bare run alone would make the loop look cheap).
The end-to-end run is timed as a user's second run is: with Python's bytecode cache written (a first,
untimed run writes it even where PYTHONDONTWRITEBYTECODE is set, which would make every process compile
the 17,000-line MAVLink dialect again).
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

# The telemetry streams nothing in the harness reads (a ground station's displays do): the "planner link" row.
DISPLAY_ONLY_STREAMS = tuple(f"link.rates.{name}_hz=0" for name in
                             ("attitude", "vfr_hud", "local_position_ned", "sys_status"))


def bare(scn, profiles, sim_s: float, in_turn: int = 0) -> float:
    """Wall seconds of stepping the scenario's aircraft for sim_s simulated seconds, each for the whole
    time in turn, or with in_turn > 0 all of them that many ticks at a time in turn (as a loop with a
    per-aircraft autopilot must: switching between the FDMs costs on its own)."""
    from aircraft.jsbsim_aircraft import JSBSimAircraft
    from harness.sim.run_worlds import derive_seeds, initial_speed

    seeds = derive_seeds(scn.seed, len(scn.aircraft))
    sim = scn.simulation
    acs = [JSBSimAircraft(profiles[a.id], origin_lat_deg=scn.origin.lat_deg, origin_lon_deg=scn.origin.lon_deg,
                          ground_alt_m=scn.origin.alt_m, start_enu_m=(a.start.x_m, a.start.y_m), alt_msl_m=a.altitude_m,
                          heading_deg=a.heading_deg, speed_mps=initial_speed(a, profiles[a.id]), fdm_hz=sim.fdm_hz,
                          seed=seeds.turbulence[i], wind_ned_mps=(sim.wind.north_mps, sim.wind.east_mps, sim.wind.down_mps),
                          turbulence_severity=sim.turbulence.severity,
                          turbulence_windspeed_20ft_mps=sim.turbulence.windspeed_20ft_mps)
           for i, a in enumerate(scn.aircraft)]
    n = int(round(sim_s * sim.fdm_hz))
    t0 = time.perf_counter()
    if in_turn > 0:
        for _ in range(n // in_turn):
            for ac in acs:
                ac.advance(in_turn)
    else:
        for ac in acs:
            ac.advance(n)
    return time.perf_counter() - t0


def loop(scenario: str, sim_s: float, extra: list[str]) -> dict:
    """The JSBSim world of the run loop with the closed-form GoStraight planner (overrides ``extra``):
    sim_s (simulated, s), wall_s, x_real_time."""
    from harness.scenario import model as sc
    from harness.sim.run_worlds import run_scenario

    # the scenario's planner options are its own planner's (cross5 sets DMPC's): none for GoStraight
    scn = sc.load(scenario, ["planner.name=tests.user_planners:GoStraight", "planner.options={}",
                             f"simulation.duration_s={sim_s}", *extra],
                  ("tests.user_planners",))
    t0 = time.perf_counter()
    r = run_scenario(scn, worlds=("jsbsim",))
    wall = time.perf_counter() - t0
    w = r.worlds["jsbsim"]
    sim = w.info["sim_time_s"]
    # a diverged aircraft leaves the loop early and would make it look cheap: the figure says so
    return {"sim_s": sim, "wall_s": wall, "x_real_time": sim / wall, "diverged": sorted(w.diverged)}


def _full(scenario: str, extra: list[str]) -> dict | None:
    """``harness run SCENARIO`` (plus ``extra``) in a subprocess, timed on its second run (the first writes
    the bytecode cache): sim_s_jsbsim, wall_s, x_real_time and report.json's timing; None if it failed."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    cmd = [sys.executable, "-m", "harness.cli", "run", "--exit-zero", str(Path(scenario).resolve()), "--quiet", "--overwrite",
           *extra, "--out"]
    with tempfile.TemporaryDirectory() as d:
        for _ in range(2):
            t0 = time.perf_counter()
            p = subprocess.run(cmd + [d], capture_output=True, text=True, cwd=ROOT, env=env)
            wall = time.perf_counter() - t0
            if p.returncode != 0:
                print(p.stderr[-2000:], file=sys.stderr)
                return None
        rep = json.loads((Path(d) / "report.json").read_text())
    sim = rep["worlds"]["jsbsim"]["sim_time_s"]
    return {"sim_s_jsbsim": sim, "wall_s": wall, "x_real_time": sim / wall, "timing": rep.get("timing")}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenario")
    ap.add_argument("--out", default="bench_harness.json")
    ap.add_argument("--sim-s", type=float, default=None, help="simulated seconds for bare/loop (default: scenario duration)")
    ap.add_argument("--skip-full", action="store_true")
    ap.add_argument("--repeat", type=int, default=3,
                    help="runs of the bare stepping and of each loop; the fastest is kept (default 3)")
    args = ap.parse_args()

    from harness.scenario import model as sc
    from harness.sim.run_worlds import load_profiles

    scn = sc.load(args.scenario)
    sim_s = args.sim_s or scn.simulation.duration_s
    profiles = load_profiles(scn)
    res: dict = {"scenario": args.scenario, "aircraft": len(scn.aircraft), "machine": platform.processor() or platform.machine(),
                 "cpus": os.cpu_count(), "python": platform.python_version()}

    # the modules the loop imports lazily (the 17,000-line MAVLink dialect among them), imported untimed:
    # the figures are the loop's, not a first import's
    import harness.link  # noqa: F401
    import harness.worlds.jsbsim_world  # noqa: F401

    ap_ticks = int(round(scn.simulation.fdm_hz / scn.simulation.autopilot_hz))
    # The autopilot at a quarter of its rate: the Python wake-ups (autopilot, state reads, the link's ticks)
    # that would be left if the autopilot ran inside JSBSim, every telemetry message still encoded and decoded.
    # The flight differs; the figure is the floor such a compiled autopilot could reach, not a result.
    quarter = [f"simulation.autopilot_hz={scn.simulation.fdm_hz / (4 * ap_ticks):g}"]
    variants = (("loop", [], "run loop without solver (autopilot + link + truth)"),
                ("loop_planner_link", list(DISPLAY_ONLY_STREAMS),
                 "the same loop, the link carrying only what the planner reads"),
                ("loop_no_link", ["link.enabled=false"], "the same loop without the MAVLink link"),
                ("loop_quarter_autopilot", quarter,
                 "the same loop (with the link), the autopilot at a quarter of its rate (the wake-ups a compiled "
                 "autopilot would leave)"),
                ("loop_quarter_autopilot_no_link", [*quarter, "link.enabled=false"],
                 "the same, without the link"))
    # bare stepping and the variants alternate, so the machine's drift within the benchmark touches each alike
    bares: list[float] = []
    in_turn: list[float] = []
    runs: dict[str, list[dict]] = {key: [] for key, _, _ in variants}
    for _ in range(max(args.repeat, 1)):
        bares.append(bare(scn, profiles, sim_s))
        in_turn.append(bare(scn, profiles, sim_s, ap_ticks))
        for key, extra, _ in variants:
            runs[key].append(loop(args.scenario, sim_s, extra))
    t_bare = min(bares)
    res["bare"] = {"sim_s": sim_s, "wall_s": t_bare, "x_real_time": sim_s / t_bare}
    print(f"bare JSBSim, {len(scn.aircraft)} aircraft: {sim_s:.0f} sim s in {t_bare:.2f} s = {sim_s / t_bare:.0f}x real time")
    res["bare_in_turn"] = {"ticks": ap_ticks, "wall_s": min(in_turn), "vs_bare": min(in_turn) / t_bare}
    print(f"the same stepping, the aircraft {ap_ticks} ticks (one autopilot period) at a time in turn: "
          f"{min(in_turn):.2f} s, {min(in_turn) / t_bare:.2f}x")
    for key, _, label in variants:
        res[key] = f = min(runs[key], key=lambda r: r["wall_s"])
        f["vs_bare"] = (f["wall_s"] / f["sim_s"]) / (t_bare / sim_s)
        print(f"{label}: {f['sim_s']:.0f} sim s in {f['wall_s']:.2f} s = {f['x_real_time']:.0f}x real time, "
              f"{f['vs_bare']:.2f}x the cost of bare stepping" + (f" (diverged: {', '.join(f['diverged'])})"
                                                                   if f["diverged"] else ""))
    # What the link costs on its own, in units of bare stepping: with it the loop cannot go below 1 + this,
    # however cheap everything else becomes.
    res["link_vs_bare"] = res["loop"]["vs_bare"] - res["loop_no_link"]["vs_bare"]
    res["planner_link_vs_bare"] = res["loop_planner_link"]["vs_bare"] - res["loop_no_link"]["vs_bare"]
    print(f"the link alone: {res['link_vs_bare']:.2f}x bare stepping at the scenario's rates, "
          f"{res['planner_link_vs_bare']:.2f}x carrying only what the planner reads")

    if not args.skip_full:
        # The end to end run as shipped, and the same run with the closed-form planner: what start-up, the
        # loop and the outputs cost with no solver at all (the floor of the end-to-end ratio).
        no_solver = ["--trust-planner", "tests.user_planners", "--set", "planner.name=tests.user_planners:GoStraight",
                     "--set", "planner.options={}"]
        for key, extra, label in (("full", [], "harness run end to end (both worlds, DMPC, link, recording, report)"),
                                  ("full_no_solver", no_solver,
                                   "the same with the closed-form planner (no solver: start-up, loop and outputs)")):
            out = _full(args.scenario, extra)
            if out is None:
                return 1
            res[key] = out
            out["vs_bare"] = (out["wall_s"] / out["sim_s_jsbsim"]) / (t_bare / sim_s)
            ph = (out.get("timing") or {}).get("phases_s", {})
            print(f"{label}: {out['sim_s_jsbsim']:.0f} sim s in {out['wall_s']:.1f} s wall = "
                  f"{out['x_real_time']:.1f}x real time, {out['vs_bare']:.1f}x bare stepping; phases (s): "
                  + ", ".join(f"{k} {v:.2f}" for k, v in ph.items())
                  + f", start-up and exit {out['wall_s'] - out['timing']['wall_time_s']:.2f}")
    Path(args.out).write_text(json.dumps(res, indent=1))
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
