"""Benchmark of the link's own cost: encode + transport + decode for a fleet, per simulated second.

``python -m harness.link.link_bench [--aircraft 5] [--duration 60] [--autopilot-hz 40] [--signing] [--loss 0.3]
[--latency 0.5] [--out FILE]`` prints the figures and writes them as JSON (default link_bench.json).
States come from an analytic straight flight, precomputed so only the link is timed.
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
import pymap3d

from aircraft.state import AircraftState
from harness.link import MavLinkNetwork
from harness.scenario.model import Link, Origin
from planners.contract import Plan


def straight_states(origin: Origin, index: int, times_s: np.ndarray, speed_mps: float = 50.0) -> list[AircraftState]:
    """AircraftStates of aircraft ``index`` flying east at ``speed_mps``, 1 km apart north, 600 m up."""
    e = -2000.0 + speed_mps * times_s
    n = np.full_like(times_s, 1000.0 * index)
    u = np.full_like(times_s, 600.0)
    lat, lon, alt = pymap3d.enu2geodetic(e, n, u, origin.lat_deg, origin.lon_deg, origin.alt_m)
    vel = np.array([speed_mps, 0.0, 0.0])
    return [
        AircraftState(float(t), float(la), float(lo), float(al), 600.0, np.array([x, y, z]), vel, 0.0, 0.02,
                      np.pi / 2, 0.0, 0.0, 0.0, speed_mps, 0.05, 0.6, 0.0, 0.0, 0.0)
        for t, la, lo, al, x, y, z in zip(times_s, lat, lon, alt, e, n, u)
    ]


def straight_plan(aid: str, index: int, t0_s: float, T_s: float = 5.0, N: int = 15, speed_mps: float = 50.0) -> Plan:
    pos = np.array([[-2000.0 + speed_mps * (t0_s + T_s * j), 1000.0 * index] for j in range(N + 1)])
    return Plan(aid, t0_s, T_s, pos, np.tile([speed_mps, 0.0], (N + 1, 1)), np.zeros((N, 2)), None)


def run(aircraft: int = 5, duration_s: float = 60.0, autopilot_hz: float = 40.0, signing: bool = False,
        loss: float = 0.0, latency_s: float = 0.0, tlog: Path | None = None, planner_T_s: float = 5.0) -> dict:
    origin = Origin(lat_deg=47.0, lon_deg=8.0, alt_m=400.0)
    cfg = Link(impairments={"loss": loss, "latency_s": latency_s},
               signing={"key_hex": "5a" * 32} if signing else {})
    ids = [f"A{i}" for i in range(aircraft)]
    n = int(round(duration_s * autopilot_hz))
    times = np.arange(n + 1) / autopilot_hz
    states = [straight_states(origin, i, times) for i in range(aircraft)]
    plan_every = int(round(planner_T_s * autopilot_hz))
    plans = {k: {a: straight_plan(a, i, float(times[k]), planner_T_s) for i, a in enumerate(ids)}
             for k in range(0, n + 1, plan_every)}
    net = MavLinkNetwork(cfg, ids, origin, np.random.default_rng(0), tlog)
    w0 = time.perf_counter()
    c0 = time.process_time()
    pc = time.perf_counter
    t_tick = t_adv = 0.0
    for k in range(n + 1):
        t = float(times[k])
        a0 = pc()
        for i, a in enumerate(ids):
            net.vehicle_tick(t, a, states[i][k])
        a1 = pc()
        net.advance(t)
        a2 = pc()
        t_tick += a1 - a0
        t_adv += a2 - a1
        for a in ids:
            net.vehicle_plan(a)
        if k in plans:
            net.ground_states(t)
            net.heard_plans()
            net.send_plans(t, plans[k])
    wall = time.perf_counter() - w0
    cpu = time.process_time() - c0
    net.close()
    st = net.stats()
    pk = st["vehicle_to_ground"]["total"]["sent"] + st["ground_to_vehicle"]["total"]["sent"]
    return {"aircraft": aircraft, "duration_s": duration_s, "autopilot_hz": autopilot_hz, "signing": signing,
            "loss": loss, "latency_s": latency_s, "tlog": tlog is not None, "wall_s": wall, "cpu_s": cpu,
            "link_cpu_ms_per_sim_s": 1000.0 * cpu / duration_s, "packets": pk,
            "cpu_us_per_packet": 1e6 * cpu / max(pk, 1), "x_real_time_link_alone_cpu": duration_s / cpu,
            "vehicle_tick_ms_per_sim_s": 1000.0 * t_tick / duration_s,
            "advance_ms_per_sim_s": 1000.0 * t_adv / duration_s}


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--aircraft", type=int, default=5)
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--autopilot-hz", type=float, default=40.0)
    ap.add_argument("--signing", action="store_true")
    ap.add_argument("--loss", type=float, default=0.0)
    ap.add_argument("--latency", type=float, default=0.0)
    ap.add_argument("--tlog", type=Path, default=None)
    ap.add_argument("--out", type=Path, default=Path("link_bench.json"))
    a = ap.parse_args(argv)
    r = run(a.aircraft, a.duration, a.autopilot_hz, a.signing, a.loss, a.latency, a.tlog)
    print(json.dumps(r, indent=1))
    a.out.write_text(json.dumps(r, indent=1) + "\n")


if __name__ == "__main__":
    main()
