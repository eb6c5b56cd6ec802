"""Harness speed: simulated seconds per wall second, against bare JSBSim stepping of the same fleet.

Three figures for the same fleet and simulated time:
  bare     JSBSim stepping of the scenario's aircraft alone (the limit: nothing else runs)
  loop     the JSBSim world of the run loop with a closed-form planner (tests.user_planners:GoStraight):
           autopilot, link, truth logging, but no MILP
  no link  the same loop with link.enabled=false: what the MAVLink link (pymavlink encoding and decoding
           the telemetry at the scenario's rates, plan chunks, the tlog) adds to it
  full     `harness run SCENARIO` end to end in a subprocess (both worlds, DMPC, link, recording, report)

    python tools/bench_harness.py scenarios/cross5.yaml --out bench_harness.json [--sim-s 200]

Prints the figures and writes them as JSON. Timings are wall-clock of this machine; run on an idle machine.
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


def bare(scn, profiles, sim_s: float) -> float:
    from aircraft.jsbsim_aircraft import JSBSimAircraft
    from harness.run import derive_seeds, initial_speed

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
    for ac in acs:
        ac.advance(n)
    return time.perf_counter() - t0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenario")
    ap.add_argument("--out", default="bench_harness.json")
    ap.add_argument("--sim-s", type=float, default=None, help="simulated seconds for bare/loop (default: scenario duration)")
    ap.add_argument("--skip-full", action="store_true")
    args = ap.parse_args()

    from harness import scenario as sc
    from harness.run import load_profiles, run_scenario

    scn = sc.load(args.scenario)
    sim_s = args.sim_s or scn.simulation.duration_s
    profiles = load_profiles(scn)
    res: dict = {"scenario": args.scenario, "aircraft": len(scn.aircraft), "machine": platform.processor() or platform.machine(),
                 "cpus": os.cpu_count(), "python": platform.python_version()}

    t_bare = bare(scn, profiles, sim_s)
    res["bare"] = {"sim_s": sim_s, "wall_s": t_bare, "x_real_time": sim_s / t_bare}
    print(f"bare JSBSim, {len(scn.aircraft)} aircraft: {sim_s:.0f} sim s in {t_bare:.2f} s = {sim_s / t_bare:.0f}x real time")

    # the modules the loop imports lazily (the 17,000-line MAVLink dialect among them), imported untimed:
    # the figures are the loop's, not a first import's
    import harness.link  # noqa: F401
    import harness.worlds.jsbsim  # noqa: F401

    loop_scn = sc.load(args.scenario, ["planner.name=tests.user_planners:GoStraight", f"simulation.duration_s={sim_s}"],
                       ("tests.user_planners",))
    t0 = time.perf_counter()
    r = run_scenario(loop_scn, worlds=("jsbsim",))
    t_loop = time.perf_counter() - t0
    loop_sim = r.worlds["jsbsim"].info["sim_time_s"]
    res["loop"] = {"sim_s": loop_sim, "wall_s": t_loop, "x_real_time": loop_sim / t_loop,
                   "vs_bare": (t_loop / loop_sim) / (t_bare / sim_s)}
    print(f"run loop without solver (autopilot + link + truth): {loop_sim:.0f} sim s in {t_loop:.2f} s = "
          f"{loop_sim / t_loop:.0f}x real time, {res['loop']['vs_bare']:.2f}x the cost of bare stepping")

    nolink_scn = sc.load(args.scenario, ["planner.name=tests.user_planners:GoStraight", f"simulation.duration_s={sim_s}",
                                         "link.enabled=false"], ("tests.user_planners",))
    t0 = time.perf_counter()
    r = run_scenario(nolink_scn, worlds=("jsbsim",))
    t_nl = time.perf_counter() - t0
    nl_sim = r.worlds["jsbsim"].info["sim_time_s"]
    res["loop_no_link"] = {"sim_s": nl_sim, "wall_s": t_nl, "x_real_time": nl_sim / t_nl,
                           "vs_bare": (t_nl / nl_sim) / (t_bare / sim_s)}
    print(f"the same loop without the MAVLink link: {nl_sim:.0f} sim s in {t_nl:.2f} s = {nl_sim / t_nl:.0f}x real time, "
          f"{res['loop_no_link']['vs_bare']:.2f}x the cost of bare stepping")

    if not args.skip_full:
        env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
        cmd = [sys.executable, "-m", "harness.cli", "run", str(Path(args.scenario).resolve()), "--quiet", "--overwrite",
               "--out"]
        with tempfile.TemporaryDirectory() as d:
            for timed in (False, True):  # the first run writes the bytecode cache
                t0 = time.perf_counter()
                p = subprocess.run(cmd + [d], capture_output=True, text=True, cwd=ROOT, env=env)
                t_full = time.perf_counter() - t0
                if p.returncode != 0:
                    print(p.stderr[-2000:], file=sys.stderr)
                    return 1
            rep = json.loads((Path(d) / "report.json").read_text())
        full_sim = rep["worlds"]["jsbsim"]["sim_time_s"]
        res["full"] = {"sim_s_jsbsim": full_sim, "wall_s": t_full, "x_real_time": full_sim / t_full,
                       "timing": rep.get("timing")}
        res["full"]["vs_bare"] = (t_full / full_sim) / (t_bare / sim_s)
        ph = (rep.get("timing") or {}).get("phases_s", {})
        print(f"harness run end to end (both worlds, DMPC, link, recording, report): {full_sim:.0f} sim s "
              f"in {t_full:.1f} s wall = {full_sim / t_full:.1f}x real time, {res['full']['vs_bare']:.1f}x bare stepping; "
              f"phases (s): " + ", ".join(f"{k} {v:.2f}" for k, v in ph.items()) +
              f", start-up and exit {t_full - rep['timing']['wall_time_s']:.2f}")
    Path(args.out).write_text(json.dumps(res, indent=1))
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
