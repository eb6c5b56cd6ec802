"""``harness calibrate PROFILE``: measure what an airframe with its autopilot can promise the planner.

    harness calibrate c172p [--turbulence S --windspeed W] [--wind-north N --wind-east E] [--T 5] [--seed 0]
                            [--quantile 1.0] [--headroom 0.9] [--f-max F] [--out FILE | --no-write]

1. Scans the along-track authority across speeds (aircraft.envelope): full throttle and idle, height held.
2. Takes the force bound F (the profile's, or --f-max) and the speed band where the authority leaves the
   autopilot its headroom (aircraft.recommend).
3. Flies the planner's own envelope in that band at F (turns, speed changes, reversals, random plans at
   the force bound; aircraft.calibration), re-planning from the measured state every step as the DMPC
   does, and measures w_k per step exactly as the disturbance audit does.
4. Recommends v_min, v_max, F and F_w (the quantile of ||w||_inf used is printed) and shows the robust
   force margin 3 sqrt(2) F_w against F.
5. Writes the result into ``<profile>.calibration.yaml`` in the current directory, or ``--out FILE`` (one
   entry per set of conditions, so calibrations in several turbulence severities sit side by side), never
   into the profile's own directory (a tracked file, or an installed package's), and prints how to use it.

Deterministic per seed: the file holds no wall-clock time. Exit codes: 0 done, 2 bad input.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

import yaml

from aircraft.profile import CALIBRATION_SUFFIX, PROFILE_DIR


def add_parser(sub) -> argparse.ArgumentParser:
    """Add the ``calibrate`` sub-command to the harness CLI's sub-parsers."""
    c = sub.add_parser("calibrate", help="measure an airframe's disturbance bound and envelope for the planner")
    _arguments(c)
    return c


def _arguments(c: argparse.ArgumentParser) -> None:
    c.add_argument("profile", help="profile name (aircraft/profiles/<name>.yaml) or path to a profile YAML")
    c.add_argument("--turbulence", type=int, default=0, metavar="S", help="MIL-SPEC Dryden severity 0..7 (default 0)")
    c.add_argument("--windspeed", type=float, default=0.0, metavar="W", help="20-ft wind of the MIL-SPEC model (m/s)")
    c.add_argument("--wind-north", type=float, default=0.0, metavar="N", help="steady wind towards north (m/s)")
    c.add_argument("--wind-east", type=float, default=0.0, metavar="E", help="steady wind towards east (m/s)")
    c.add_argument("--T", type=float, default=5.0, help="planner step (s; default 5)")
    c.add_argument("--seed", type=int, default=0, help="schedule and turbulence seed (default 0)")
    c.add_argument("--f-max", type=float, default=None, metavar="F", help="force bound to fly (default: the profile's)")
    c.add_argument("--v-band", type=float, nargs=2, default=None, metavar=("V_MIN", "V_MAX"),
                   help="speed band to fly (m/s; default: the recommended one, else the profile's)")
    c.add_argument("--quantile", type=float, default=1.0,
                   help="quantile of ||w||_inf that sets F_w, in (0, 1] (default 1 = the largest step)")
    c.add_argument("--headroom", type=float, default=0.9,
                   help="share of the along-track authority F may use, in (0, 1] (default 0.9)")
    c.add_argument("--mode", choices=("replan", "fixed"), default="replan",
                   help="replan from the measured state each step (the DMPC's way, default) or track one plan")
    c.add_argument("--random-steps", type=int, default=60, help="steps of random plans at the force bound (default 60)")
    c.add_argument("--max-steps", type=int, default=None, help="fly only the first N steps (a quick check)")
    c.add_argument("--out", default=None,
                   help=f"calibration file (default: <profile>{CALIBRATION_SUFFIX} in the current directory)")
    c.add_argument("--no-write", action="store_true", help="print only")


def default_path(profile_source: str) -> Path:
    """<profile file without .yaml>.calibration.yaml in the current directory."""
    return Path(Path(profile_source).stem + CALIBRATION_SUFFIX)


