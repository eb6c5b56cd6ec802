"""Random crossings for the long-route benchmark: scenario YAML files of 5-20 aircraft on routes of
20-200 km whose routes cross in a central area, seeded.

    python tools/gen_crossings.py --aircraft 5 --seed 1 --out crossing.yaml
    python tools/gen_crossings.py --aircraft 5-20 --count 10 --seed 1 --out-dir crossings/
    python tools/gen_crossings.py --star --aircraft 5 --length-km 30-50 --seed 3 --out long5.yaml

Geometry (local ENU, m): each route is a straight line through a crossing point drawn uniformly in a disc
of ``--area-km`` radius about the origin, on a uniformly drawn bearing (``--star``: bearings evenly
spaced, with up to 10 degrees of jitter), of a length drawn uniformly in ``--length-km``; the crossing
point lies 30-70 % of the way along it. ``--waypoints k`` bends each route at k intermediate points by
up to ``--turn-deg`` (the route stays a crossing of the area). Starts are at least 3 L apart (inf-norm,
redrawn otherwise), headings along the first leg, speeds the profile's cruise unless ``--speed``.

``--spread-s S`` (star only): the aircraft reach their crossing points within S seconds of each other at
their start speeds (a real conflict the planner must resolve); otherwise the crossing times follow
from the random lengths. The duration is the longest route at the profile's minimum speed plus 20 %.

Every number comes from one numpy Generator seeded by ``--seed``: the same arguments give the same file.
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from aircraft.profile import load_profile  # noqa: E402


def _range(text: str, kind=float) -> tuple:
    lo, _, hi = str(text).partition("-")
    lo = kind(lo)
    return lo, kind(hi) if hi else lo


def _unit(bearing_rad: float) -> np.ndarray:
    """ENU unit vector of a bearing clockwise from north."""
    return np.array([math.sin(bearing_rad), math.cos(bearing_rad)])


def crossing(rng: np.random.Generator, n: int, length_km: tuple[float, float], area_km: float, star: bool,
             spread_s: float | None, speed_mps: float, waypoints: int, turn_deg: float, L_m: float,
             max_tries: int = 1000) -> list[dict]:
    """Routes (start, heading, waypoints) of ``n`` aircraft; raises RuntimeError when the starts cannot
    be kept 3 L apart in ``max_tries`` draws."""
    for _ in range(max_tries):
        out = []
        base = rng.uniform(0.0, 2 * math.pi)
        for i in range(n):
            if star:
                brg = base + 2 * math.pi * i / n + math.radians(rng.uniform(-10.0, 10.0))
            else:
                brg = rng.uniform(0.0, 2 * math.pi)
            r, phi = area_km * 1000.0 * math.sqrt(rng.uniform()), rng.uniform(0.0, 2 * math.pi)
            c = r * np.array([math.cos(phi), math.sin(phi)])
            length = rng.uniform(*length_km) * 1000.0
            frac = rng.uniform(0.3, 0.7)
            if star and spread_s is not None:
                mean_before = 0.5 * np.mean(length_km) * 1000.0
                before = mean_before + speed_mps * rng.uniform(-spread_s / 2, spread_s / 2)
                frac = float(np.clip(before / length, 0.3, 0.7))
                length = before / frac
            d = _unit(brg)
            start, goal = c - frac * length * d, c + (1 - frac) * length * d
            pts = [start]
            for k in range(1, waypoints + 1):
                # bend: a lateral offset at k / (waypoints + 1) of the way, no sharper than turn_deg
                s = k / (waypoints + 1)
                seg = length / (waypoints + 1)
                off = seg * math.tan(math.radians(rng.uniform(-turn_deg, turn_deg))) / 2
                pts.append(start + s * length * d + off * np.array([-d[1], d[0]]))
            pts.append(goal)
            first = pts[1] - pts[0]
            heading = math.degrees(math.atan2(first[0], first[1])) % 360.0
            out.append({"start": pts[0], "heading_deg": heading, "route": pts[1:]})
        starts = np.array([a["start"] for a in out])
        gaps = [np.max(np.abs(starts[i] - starts[j])) for i in range(n) for j in range(i + 1, n)]
        if not gaps or min(gaps) >= 3 * L_m:
            return out
    raise RuntimeError(f"could not place {n} starts 3 L apart in {max_tries} draws; widen --area-km")


def scenario(name: str, seed: int, routes: list[dict], profile: str, speed_mps: float, v_min_mps: float,
             T_s: float, horizon: int, L_m: float, G_m: float, disturbance: str) -> dict:
    """The scenario document (plain data, ready for yaml.safe_dump)."""
    longest = max(float(np.sum(np.linalg.norm(np.diff(np.vstack([r["start"], *r["route"]]), axis=0), axis=1)))
                  for r in routes)
    duration = math.ceil(1.2 * longest / v_min_mps / 10.0) * 10.0
    r2 = lambda v: round(float(v), 1)  # noqa: E731 (decimetres are plenty in a scenario file)

    def heading(r) -> float:
        # along the first leg as written (rounded), so that the aircraft starts on its route's lane
        a, b = np.array([r2(v) for v in r["start"]]), np.array([r2(v) for v in r["route"][0]])
        return round(math.degrees(math.atan2(b[0] - a[0], b[1] - a[1])) % 360.0, 6)

    return {
        "name": name,
        "description": f"Random crossing (tools/gen_crossings.py, seed {seed}): {len(routes)} aircraft on routes "
                       f"of {min(_len(r) for r in routes) / 1000:.0f}-{max(_len(r) for r in routes) / 1000:.0f} km "
                       "crossing a central area, goals far beyond the planner's horizon.",
        "seed": int(seed),
        "origin": {"lat_deg": 38.0, "lon_deg": -98.0, "alt_m": 0.0},
        "aircraft": [{"id": f"a{i + 1}", "profile": profile, "start": {"x_m": r2(r["start"][0]), "y_m": r2(r["start"][1])},
                      "heading_deg": heading(r), "speed_mps": speed_mps, "altitude_m": 1000.0,
                      "route": [{"x_m": r2(p[0]), "y_m": r2(p[1])} for p in r["route"]]}
                     for i, r in enumerate(routes)],
        "planner": {"name": "dmpc", "T_s": T_s, "horizon": horizon, "separation_L_m": L_m,
                    "goal_tolerance_m": G_m},
        "simulation": {"duration_s": duration, "linear_disturbance": {"mode": disturbance, "fraction": 1.0}},
        "link": {"enabled": True},
    }


def _len(r: dict) -> float:
    return float(np.sum(np.linalg.norm(np.diff(np.vstack([r["start"], *r["route"]]), axis=0), axis=1)))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--aircraft", default="5", help="count, or a range lo-hi drawn per file (5-20)")
    ap.add_argument("--length-km", default="20-200", help="route length range (km)")
    ap.add_argument("--area-km", type=float, default=5.0, help="radius of the crossing area (km)")
    ap.add_argument("--star", action="store_true", help="bearings evenly spaced (an n-way crossing)")
    ap.add_argument("--spread-s", type=float, default=None, help="star: crossing times within this many s")
    ap.add_argument("--waypoints", type=int, default=0, help="intermediate waypoints per route")
    ap.add_argument("--turn-deg", type=float, default=15.0, help="largest bend at a waypoint (deg)")
    ap.add_argument("--profile", default="c172p")
    ap.add_argument("--speed", type=float, default=None, help="start speed (m/s); default the profile's cruise")
    ap.add_argument("--T", type=float, default=5.0, help="planner step (s)")
    ap.add_argument("--horizon", type=int, default=30)
    ap.add_argument("--L", type=float, default=500.0, help="separation (m)")
    ap.add_argument("--G", type=float, default=300.0, help="goal tolerance (m)")
    ap.add_argument("--disturbance", default="random", choices=("random", "worst_case", "none"))
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--count", type=int, default=1, help="files to write (seeds seed, seed+1, ...)")
    ap.add_argument("--out", default=None, help="output file (one scenario)")
    ap.add_argument("--out-dir", default=None, help="output directory (crossing-<seed>.yaml per file)")
    ap.add_argument("--name", default=None, help="scenario name (default crossing-<seed>)")
    a = ap.parse_args(argv)
    if (a.out is None) == (a.out_dir is None) or (a.out is not None and a.count != 1):
        ap.error("give --out for one file or --out-dir for --count files")
    prof = load_profile(a.profile)
    speed = float(a.speed if a.speed is not None else prof.cruise_mps)
    n_lo, n_hi = _range(a.aircraft, int)
    length = _range(a.length_km)
    for k in range(a.count):
        seed = a.seed + k
        rng = np.random.default_rng(seed)
        n = int(rng.integers(n_lo, n_hi + 1))
        routes = crossing(rng, n, length, a.area_km, a.star, a.spread_s, speed, a.waypoints, a.turn_deg, a.L)
        name = a.name or f"crossing-{seed}"
        doc = scenario(name, seed, routes, a.profile, speed, prof.v_min_mps or prof.stall_mps, a.T, a.horizon,
                       a.L, a.G, a.disturbance)
        path = Path(a.out) if a.out else Path(a.out_dir) / f"{name}.yaml"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(yaml.safe_dump(doc, sort_keys=False))
        lens = [_len(r) / 1000 for r in routes]
        print(f"{path}: {n} aircraft, routes {min(lens):.0f}-{max(lens):.0f} km, duration {doc['simulation']['duration_s']:.0f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
