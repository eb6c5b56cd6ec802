#!/usr/bin/env python
"""Measure an airframe's equivalent planner disturbance w_k (see aircraft/calibration.py).

    python tools/calibrate_airframe.py c172p [--turbulence 3] [--windspeed 7.7] [--T 5] [--mode replan]
                                            [--seed 0] [--out calib_c172p.json]
    python tools/calibrate_airframe.py c172p --envelope     # along-track capability behind f_max

Prints max and percentiles of |w| per axis (m/s^2), writes the full result as JSON. Use the figures to
choose the profile's f_w_mps2 and record them in its f_w_rationale.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a source tree without install

from aircraft.calibration import MODES, along_track_capability, calibrate, summary_lines  # noqa: E402
from aircraft.profile import ProfileError, load_profile  # noqa: E402


def run(profile: str, turbulence: int = 0, windspeed: float = 0.0, T: float = 5.0, mode: str = "replan",
        seed: int = 0, out: str | None = None, wind_north: float = 0.0, wind_east: float = 0.0) -> dict:
    prof = load_profile(profile)
    t0 = time.perf_counter()
    res = calibrate(prof, T_s=T, turbulence_severity=turbulence, turbulence_windspeed_20ft_mps=windspeed,
                    wind_ned_mps=(wind_north, wind_east, 0.0), seed=seed, mode=mode)
    res["wall_s"] = time.perf_counter() - t0
    for line in summary_lines(res):
        print(line)
    print(f"  wall time {res['wall_s']:.1f} s")
    if out:
        Path(out).write_text(json.dumps(res, indent=2) + "\n")
        print(f"  wrote {out}")
    return res


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("profile", help="profile name (aircraft/profiles/<name>.yaml) or path")
    ap.add_argument("--turbulence", type=int, default=0, help="MIL-SPEC severity 0..7")
    ap.add_argument("--windspeed", type=float, default=0.0, help="20-ft wind for the MIL-SPEC model (m/s)")
    ap.add_argument("--wind-north", type=float, default=0.0, help="steady wind towards north (m/s)")
    ap.add_argument("--wind-east", type=float, default=0.0, help="steady wind towards east (m/s)")
    ap.add_argument("--T", type=float, default=5.0, help="planner step (s)")
    ap.add_argument("--mode", choices=MODES, default="replan")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--envelope", action="store_true",
                    help="measure the along-track acceleration capability (full throttle / idle) instead")
    ap.add_argument("--out", default=None, help="JSON file (default calib_<profile>_T<T>_sev<S>.json)")
    a = ap.parse_args(argv)
    if a.envelope:
        prof = load_profile(a.profile)
        cap = along_track_capability(prof)
        print(f"{prof.name} at {prof.default_altitude_m:g} m, altitude held, throttle forced (m/s^2):")
        for k, v in cap.items():
            print(f"  {k}: {v:+.2f}")
        print(f"  profile: f_along_max {prof.f_along_max_mps2:g}, f_lat_max {prof.f_lat_max_mps2:g}, f_max {prof.f_max_mps2:g}")
        Path(a.out or f"envelope_{Path(a.profile).stem}.json").write_text(json.dumps(cap, indent=2) + "\n")
        return 0
    out = a.out or f"calib_{Path(a.profile).stem}_T{a.T:g}_sev{a.turbulence}_{a.mode}.json"
    try:
        run(a.profile, a.turbulence, a.windspeed, a.T, a.mode, a.seed, out, a.wind_north, a.wind_east)
    except (ProfileError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
