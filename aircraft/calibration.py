"""Measure an airframe's equivalent planner disturbance: how far JSBSim + autopilot depart from the plan.

The planner's model (DESIGN section 4), per horizontal axis, ZOH over a step T:
x = (r, v), x(k+1) = A x(k) + B (u(k) + w(k)), A = [[1, T], [0, 1]], B = [T^2/2, T]. From JSBSim truth at
the planner steps, the equivalent disturbance is w_k = B^+ (x_{k+1} - A x_k) - u_k, B^+ = B^T / (B^T B).

The aircraft flies representative double-integrator plans: ZOH accelerations per step, written in the
track frame at the start of each step (lateral to the right, along the track), chosen as a planner using
this profile would: 90-degree turns at f_max both ways, speed changes at f_max across the speed band,
S-turns (lateral reversals every step and every two steps, the hardest case for a banking aircraft),
combined turn + speed change, and seeded random inputs in the disk |u| <= f_max inside the band.

Two modes:
* ``replan`` (what the harness does): every step the plan restarts from the *measured* state, as the
  DMPC re-plans from telemetry; the reference over the step is r_k + v_k tau + u_k tau^2 / 2.
* ``fixed``: one plan integrated from the start state is tracked open-loop for the whole schedule.
In ``replan`` mode w is the per-step departure from the double integrator; in ``fixed`` mode the
tracking feedback pulls the aircraft back to the plan, so w also contains the feedback's corrections.

This module imports no harness or planners code: ``harness calibrate`` and tools/calibrate_airframe.py
call :func:`calibrate`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from aircraft.autopilot import Autopilot
from aircraft.jsbsim_aircraft import JSBSimAircraft
from aircraft.profile import Profile
from aircraft.state import Reference

MODES = ("replan", "fixed")


@dataclass(frozen=True)
class Segment:
    """A piece of the schedule: n steps of (lateral, along) acceleration in m/s^2, track frame."""

    name: str
    n_steps: int
    a_lat: float
    a_along: float


def schedule(profile: Profile, T_s: float, rng: np.random.Generator, n_random: int = 12) -> list[Segment]:
    """The representative manoeuvres, in steps of T_s (s)."""
    f = profile.f_max_mps2
    V = profile.cruise_mps
    quarter = max(1, round(V * math.pi / 2 / (f * T_s)))  # steps for 90 degrees at f_max
    band_up = max(1, round((profile.v_max_mps - V) * 0.9 / (f * T_s)))
    band_dn = max(1, round((profile.v_max_mps - profile.v_min_mps) * 0.9 / (f * T_s)))
    segs = [
        Segment("straight", 2, 0.0, 0.0),
        Segment("turn left 90", quarter, -f, 0.0),
        Segment("straight", 2, 0.0, 0.0),
        Segment("turn right 90", quarter, f, 0.0),
        Segment("straight", 2, 0.0, 0.0),
        Segment("speed up", band_up, 0.0, f),
        Segment("slow down", band_dn, 0.0, -f),
        Segment("speed up to cruise", max(1, band_dn - band_up), 0.0, f),
        Segment("straight", 2, 0.0, 0.0),
    ]
    for i in range(3):
        segs += [Segment("S-turn (2 steps)", 2, f, 0.0), Segment("S-turn (2 steps)", 2, -f, 0.0)]
    for i in range(3):
        segs += [Segment("S-turn (1 step)", 1, f, 0.0), Segment("S-turn (1 step)", 1, -f, 0.0)]
    c = f / math.sqrt(2.0)
    segs += [
        Segment("straight", 2, 0.0, 0.0),
        Segment("turn + speed up", max(1, band_up), c, c),
        Segment("turn + slow down", max(1, band_up), -c, -c),
    ]
    for _ in range(n_random):
        r, ang = f * math.sqrt(rng.uniform()), rng.uniform(0, 2 * math.pi)
        segs.append(Segment("random", 1, r * math.cos(ang), r * math.sin(ang)))
    return segs


def _track_frame(v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    t = v / max(float(np.hypot(v[0], v[1])), 1e-6)
    return t, np.array([t[1], -t[0]])  # along, right


def equivalent_disturbance(X: np.ndarray, U: np.ndarray, T_s: float) -> np.ndarray:
    """w_k = B^+ (x_{k+1} - A x_k) - u_k per horizontal axis (m/s^2), ZOH double integrator of step T_s.

    X: (K+1, 4) states (x, y, vx, vy) at the planner steps; U: (K, 2) the plan's ZOH input on each step.
    Returns (K, 2). Exact inverse of x_{k+1} = A x_k + B (u_k + w_k) when x_{k+1} is of that form.
    """
    X = np.asarray(X, float)
    U = np.asarray(U, float)
    if X.ndim != 2 or X.shape[1] != 4 or U.shape != (X.shape[0] - 1, 2):
        raise ValueError(f"need X (K+1, 4) and U (K, 2), got {X.shape} and {U.shape}")
    T = float(T_s)
    b = np.array([T * T / 2.0, T])
    bp = b / float(b @ b)
    x0, x1 = X[:-1], X[1:]
    W = np.empty_like(U)
    for ax in (0, 1):
        W[:, ax] = bp[0] * (x1[:, ax] - x0[:, ax] - T * x0[:, 2 + ax]) + bp[1] * (x1[:, 2 + ax] - x0[:, 2 + ax]) - U[:, ax]
    return W


def _step_input(v: np.ndarray, seg: Segment, T: float, profile: Profile) -> np.ndarray:
    """ZOH input for one step: turn by the lateral part, change speed by the along part.

    A ZOH input normal to v would also raise the speed (|v + uT| > |v|), step after step, so the next
    velocity keeps the direction of v + uT but gets the speed |v| + a_along T, clipped to the band.
    """
    t_hat, n_hat = _track_frame(v)
    speed = float(np.hypot(v[0], v[1]))
    v_next = v + (seg.a_lat * n_hat + seg.a_along * t_hat) * T
    target = min(max(speed + seg.a_along * T, profile.v_min_mps), profile.v_max_mps)
    v_next = v_next / max(float(np.hypot(v_next[0], v_next[1])), 1e-9) * target
    return (v_next - v) / T


def calibrate(
    profile: Profile,
    *,
    T_s: float = 5.0,
    turbulence_severity: int = 0,
    turbulence_windspeed_20ft_mps: float = 0.0,
    wind_ned_mps: tuple[float, float, float] = (0.0, 0.0, 0.0),
    seed: int = 0,
    mode: str = "replan",
    fdm_hz: float = 120.0,
    autopilot_hz: float = 40.0,
    n_random: int = 12,
    max_steps: int | None = None,
) -> dict[str, Any]:
    """Fly the schedule and return the disturbance statistics (JSON-ready dict, SI units).

    T_s: planner step (s), a whole number of FDM ticks. turbulence_*: MIL-SPEC Dryden severity 0..7 and
    20-ft wind speed (m/s). wind_ned_mps: steady wind (m/s, towards). seed: schedule randomness and the
    turbulence seed. mode: 'replan' or 'fixed' (module docstring). max_steps: cut the schedule short
    (for quick checks).
    """
    if mode not in MODES:
        raise ValueError(f"mode={mode!r}: allowed: {', '.join(MODES)}")
    ticks_ap = fdm_hz / autopilot_hz
    ticks_T = T_s * autopilot_hz
    if abs(ticks_ap - round(ticks_ap)) > 1e-9 or abs(ticks_T - round(ticks_T)) > 1e-6:
        raise ValueError(f"T_s={T_s:g} and autopilot_hz={autopilot_hz:g} must divide into fdm_hz={fdm_hz:g} ticks")
    ticks_ap, ticks_T = int(round(ticks_ap)), int(round(ticks_T))
    rng = np.random.default_rng(seed)
    segs = schedule(profile, T_s, rng, n_random)
    if max_steps is not None:
        cut, left = [], int(max_steps)
        for sg in segs:
            if left <= 0:
                break
            cut.append(Segment(sg.name, min(sg.n_steps, left), sg.a_lat, sg.a_along))
            left -= cut[-1].n_steps
        segs = cut
    alt = profile.default_altitude_m
    ac = JSBSimAircraft(
        profile, origin_lat_deg=47.0, origin_lon_deg=8.0, ground_alt_m=0.0, start_enu_m=(0.0, 0.0),
        alt_msl_m=alt, heading_deg=90.0, speed_mps=profile.cruise_mps, fdm_hz=fdm_hz, seed=seed,
        wind_ned_mps=wind_ned_mps, turbulence_severity=turbulence_severity,
        turbulence_windspeed_20ft_mps=turbulence_windspeed_20ft_mps,
    )
    ap = Autopilot(profile, 1.0 / autopilot_hz)
    T = T_s

    s = ac.state()
    xs: list[np.ndarray] = []
    us: list[np.ndarray] = []
    names: list[str] = []
    plan_r, plan_v = s.pos_enu_m[:2].copy(), s.vel_enu_mps[:2].copy()
    max_dh = 0.0
    min_va, max_bank = math.inf, 0.0
    diverged = None
    for seg in segs:
        for _ in range(seg.n_steps):
            s = ac.state()
            r, v = s.pos_enu_m[:2].copy(), s.vel_enu_mps[:2].copy()
            xs.append(np.concatenate([r, v]))
            if mode == "replan":
                plan_r, plan_v = r, v
            u = _step_input(plan_v, seg, T, profile)
            us.append(u)
            names.append(seg.name)
            t0 = s.t_s
            for i in range(ticks_T):
                st = ac.state()
                tau = st.t_s - t0
                pr = plan_r + plan_v * tau + 0.5 * u * tau * tau
                pv = plan_v + u * tau
                ref = Reference(np.array([pr[0], pr[1], alt]), np.array([pv[0], pv[1], 0.0]), np.array([u[0], u[1], 0.0]))
                ac.apply(ap.step(st, ref))
                ac.advance(ticks_ap)
                max_dh = max(max_dh, abs(st.alt_msl_m - alt))
                min_va = min(min_va, st.airspeed_mps)
                max_bank = max(max_bank, abs(st.roll_rad))
                d = ac.divergence()
                if d:
                    diverged = f"{d} at t={ac.t_s:.1f} s ({ac.divergence_detail})"
                    break
            plan_r = plan_r + plan_v * T + 0.5 * u * T * T
            plan_v = plan_v + u * T
            if diverged:
                break
        if diverged:
            break
    s = ac.state()
    xs.append(np.concatenate([s.pos_enu_m[:2], s.vel_enu_mps[:2]]))

    X = np.array(xs)
    U = np.array(us)[: len(X) - 1]
    x0 = X[:-1]
    W = equivalent_disturbance(X, U, T)
    # Along/lateral split of w in each step's track frame (for insight; the planner's box is per axis).
    W_tf = np.array([[float(w @ _track_frame(x[2:])[0]), float(w @ _track_frame(x[2:])[1])] for w, x in zip(W, x0)])

    def stats(a: np.ndarray) -> dict[str, float]:
        a = np.abs(a)
        return {
            "max": float(a.max()), "p50": float(np.percentile(a, 50)), "p90": float(np.percentile(a, 90)),
            "p95": float(np.percentile(a, 95)), "p99": float(np.percentile(a, 99)),
        }

    worst = int(np.argmax(np.abs(W).max(axis=1)))
    by_seg: dict[str, float] = {}
    for nm, w in zip(names, np.abs(W).max(axis=1)):
        by_seg[nm] = max(by_seg.get(nm, 0.0), float(w))
    return {
        "profile": profile.name,
        "T_s": T_s,
        "mode": mode,
        "turbulence_severity": turbulence_severity,
        "turbulence_windspeed_20ft_mps": turbulence_windspeed_20ft_mps,
        "wind_ned_mps": list(wind_ned_mps),
        "seed": seed,
        "f_max_mps2": profile.f_max_mps2,
        "f_w_profile_mps2": profile.f_w_mps2,
        "n_steps": int(len(W)),
        "sim_time_s": float(ac.t_s),
        "w_x": stats(W[:, 0]),
        "w_y": stats(W[:, 1]),
        "w_axis_max_mps2": float(np.abs(W).max()),
        "w_along": stats(W_tf[:, 0]),
        "w_lateral": stats(W_tf[:, 1]),
        "w_max_by_segment": by_seg,
        "worst_step": {"k": worst, "segment": names[worst], "w": W[worst].tolist(), "u": U[worst].tolist()},
        "steps_exceeding_profile_f_w": int((np.abs(W) > profile.f_w_mps2).any(axis=1).sum()),
        "max_alt_dev_m": max_dh,
        "min_airspeed_mps": min_va,
        "max_bank_deg": math.degrees(max_bank),
        "diverged": diverged,
    }


def summary_lines(res: dict[str, Any]) -> list[str]:
    """Human-readable lines for a :func:`calibrate` result (for the CLI tools and ``harness calibrate``)."""
    w = res["wind_ned_mps"]
    lines = [
        f"{res['profile']}: T={res['T_s']:g} s, mode={res['mode']}, turbulence severity {res['turbulence_severity']} "
        f"(20 ft wind {res['turbulence_windspeed_20ft_mps']:g} m/s), wind N/E {w[0]:g}/{w[1]:g} m/s, seed {res['seed']}: "
        f"{res['n_steps']} steps, {res['sim_time_s']:.0f} s simulated",
        f"  f_max = {res['f_max_mps2']:g} m/s^2, profile f_w = {res['f_w_profile_mps2']:g} m/s^2",
    ]
    for key in ("w_x", "w_y", "w_along", "w_lateral"):
        st = res[key]
        lines.append(f"  |{key}| m/s^2: max {st['max']:.3f}  p50 {st['p50']:.3f}  p90 {st['p90']:.3f}  "
                     f"p95 {st['p95']:.3f}  p99 {st['p99']:.3f}")
    lines.append("  max |w| by manoeuvre: " + ", ".join(f"{k} {v:.3f}" for k, v in res["w_max_by_segment"].items()))
    lines.append(f"  steps exceeding profile f_w: {res['steps_exceeding_profile_f_w']}/{res['n_steps']}; "
                 f"max altitude deviation {res['max_alt_dev_m']:.1f} m; min airspeed {res['min_airspeed_mps']:.1f} m/s; "
                 f"max bank {res['max_bank_deg']:.1f} deg; diverged: {res['diverged']}")
    return lines


def along_track_capability(profile: Profile, *, fdm_hz: float = 120.0, autopilot_hz: float = 40.0,
                           window_s: tuple[float, float] = (1.0, 4.0)) -> dict[str, float]:
    """Measured along-track acceleration (m/s^2) at the default altitude, altitude and track held by the
    autopilot, throttle forced: full throttle from cruise and from v_max, idle from cruise and from v_min.

    The mean of d(airspeed)/dt over ``window_s`` (s) after the throttle step (the first second is the
    engine's spool-up/down). Also the lateral acceleration max bank gives at cruise (g tan(bank)).
    """
    from aircraft.profile import G0_MPS2
    from aircraft.state import ControlCommands

    alt = profile.default_altitude_m
    n_ap = int(round(fdm_hz / autopilot_hz))
    out: dict[str, float] = {}
    for key, speed, thr in (("full_throttle_at_cruise", profile.cruise_mps, 1.0),
                            ("full_throttle_at_v_max", profile.v_max_mps, 1.0),
                            ("idle_at_cruise", profile.cruise_mps, 0.0),
                            ("idle_at_v_min", profile.v_min_mps, 0.0)):
        ac = JSBSimAircraft(profile, origin_lat_deg=47.0, origin_lon_deg=8.0, ground_alt_m=0.0,
                            start_enu_m=(0.0, 0.0), alt_msl_m=alt, heading_deg=0.0, speed_mps=speed,
                            fdm_hz=fdm_hz, seed=0)
        ap = Autopilot(profile, 1.0 / autopilot_hz)
        v_at: dict[float, float] = {}
        while ac.t_s < window_s[1] + 1e-9:
            s = ac.state()
            for tw in window_s:
                if tw not in v_at and s.t_s >= tw - 1e-9:
                    v_at[tw] = s.airspeed_mps
            ref = Reference(np.array([0.0, s.pos_enu_m[1], alt]), np.array([0.0, s.vel_enu_mps[1], 0.0]), np.zeros(3))
            c = ap.step(s, ref)
            ac.apply(ControlCommands(c.aileron, c.elevator, c.rudder, thr))
            ac.advance(n_ap)
        out[key + "_mps2"] = (v_at[window_s[1]] - v_at[window_s[0]]) / (window_s[1] - window_s[0])
    out["lateral_at_max_bank_mps2"] = G0_MPS2 * math.tan(profile.max_bank_rad)
    return out