def condition_key(a: argparse.Namespace) -> str:
    """One entry per set of conditions: planner step, turbulence, wind, force bound, seed, mode."""
    f = "profile" if a.f_max is None else f"{a.f_max:g}"
    band = "" if a.v_band is None else f"_v{a.v_band[0]:g}-{a.v_band[1]:g}"
    return (f"T{a.T:g}_sev{a.turbulence}_ws{a.windspeed:g}_wind{a.wind_north:g}_{a.wind_east:g}_F{f}{band}"
            f"_seed{a.seed}_{a.mode}")


def command_line(a: argparse.Namespace) -> str:
    parts = ["harness calibrate", a.profile]
    for flag, val, default in (("--turbulence", a.turbulence, 0), ("--windspeed", a.windspeed, 0.0),
                               ("--wind-north", a.wind_north, 0.0), ("--wind-east", a.wind_east, 0.0),
                               ("--T", a.T, 5.0), ("--seed", a.seed, 0), ("--f-max", a.f_max, None),
                               ("--v-band", None if a.v_band is None else f"{a.v_band[0]:g} {a.v_band[1]:g}", None),
                               ("--quantile", a.quantile, 1.0), ("--headroom", a.headroom, 0.9),
                               ("--mode", a.mode, "replan"), ("--random-steps", a.random_steps, 60),
                               ("--max-steps", a.max_steps, None)):
        if val != default:
            parts.append(f"{flag} {val:g}" if isinstance(val, float) else f"{flag} {val}")
    return " ".join(parts)


