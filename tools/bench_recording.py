"""Benchmark: cost of writing the rerun recording of a cross5-sized run.

A synthetic RunResult shaped like cross5 (5 aircraft, 400 s at 10 Hz truth rate, a planner step
every 5 s = 80 steps with 15-step plans, both worlds; the 6-DOF world with attitude and six
channels) is written with harness.outputs.recording.recorder.write_recording several times. For scale it also
times bare JSBSim stepping of five c172p for the same simulated time (120 Hz), the floor of any run.

    python tools/bench_recording.py [--repeat 5] [--out bench_recording.json] [--no-jsbsim]

Prints the figures as JSON and writes them to --out. Figures are wall-clock seconds on this machine.
"""
from __future__ import annotations

import argparse
import json
import platform
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from harness.outputs.recording.recorder import write_recording  # noqa: E402
from harness.scenario.model import parse  # noqa: E402
from harness.sim.results import Event, PlannerStep, RunResult, Track, WorldResult  # noqa: E402
from planners.contract import Plan, SolveStats, VehicleLimits  # noqa: E402


def synthetic_result(rng: np.random.Generator, n_aircraft: int = 5, duration_s: float = 400.0,
                     truth_hz: float = 10.0, T_s: float = 5.0, horizon: int = 15) -> tuple[RunResult, dict[str, VehicleLimits]]:
    """A cross-shaped encounter: aircraft start on a 4 km circle and fly through the centre (m, s)."""
    ids = [f"A{i + 1}" for i in range(n_aircraft)]
    ang = 2 * np.pi * np.arange(n_aircraft) / n_aircraft
    start = 4000.0 * np.column_stack([np.cos(ang), np.sin(ang)])
    goal = -start
    scn = parse({
        "name": "bench-cross5", "origin": {"lat_deg": 47.0, "lon_deg": 8.0},
        "aircraft": [{"id": v, "start": {"x_m": float(s[0]), "y_m": float(s[1])},
                      "goal": {"x_m": float(g[0]), "y_m": float(g[1])}, "altitude_m": 1000.0}
                     for v, s, g in zip(ids, start, goal)],
        "planner": {"T_s": T_s, "horizon": horizon},
        "simulation": {"duration_s": duration_s, "truth_hz": truth_hz},
    })
    limits = {v: VehicleLimits(v_max_mps=60.0, f_max_mps2=3.0, f_w_mps2=0.3, v_min_mps=40.0) for v in ids}
    t = np.arange(int(round(duration_s * truth_hz)) + 1) / truth_hz
    worlds = {}
    for w in ("linear", "jsbsim"):
        tracks = {}
        for i, v in enumerate(ids):
            d = (goal[i] - start[i]) / np.linalg.norm(goal[i] - start[i])
            n = np.array([-d[1], d[0]])
            weave = 150.0 * np.sin(2 * np.pi * t / 90.0 + i) + (rng.normal(0, 3, t.size) if w == "jsbsim" else 0)
            xy = start[i] + np.outer(50.0 * t, d) + np.outer(weave, n)
            vel = np.gradient(xy, t, axis=0)
            z = 1000.0 + (2.0 * np.sin(t / 7.0) if w == "jsbsim" else 0.0)
            pos = np.column_stack([xy, np.broadcast_to(z, t.shape)])
            vel3 = np.column_stack([vel, np.gradient(pos[:, 2], t)])
            active = t < 300.0 + 10 * i
            tr = Track(t_s=t, pos_m=pos, vel_mps=vel3, active=active)
            if w == "jsbsim":
                hdg = np.arctan2(vel[:, 0], vel[:, 1])
                roll = 0.3 * np.cos(2 * np.pi * t / 90.0 + i)
                tr.att_rad = np.column_stack([roll, 0.03 * np.ones_like(t), hdg])
                tr.channels = {
                    "airspeed_mps": np.hypot(vel[:, 0], vel[:, 1]) + rng.normal(0, 0.5, t.size),
                    "throttle_norm": 0.6 + 0.05 * np.sin(t / 11.0),
                    "aileron_norm": 0.2 * np.sin(t / 5.0 + i),
                    "elevator_norm": -0.05 + 0.02 * np.sin(t / 3.0),
                    "rudder_norm": 0.01 * np.sin(t / 4.0),
                    "bank_cmd_rad": roll * 1.05,
                }
            tracks[v] = tr
        steps = []
        for k in range(int(duration_s / T_s)):
            tk = k * T_s
            j = int(round(tk * truth_hz))
            plans, stats = {}, []
            for v in ids:
                tr = tracks[v]
                if not tr.active[j]:
                    continue
                p0, v0 = tr.pos_m[j, :2], tr.vel_mps[j, :2]
                tau = np.arange(horizon + 1)[:, None] * T_s
                plans[v] = Plan(vehicle=v, t0_s=tk, dt_s=T_s, positions_m=p0 + v0 * tau,
                                velocities_mps=np.tile(v0, (horizon + 1, 1)), accels_mps2=np.zeros((horizon, 2)),
                                arrival_step=horizon)
                stats.append(SolveStats(vehicle=v, step=k, time_s=float(rng.uniform(0.01, 0.2)), status="optimal"))
            steps.append(PlannerStep(k=k, t_s=tk, states={v: np.r_[tracks[v].pos_m[j, :2], tracks[v].vel_mps[j, :2]] for v in plans},
                                     plans=plans, stats=stats))
        events = [Event(120.0, "link_loss", "A2", "A2: 12 telemetry packets lost in 3 s")] if w == "jsbsim" else []
        worlds[w] = WorldResult(world=w, tracks=tracks, steps=steps, events=events,
                                arrivals_s={v: 300.0 + 10 * i for i, v in enumerate(ids)})
    return RunResult(scenario=scn, worlds=worlds), limits


