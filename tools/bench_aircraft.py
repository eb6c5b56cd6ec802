#!/usr/bin/env python
"""Benchmark: bare JSBSim stepping of N aircraft, and the same with the autopilot in the loop.

    python tools/bench_aircraft.py [--n 5] [--sim 300] [--profile c172p] [--fdm-hz 120] [--ap-hz 40] [--out FILE]

Prints simulated seconds per wall second (x real time) for the fleet and writes them as JSON.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from aircraft.autopilot import Autopilot  # noqa: E402
from aircraft.jsbsim_aircraft import JSBSimAircraft  # noqa: E402
from aircraft.profile import load_profile  # noqa: E402
from aircraft.state import Reference  # noqa: E402


def fleet(prof, n, fdm_hz):
    return [JSBSimAircraft(prof, origin_lat_deg=47.0, origin_lon_deg=8.0, ground_alt_m=0.0,
                           start_enu_m=(2000.0 * i, 0.0), alt_msl_m=prof.default_altitude_m, heading_deg=72.0 * i,
                           speed_mps=prof.cruise_mps, fdm_hz=fdm_hz, seed=i) for i in range(n)]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=5)
    ap.add_argument("--sim", type=float, default=300.0, help="simulated seconds")
    ap.add_argument("--profile", default="c172p")
    ap.add_argument("--fdm-hz", type=int, default=120)
    ap.add_argument("--ap-hz", type=int, default=40)
    ap.add_argument("--out", default="bench_aircraft.json")
    a = ap.parse_args(argv)
    prof = load_profile(a.profile)
    ticks = int(a.sim * a.fdm_hz)
    per = a.fdm_hz // a.ap_hz

    acs = fleet(prof, a.n, a.fdm_hz)
    t0 = time.perf_counter()
    for ac in acs:
        ac.advance(ticks)
    bare = time.perf_counter() - t0

    acs = fleet(prof, a.n, a.fdm_hz)
    aps = [Autopilot(prof, 1.0 / a.ap_hz) for _ in acs]
    # A constant-velocity reference per aircraft (the reference's cost is the caller's, kept minimal).
    s0 = [ac.state() for ac in acs]
    t0 = time.perf_counter()
    for k in range(ticks // per):
        t = k * per / a.fdm_hz
        for ac, pilot, s_init in zip(acs, aps, s0):
            s = ac.state()
            v = s_init.vel_enu_mps
            ref = Reference(np.array((s_init.pos_enu_m[0] + v[0] * t, s_init.pos_enu_m[1] + v[1] * t,
                                      prof.default_altitude_m)), np.array((v[0], v[1], 0.0)), np.zeros(3))
            ac.apply(pilot.step(s, ref))
            ac.advance(per)
            if ac.divergence():
                raise SystemExit(f"diverged: {ac.divergence_detail}")
    with_ap = time.perf_counter() - t0
    res = {
        "profile": prof.name, "n_aircraft": a.n, "sim_s": a.sim, "fdm_hz": a.fdm_hz, "autopilot_hz": a.ap_hz,
        "bare_wall_s": bare, "bare_x_realtime": a.sim / bare,
        "with_autopilot_wall_s": with_ap, "with_autopilot_x_realtime": a.sim / with_ap,
        "overhead_ratio": with_ap / bare,
    }
    print(f"{a.n} x {prof.name}, {a.sim:g} s simulated at {a.fdm_hz} Hz: bare JSBSim {bare:.2f} s wall "
          f"({a.sim / bare:.0f}x real time); with autopilot at {a.ap_hz} Hz (state + step + apply + divergence) "
          f"{with_ap:.2f} s ({a.sim / with_ap:.0f}x real time, {with_ap / bare:.2f}x bare)")
    Path(a.out).write_text(json.dumps(res, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