def _clean(x: Any) -> Any:
    """JSON/YAML-ready plain values, floats rounded to 6 significant digits (stable, readable files)."""
    if isinstance(x, dict):
        return {str(k): _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    if isinstance(x, bool) or x is None or isinstance(x, (int, str)):
        return x
    try:
        v = float(x)
    except (TypeError, ValueError):
        return str(x)
    return float(f"{v:.6g}") if v == v and abs(v) != float("inf") else str(v)


def run_calibration(a: argparse.Namespace) -> dict[str, Any]:
    """Scan, fly and recommend; returns the calibration entry (plain data)."""
    from aircraft.autopilot import Autopilot
    from aircraft.calibration import calibrate
    from aircraft.envelope import band_for, scan
    from aircraft.profile import load_profile
    from aircraft.recommend import recommend

    prof = load_profile(a.profile)
    f = prof.f_max_mps2 if a.f_max is None else float(a.f_max)
    if not f > 0:
        raise ValueError(f"--f-max must be > 0, got {f:g}")
    if not 0 <= a.turbulence <= 7:
        raise ValueError(f"--turbulence must be 0..7, got {a.turbulence}")
    env = scan(prof)
    band = band_for(env, prof, f, a.headroom)
    if a.v_band is not None:
        flown_band = tuple(a.v_band)
    else:
        flown_band = band if band is not None else (prof.v_min_mps, prof.v_max_mps)
    flight = calibrate(prof, T_s=a.T, f_max_mps2=f, v_band_mps=flown_band, turbulence_severity=a.turbulence,
                       turbulence_windspeed_20ft_mps=a.windspeed, wind_ned_mps=(a.wind_north, a.wind_east, 0.0),
                       seed=a.seed, mode=a.mode, n_random=a.random_steps, max_steps=a.max_steps)
    rec = recommend(prof, env, flight, quantile=a.quantile, headroom=a.headroom)
    gains = Autopilot(prof, 1.0 / 40.0).gains
    flight = {k: v for k, v in flight.items() if k != "w_inf_series_mps2"}
    return _clean({
        "command": command_line(a),
        "profile": {"name": prof.name, "v_min_mps": prof.v_min_mps, "v_max_mps": prof.v_max_mps,
                    "f_max_mps2": prof.f_max_mps2, "f_w_mps2": prof.f_w_mps2},
        "autopilot_gains": dict(sorted(gains.items())),
        "along_track_authority": env,
        "flight": flight,
        "recommended": rec,
    })


def summary_lines(entry: dict[str, Any]) -> list[str]:
    """What the command prints: the conditions, w per axis and manoeuvre, the recommendation, the margins."""
    fl, rec, pr = entry["flight"], entry["recommended"], entry["profile"]
    w = fl["wind_ned_mps"]
    lines = [
        f"{pr['name']}: T = {fl['T_s']:g} s, {fl['mode']}, turbulence severity {fl['turbulence_severity']} "
        f"(20-ft wind {fl['turbulence_windspeed_20ft_mps']:g} m/s), steady wind N/E {w[0]:g}/{w[1]:g} m/s, "
        f"seed {fl['seed']}: {fl['n_steps']} steps, {fl['sim_time_s']:.0f} s flown at F = {fl['f_max_mps2']:g} m/s^2 "
        f"in {fl['v_band_mps'][0]:g}..{fl['v_band_mps'][1]:g} m/s",
    ]
    for key, label in (("w_inf", "||w||_inf"), ("w_along", "|w| along"), ("w_lateral", "|w| lateral")):
        st = fl[key]
        lines.append(f"  {label:10s} m/s^2: max {st['max']:.3f}  p50 {st['p50']:.3f}  p90 {st['p90']:.3f}  "
                     f"p95 {st['p95']:.3f}  p99 {st['p99']:.3f}")
    lines.append("  max ||w||_inf by manoeuvre: " + ", ".join(f"{k} {v:.3f}" for k, v in fl["w_max_by_manoeuvre"].items()))
    e = fl["envelope"]
    lines.append(f"  flight envelope: height error max {e['max_alt_dev_m']:.1f} m, airspeed {e['min_airspeed_mps']:.1f}.."
                 f"{e['max_airspeed_mps']:.1f} m/s, bank max {e['max_bank_deg']:.1f} deg, pitch max {e['max_pitch_deg']:.1f} deg"
                 + (f"; DIVERGED: {fl['diverged']}" if fl["diverged"] else ""))
    sup = rec["f_max_supported_mps2"]
    sup_text = "unknown: no speed trimmed" if sup is None else f"{sup:.3g}"
    if rec["band_found"]:
        band = (f"v_min {rec['v_min_mps']:g} m/s, v_max {rec['v_max_mps']:g} m/s, F {rec['f_max_mps2']:g} m/s^2 "
                f"(the band supports up to {sup_text})")
    else:
        band = (f"no speed band for F {rec['f_max_mps2']:g} m/s^2: cruise has less than F / headroom of along-track "
                f"authority (flown in the profile's band instead; the largest F cruise supports: {sup_text})")
    lines.append(f"  recommended (band: along-track authority with {rec['headroom']:g} headroom): {band}, "
                 f"F_w {rec['f_w_mps2']:g} m/s^2 = quantile {rec['quantile']:g} "
                 f"of ||w||_inf ({rec['w_at_quantile_mps2']:.4f}) rounded up")
    verdict = ("holds" if rec["holds"] else "DOES NOT HOLD: no robust plan exists with this F_w; the disturbance's "
               "share of w is larger than this airframe's force bound can absorb")
    lines.append(f"  margins: 3 sqrt2 F_w = {rec['force_margin_mps2']:.3f} m/s^2 against F = {rec['f_max_mps2']:g} "
                 f"(F_w must stay below {rec['f_w_limit_mps2']:.3f}): {rec['force_left_mps2']:.3f} m/s^2 left for "
                 f"planning, {verdict}"
                 + (f"; tightest planner turn at v_min {rec['tightest_turn_radius_m']:.0f} m" if rec["holds"] else ""))
    lines.append(f"  profile now: v {pr['v_min_mps']:g}..{pr['v_max_mps']:g} m/s, F {pr['f_max_mps2']:g}, "
                 f"F_w {pr['f_w_mps2']:g} m/s^2")
    band = fl["v_band_mps"]
    if (band[0], band[1]) != (pr["v_min_mps"], pr["v_max_mps"]):
        lines.append(f"  (flown in {band[0]:g}..{band[1]:g} m/s, not the profile's band: to compare with its F_w, "
                     f"pass --v-band {pr['v_min_mps']:g} {pr['v_max_mps']:g})")
    return lines


def _adopt_line(profile_source: str, name: str) -> str:
    values = "the values you adopt (v_min_mps, v_max_mps, f_max_mps2, f_w_mps2) with their rationale"
    if Path(profile_source).resolve().parent == PROFILE_DIR.resolve():  # a packaged profile: never edited in place
        return (f"        to adopt it: copy {profile_source} to my_{name}.yaml, set {values}, and name it in a "
                f"scenario: profile: ./my_{name}.yaml")
    return f"        to adopt it: set {values} in {profile_source}"


def next_steps(entry: dict[str, Any], path: Path, profile_source: str) -> list[str]:
    """What to do with the result, as the command prints it after writing it."""
    rec, name = entry["recommended"], entry["profile"]["name"]
    first = (f"  next: to fly with F_w = {rec['f_w_mps2']:g} in one run: harness run SCENARIO --set "
             f"planner.disturbance_bound_mps2={rec['f_w_mps2']:g}" if rec["holds"] else
             f"  next: no robust plan exists with F_w = {rec['f_w_mps2']:g} for this airframe in these conditions")
    return [
        first,
        _adopt_line(profile_source, name),
        f"        (the measurement behind each figure is in {path}, with the command that made it)",
    ]


def write_entry(path: Path, key: str, entry: dict[str, Any]) -> None:
    """Merge one calibration entry into the file (other conditions' entries stay), atomically."""
    from harness.outputs.report import atomic_write

    data: dict[str, Any] = {}
    if path.is_file():
        loaded = yaml.safe_load(path.read_text()) or {}
        if isinstance(loaded, dict):
            data = loaded
    found = data.get("calibrations")
    cal: dict[str, Any] = dict(found) if isinstance(found, dict) else {}
    cal[key] = entry
    data = {"calibrations": dict(sorted(cal.items()))}
    header = ("# Written by `harness calibrate` (one entry per set of conditions; the command line of each is in\n"
              "# its `command`). Copy the recommended values you adopt into your profile with their rationale.\n")
    atomic_write(path, header + yaml.safe_dump(data, sort_keys=False, width=110))


def cmd_calibrate(args: argparse.Namespace) -> int:
    """The ``harness calibrate`` handler: 0 done, 2 bad input (errors raise for the CLI to print)."""
    from aircraft.profile import load_profile

    if not 0.0 < args.quantile <= 1.0:
        raise ValueError(f"--quantile must be in (0, 1], got {args.quantile:g}")
    if not 0.0 < args.headroom <= 1.0:
        raise ValueError(f"--headroom must be in (0, 1], got {args.headroom:g}")
    prof = load_profile(args.profile)  # a bad profile fails before any flying
    t0 = time.perf_counter()
    entry = run_calibration(args)
    for line in summary_lines(entry):
        print(line)
    print(f"  ({time.perf_counter() - t0:.1f} s wall)")
    if not args.no_write:
        path = Path(args.out) if args.out else default_path(prof.source)
        write_entry(path, condition_key(args), entry)
        print(f"  wrote {path} [{condition_key(args)}]")
        for line in next_steps(entry, path, prof.source):
            print(line)
    return 0


def main(argv: list[str] | None = None) -> int:
    """Stand-alone entry (tools/calibrate_airframe.py): the same command without the harness CLI around it."""
    p = argparse.ArgumentParser(prog="calibrate_airframe", description=__doc__.splitlines()[0])
    _arguments(p)
    args = p.parse_args(argv)
    try:
        return cmd_calibrate(args)
    except (ValueError, OSError) as exc:  # ProfileError and AircraftInitError are ValueError / RuntimeError
        print(f"calibrate: {' '.join(str(exc).split())}", file=sys.stderr)
        return 2
    except RuntimeError as exc:
        print(f"calibrate: {' '.join(str(exc).split())}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
