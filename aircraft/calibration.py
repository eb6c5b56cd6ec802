"""Measure an airframe's equivalent planner disturbance: how far JSBSim + autopilot depart from the plan.

The planner's model, per horizontal axis, ZOH over a step T: x = (r, v), x(k+1) = A x(k) + B (u(k) + w(k)),
A = [[1, T], [0, 1]], B = [T^2/2, T]. From JSBSim truth at the planner steps, the equivalent disturbance
is w_k = B^+ (x_{k+1} - A x_k) - u_k, B^+ = B^T / (B^T B), exactly as the harness's disturbance audit
computes it.

The aircraft flies the plans a planner using this profile could give it, ZOH accelerations per step
written in the track frame at the start of each step (lateral to the right, along the track), inside the
planner's envelope (force bound F, speed band v_min..v_max): 90-degree turns at F both ways at cruise and
at both ends of the speed band (the tightest turns the planner can ask), speed changes at F across the
band, reversals every step and every two steps, combined turn and speed change, and seeded random
inputs: on the force bound |u| = F in a random direction every step (what a robust planner at its limit
does), then inside the disk |u| <= F.

Two modes:
* ``replan`` (what the harness does): every step the plan restarts from the *measured* state, as the
  DMPC re-plans from telemetry; the reference over the step is r_k + v_k tau + u_k tau^2 / 2, and the
  autopilot's preview sees the next step's input as the plan would predict it.
* ``fixed``: one plan integrated from the start state is tracked for the whole schedule; the tracking
  feedback pulls the aircraft back to the plan, so w also contains the feedback's corrections.

The aircraft starts settled (aircraft.settle: a straight lead-in on its autopilot), as the harness's JSBSim
world starts it. Deterministic per seed (the schedule's randomness and the turbulence). Imports no
harness or planners code: ``harness calibrate`` and tools/calibrate_airframe.py call :func:`calibrate`.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from aircraft.autopilot import Autopilot
from aircraft.profile import Profile
from aircraft.settle import settled_aircraft
from aircraft.state import Reference

MODES = ("replan", "fixed")
QUANTILES = (50, 90, 95, 99)


@dataclass(frozen=True)
class Segment:
    """A piece of the schedule: n steps of (lateral, along) acceleration in m/s^2, track frame."""

    name: str
    n_steps: int
    a_lat: float
    a_along: float


def schedule(f_mps2: float, v_min_mps: float, v_max_mps: float, cruise_mps: float, T_s: float,
             rng: np.random.Generator, n_random: int = 60) -> list[Segment]:
    """The planner-envelope manoeuvres at force bound f_mps2 inside [v_min_mps, v_max_mps], steps of T_s."""
    f = f_mps2

    def quarter(v: float) -> int:  # steps for 90 degrees at f and speed v
        return max(1, round(v * math.pi / 2 / (f * T_s)))

    def change(dv: float) -> int:  # steps for a speed change dv at f
        return max(1, math.ceil(abs(dv) / (f * T_s)))

    segs = [Segment("straight", 2, 0.0, 0.0)]
    for label, v, dv in (("cruise", cruise_mps, 0.0), ("v_min", v_min_mps, v_min_mps - cruise_mps),
                         ("v_max", v_max_mps, v_max_mps - v_min_mps)):
        if dv:
            segs.append(Segment("speed change", change(dv), 0.0, math.copysign(f, dv)))
        segs += [Segment(f"turn at {label}", quarter(v), -f, 0.0), Segment("straight", 1, 0.0, 0.0),
                 Segment(f"turn at {label}", quarter(v), f, 0.0), Segment("straight", 1, 0.0, 0.0)]
    segs.append(Segment("speed change", change(v_max_mps - cruise_mps), 0.0, -f))
    for _ in range(3):
        segs += [Segment("reversal every 2 steps", 2, f, 0.0), Segment("reversal every 2 steps", 2, -f, 0.0)]
    for _ in range(3):
        segs += [Segment("reversal every step", 1, f, 0.0), Segment("reversal every step", 1, -f, 0.0)]
    c = f / math.sqrt(2.0)
    n_c = change(0.5 * (v_max_mps - v_min_mps) / math.sqrt(2.0))
    segs += [Segment("straight", 1, 0.0, 0.0), Segment("turn + speed change", n_c, c, c),
             Segment("turn + speed change", n_c, -c, -c)]
    for _ in range(n_random):
        ang = rng.uniform(0, 2 * math.pi)
        segs.append(Segment("random at the force bound", 1, f * math.cos(ang), f * math.sin(ang)))
    for _ in range(n_random // 2):
        r, ang = f * math.sqrt(rng.uniform()), rng.uniform(0, 2 * math.pi)
        segs.append(Segment("random inside the force bound", 1, r * math.cos(ang), r * math.sin(ang)))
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


def step_input(v: np.ndarray, seg: Segment, T: float, v_min_mps: float, v_max_mps: float,
               wind_en_mps: Sequence[float] = (0.0, 0.0)) -> np.ndarray:
    """ZOH input for one step from ground velocity v (m/s): turn by the lateral part, change speed by the
    along part, both relative to the air mass moving at wind_en_mps (east, north), whose speed the band
    bounds (as a planner that knows the steady wind bounds airspeed; with no wind it is the ground speed).

    A ZOH input normal to the velocity would also raise the speed (|v + uT| > |v|), step after step, so the
    next air velocity keeps the direction of v_a + uT but gets the speed |v_a| + a_along T, clipped to the band.
    """
    wind = np.asarray(wind_en_mps, float)
    va = v - wind
    t_hat, n_hat = _track_frame(va)
    speed = float(np.hypot(va[0], va[1]))
    va_next = va + (seg.a_lat * n_hat + seg.a_along * t_hat) * T
    target = min(max(speed + seg.a_along * T, v_min_mps), v_max_mps)
    va_next = va_next / max(float(np.hypot(va_next[0], va_next[1])), 1e-9) * target
    return (va_next - va) / T


def _stats(a: np.ndarray) -> dict[str, float]:
    a = np.abs(np.asarray(a, float))
    if a.size == 0:
        return {"max": 0.0, **{f"p{q}": 0.0 for q in QUANTILES}}
    return {"max": float(a.max()), **{f"p{q}": float(np.percentile(a, q)) for q in QUANTILES}}


def _ticks(T_s: float, autopilot_hz: float, fdm_hz: float) -> tuple[int, int]:
    """FDM ticks per autopilot period and autopilot periods per planner step; ValueError unless whole."""
    ticks_ap = fdm_hz / autopilot_hz
    ticks_T = T_s * autopilot_hz
    if abs(ticks_ap - round(ticks_ap)) > 1e-9 or abs(ticks_T - round(ticks_T)) > 1e-6 or ticks_T < 1:
        raise ValueError(f"T_s={T_s:g} and autopilot_hz={autopilot_hz:g} must divide into fdm_hz={fdm_hz:g} ticks")
    return int(round(ticks_ap)), int(round(ticks_T))


@dataclass
class _Flight:
    """The calibration flight: the aircraft on its autopilot flying one plan step after another.

    alt_m: the height held (m MSL); T_s: planner step (s); ticks_T: autopilot periods per step; ticks_ap: FDM
    ticks per autopilot period; dt_ap: the autopilot period (s); band: (v_min, v_max) m/s; wind_en: steady wind (east, north) m/s; mode:
    'replan' (each step planned from the measured state) or 'fixed' (the plan flown open loop)."""

    ac: Any
    ap: Autopilot
    alt_m: float
    T_s: float
    ticks_T: int
    ticks_ap: int
    dt_ap: float
    band: tuple[float, float]
    wind_en: tuple[float, float]
    mode: str

    def fly(self, plan_steps: Sequence[Segment]) -> tuple[list[np.ndarray], list[np.ndarray], dict[str, float], str | None]:
        """States x (4,) at each step start (and the end), inputs u (2,), the envelope flown, the divergence."""
        ac, T = self.ac, self.T_s
        v_lo, v_hi = self.band
        s = ac.state()
        xs: list[np.ndarray] = []
        us: list[np.ndarray] = []
        plan_r, plan_v = s.pos_enu_m[:2].copy(), s.vel_enu_mps[:2].copy()
        envelope = {"max_alt_dev_m": 0.0, "min_airspeed_mps": math.inf, "max_airspeed_mps": 0.0, "max_bank_deg": 0.0,
                    "max_pitch_deg": 0.0}
        diverged = None
        for k, seg in enumerate(plan_steps):
            s = ac.state()
            r, v = s.pos_enu_m[:2].copy(), s.vel_enu_mps[:2].copy()
            xs.append(np.concatenate([r, v]))
            if self.mode == "replan":
                plan_r, plan_v = r, v
            u = step_input(plan_v, seg, T, v_lo, v_hi, self.wind_en)
            # The next step's input as this step's plan predicts it (from the plan's own end velocity).
            nxt = plan_steps[k + 1] if k + 1 < len(plan_steps) else Segment("straight", 1, 0.0, 0.0)
            u_next = step_input(plan_v + u * T, nxt, T, v_lo, v_hi, self.wind_en)
            us.append(u)
            diverged = self._fly_step(plan_r, plan_v, u, u_next, envelope)
            plan_r = plan_r + plan_v * T + 0.5 * u * T * T
            plan_v = plan_v + u * T
            if diverged:
                break
        s = ac.state()
        xs.append(np.concatenate([s.pos_enu_m[:2], s.vel_enu_mps[:2]]))
        return xs, us, envelope, diverged

    def _fly_step(self, plan_r: np.ndarray, plan_v: np.ndarray, u: np.ndarray, u_next: np.ndarray,
                  envelope: dict[str, float]) -> str | None:
        """One planner step of autopilot ticks along the plan; the divergence that cut it short, if any."""
        ac, ap, alt = self.ac, self.ap, self.alt_m
        dt_ap = self.dt_ap
        n_preview = int(round(ap.preview_s / dt_ap))
        for i in range(self.ticks_T):
            st = ac.state()
            tau = i * dt_ap
            pr = plan_r + plan_v * tau + 0.5 * u * tau * tau
            pv = plan_v + u * tau
            ahead = u if i + n_preview < self.ticks_T else u_next
            ref = Reference(np.array([pr[0], pr[1], alt]), np.array([pv[0], pv[1], 0.0]), np.array([u[0], u[1], 0.0]),
                            np.array([ahead[0], ahead[1], 0.0]))
            ac.apply(ap.step(st, ref))
            ac.advance(self.ticks_ap)
            envelope["max_alt_dev_m"] = max(envelope["max_alt_dev_m"], abs(st.alt_msl_m - alt))
            envelope["min_airspeed_mps"] = min(envelope["min_airspeed_mps"], st.airspeed_mps)
            envelope["max_airspeed_mps"] = max(envelope["max_airspeed_mps"], st.airspeed_mps)
            envelope["max_bank_deg"] = max(envelope["max_bank_deg"], math.degrees(abs(st.roll_rad)))
            envelope["max_pitch_deg"] = max(envelope["max_pitch_deg"], math.degrees(abs(st.pitch_rad)))
            d = ac.divergence()
            if d:
                return f"{d} at t={ac.t_s:.1f} s ({ac.divergence_detail})"
        return None


def calibrate(
    profile: Profile,
    *,
    T_s: float = 5.0,
    f_max_mps2: float | None = None,
    v_band_mps: Sequence[float] | None = None,
    turbulence_severity: int = 0,
    turbulence_windspeed_20ft_mps: float = 0.0,
    wind_ned_mps: Sequence[float] = (0.0, 0.0, 0.0),
    seed: int = 0,
    mode: str = "replan",
    fdm_hz: float = 120.0,
    autopilot_hz: float = 40.0,
    settle_s: float = 10.0,
    n_random: int = 60,
    max_steps: int | None = None,
    segments: Sequence[Segment] | None = None,
) -> dict[str, Any]:
    """Fly the schedule and return the disturbance statistics (JSON-ready dict, SI units).

    T_s: planner step (s), a whole number of autopilot periods. f_max_mps2, v_band_mps: the planner's
    force bound and (v_min, v_max) speed band to fly (default: the profile's; airspeed when there is a
    steady wind, as the planner bounds it then). turbulence_*: MIL-SPEC Dryden severity 0..7 and 20-ft
    wind speed (m/s). wind_ned_mps: steady wind (m/s, towards), known to the autopilot and the plans as the
    harness's JSBSim world and its planner know it. seed: schedule randomness and the turbulence seed.
    mode: 'replan' or 'fixed' (module docstring). settle_s: lead-in before the first step (s).
    max_steps: cut the schedule short (quick checks). segments: fly these instead of :func:`schedule`.
    """
    if mode not in MODES:
        raise ValueError(f"mode={mode!r}: allowed: {', '.join(MODES)}")
    ticks_ap, ticks_T = _ticks(T_s, autopilot_hz, fdm_hz)
    f = float(profile.f_max_mps2 if f_max_mps2 is None else f_max_mps2)
    v_lo, v_hi = (profile.v_min_mps, profile.v_max_mps) if v_band_mps is None else map(float, v_band_mps)
    if not (f > 0 and 0 < v_lo < v_hi):
        raise ValueError(f"need f_max > 0 and 0 < v_min < v_max, got {f:g}, {v_lo:g}, {v_hi:g}")
    cruise = min(max(profile.cruise_mps, v_lo), v_hi)
    rng = np.random.default_rng(seed)
    segs = list(segments) if segments is not None else schedule(f, v_lo, v_hi, cruise, T_s, rng, n_random)
    plan_steps = [sg for sg in segs for _ in range(sg.n_steps)]
    if max_steps is not None:
        plan_steps = plan_steps[: int(max_steps)]
    ap = Autopilot(profile, 1.0 / autopilot_hz, wind_ned_mps=wind_ned_mps)
    ac = settled_aircraft(
        profile, ap, settle_s=settle_s, autopilot_ticks=ticks_ap, start_enu_m=(0.0, 0.0), heading_deg=90.0,
        speed_mps=cruise, alt_msl_m=profile.default_altitude_m, ground_alt_m=0.0, wind_ned_mps=wind_ned_mps,
        origin_lat_deg=47.0, origin_lon_deg=8.0, fdm_hz=fdm_hz, seed=seed, turbulence_severity=turbulence_severity,
        turbulence_windspeed_20ft_mps=turbulence_windspeed_20ft_mps,
    )
    fl = _Flight(ac, ap, profile.default_altitude_m, T_s, ticks_T, ticks_ap, 1.0 / autopilot_hz, (v_lo, v_hi),
                 (float(wind_ned_mps[1]), float(wind_ned_mps[0])), mode)
    xs, us, envelope, diverged = fl.fly(plan_steps)
    run = {"profile": profile.name, "T_s": T_s, "mode": mode, "f_max_mps2": f, "v_band_mps": [v_lo, v_hi],
           "turbulence_severity": int(turbulence_severity),
           "turbulence_windspeed_20ft_mps": float(turbulence_windspeed_20ft_mps),
           "wind_ned_mps": [float(x) for x in wind_ned_mps], "seed": int(seed), "settle_s": float(settle_s)}
    return _summary(run, xs, us, plan_steps, envelope, diverged, float(ac.t_s))


def _summary(run: dict[str, Any], xs: list[np.ndarray], us: list[np.ndarray], plan_steps: Sequence[Segment],
             envelope: dict[str, float], diverged: str | None, sim_time_s: float) -> dict[str, Any]:
    """The calibration's result: the run's settings, then the disturbance w per step (m/s^2) and its statistics."""
    T = float(run["T_s"])
    X = np.array(xs)
    n = len(X) - 1 if diverged is None else len(X) - 2  # a step cut short by divergence is not a step
    X, U = X[: n + 1], np.array(us)[:n].reshape(-1, 2)
    names = [sg.name for sg in plan_steps[:n]]
    W = equivalent_disturbance(X, U, T) if n > 0 else np.zeros((0, 2))
    frames = [_track_frame(x[2:]) for x in X[:-1]]
    W_along = np.array([float(w @ t) for w, (t, _) in zip(W, frames)])
    W_lat = np.array([float(w @ nrm) for w, (_, nrm) in zip(W, frames)])
    w_inf = np.abs(W).max(axis=1) if n > 0 else np.zeros(0)
    by_seg: dict[str, float] = {}
    for nm, wi in zip(names, w_inf):
        by_seg[nm] = max(by_seg.get(nm, 0.0), float(wi))
    worst = int(np.argmax(w_inf)) if n > 0 else None
    return {
        **run,
        "n_steps": int(n),
        "sim_time_s": sim_time_s,
        "w_inf": _stats(w_inf),
        "w_x": _stats(W[:, 0]),
        "w_y": _stats(W[:, 1]),
        "w_along": _stats(W_along),
        "w_lateral": _stats(W_lat),
        "w_inf_series_mps2": [float(x) for x in w_inf],
        "w_max_by_manoeuvre": by_seg,
        "worst_step": None if worst is None else {"k": worst, "manoeuvre": names[worst], "w": W[worst].tolist(),
                                                  "u": U[worst].tolist()},
        "envelope": envelope,
        "diverged": diverged,
    }