def bare_jsbsim_s(n_aircraft: int, duration_s: float, fdm_hz: float = 120.0) -> float:
    """Wall time (s) of stepping n c172p for duration_s at fdm_hz, nothing else in the loop."""
    import jsbsim

    jsbsim.set_logger(jsbsim.DefaultLogger(jsbsim.LogLevel.ERROR))
    fdms = []
    for _ in range(n_aircraft):
        f = jsbsim.FGFDMExec(None)
        f.set_debug_level(0)
        f.load_model("c172p")
        f.set_dt(1.0 / fdm_hz)
        f["ic/h-sl-ft"] = 3300.0
        f["ic/vc-kts"] = 100.0
        f.run_ic()
        f["propulsion/set-running"] = -1
        fdms.append(f)
    n = int(round(duration_s * fdm_hz))
    t0 = time.perf_counter()
    for _ in range(n):
        for f in fdms:
            f.run()
    return time.perf_counter() - t0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--out", default="bench_recording.json")
    ap.add_argument("--no-jsbsim", action="store_true", help="skip the bare-JSBSim reference")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    result, limits = synthetic_result(rng)
    runs = []
    with tempfile.TemporaryDirectory() as d:
        for _ in range(max(1, args.repeat)):
            runs.append(write_recording(result, Path(d), limits))
    secs = [r["seconds"] for r in runs]
    samples = sum(tr.t_s.size for w in result.worlds.values() for tr in w.tracks.values())
    fig = {
        "what": "write_recording of a cross5-sized synthetic result (5 aircraft, 400 s, 10 Hz, 80 planner steps, both worlds)",
        "write_s_median": statistics.median(secs),
        "write_s_min": min(secs),
        "write_s_max": max(secs),
        "bytes": runs[-1]["bytes"],
        "truth_samples": samples,
        "repeat": len(secs),
        "python": platform.python_version(),
    }
    if not args.no_jsbsim:
        bare = bare_jsbsim_s(5, 400.0)
        fig["bare_jsbsim_5xc172p_400s_s"] = bare
        fig["recording_over_bare_jsbsim"] = fig["write_s_median"] / bare
    text = json.dumps(fig, indent=2)
    print(text)
    Path(args.out).write_text(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
