"""LinearWorld: the planner's own model, the exact ZOH double integrator plus a bounded disturbance.

This is the world the DMPC theorem speaks about (the "linear twin" of a 6-DOF run). At every planner
step each active aircraft applies the first input of its plan plus a disturbance w, constant over the
step, with ||w||_inf <= fraction * F_w of that aircraft:

* 'random'     : w uniform in the box (one seeded numpy Generator, drawn in scenario order);
* 'worst_case' : a vertex of the box every step, chosen adversarially: each axis pushes towards the
                 nearest other active aircraft (away from the plan's end when alone), the direction that
                 eats the avoidance margin; the sign flips on every other step when the neighbour is level
                 on that axis, so both vertex orderings are exercised;
* 'sequence'   : w = bound * s_k, s_k the given fractions in [-1, 1] per planner step k and axis (an
                 adversary's choice), along east and north, or in the frame 'nearest' along worst_case's
                 vertex direction per axis (s_k = (1, 1) every step is the worst_case sequence); 0 past
                 the sequence's end;
* 'none'       : w = 0.

The bound is fraction * F_w, F_w the planner's assumption for that aircraft unless the world is given
a bound of its own (bound_mps2): a planner that assumes less than the air does can then be flown.

Between commands the trajectory is the exact ZOH parabola: truth samples are computed from it, and
every segment flown is kept (WorldOutput.segments) for the exact continuous-time separation. Aircraft
not in the problem (waiting to join) fly at constant velocity. Units: m, s, m/s, m/s^2, ENU.
"""
from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from harness.sim.results import Track
from harness.worlds.protocol import Measurement, WorldOutput
from planners.contract import Plan, PlannerOutput, VehicleLimits, VehicleState, held_input

DISTURBANCE_MODES = ("random", "worst_case", "none", "sequence")


def disturbance(mode: str, bound: float, v: str, x: Mapping[str, np.ndarray], active: Sequence[str],
                away_from: np.ndarray, rng: np.random.Generator, k: int) -> np.ndarray:
    """The disturbance (2,) in m/s^2 of aircraft v for one step; see the module doc."""
    if mode == "none" or bound == 0.0:
        return np.zeros(2)
    if mode == "random":
        return rng.uniform(-bound, bound, size=2)
    return bound * toward_nearest(v, x, active, away_from, k)


def toward_nearest(v: str, x: Mapping[str, np.ndarray], active: Sequence[str], away_from: np.ndarray,
                   k: int) -> np.ndarray:
    """Per axis the sign (+-1) towards the nearest other active aircraft (inf-norm; away from away_from
    when alone), alternating with k on an axis where it is level: the worst_case vertex direction."""
    others = [q for q in active if q != v]
    if others:
        d = np.array([x[q][:2] - x[v][:2] for q in others])
        near = d[int(np.argmin(np.max(np.abs(d), axis=1)))]
    else:
        near = x[v][:2] - away_from
    s = np.sign(near)
    s[s == 0] = 1.0 if k % 2 == 0 else -1.0
    return s


class LinearWorld:
    """The linear twin. x0: (x, y, vx, vy) per aircraft (m, m/s); altitudes_m: ENU z of each track (m);
    limits: the planner's envelope (its F_w scales the disturbance unless bound_mps2, m/s^2, is given);
    mode, fraction: the disturbance; sequence: aircraft id -> per planner step (x, y) fractions of the
    bound (mode 'sequence'), in sequence_frame 'enu' (east, north) or 'nearest' (per axis, + is towards
    the nearest other aircraft: all +1 is the worst_case vertex); tick_hz: the tick clock (Hz); truth_ticks: ticks between truth samples."""

    name = "linear"

    def __init__(self, x0: Mapping[str, np.ndarray], altitudes_m: Mapping[str, float],
                 limits: Mapping[str, VehicleLimits], mode: str, fraction: float, rng: np.random.Generator,
                 tick_hz: float, truth_ticks: int, bound_mps2: float | None = None,
                 sequence: Mapping[str, Sequence[Sequence[float]]] | None = None, sequence_frame: str = "enu") -> None:
        if mode not in DISTURBANCE_MODES:
            raise ValueError(f"disturbance mode {mode!r}; allowed: {', '.join(DISTURBANCE_MODES)}")
        if not (fraction >= 0 and math.isfinite(fraction)):
            raise ValueError(f"disturbance fraction must be finite and >= 0, got {fraction}")
        self.ids = tuple(x0)
        self.tick_hz = float(tick_hz)
        self._truth_ticks = int(truth_ticks)
        self._alt = dict(altitudes_m)
        self._limits = limits
        self._mode, self._fraction, self._rng = mode, float(fraction), rng
        self._bound = None if bound_mps2 is None else float(bound_mps2)
        self._sequence = {v: np.asarray(rows, float).reshape(-1, 2) for v, rows in (sequence or {}).items()}
        self._frame = sequence_frame
        # current segment per aircraft: start tick, start state, acceleration, in the problem
        self._seg0 = {v: 0 for v in self.ids}
        self._xs = {v: np.asarray(x0[v], float).copy() for v in self.ids}
        self._acc = {v: np.zeros(2) for v in self.ids}
        self._seg_active = {v: False for v in self.ids}
        self._segments: dict[str, list] = {v: [] for v in self.ids}
        self._samples: dict[str, list] = {v: [] for v in self.ids}
        self._plans: dict[str, Plan] = {}
        self._alive = set(self.ids)
        self._n = -1  # last tick sampled
        self._k = 0
        self.w_log: dict[str, list] = {v: [] for v in self.ids}

    def _state(self, v: str, n: int) -> np.ndarray:
        tau = (n - self._seg0[v]) / self.tick_hz
        x, a = self._xs[v], self._acc[v]
        return np.array([x[0] + x[2] * tau + 0.5 * a[0] * tau * tau, x[1] + x[3] * tau + 0.5 * a[1] * tau * tau,
                         x[2] + a[0] * tau, x[3] + a[1] * tau])

    def advance_to(self, n: int, active: Sequence[str]) -> None:
        act = set(active)
        m0 = (self._n // self._truth_ticks + 1) * self._truth_ticks if self._n >= 0 else 0
        for m in range(m0, n + 1, self._truth_ticks):
            for v in self.ids:
                if v in self._alive:
                    self._samples[v].append((m / self.tick_hz, self._state(v, m), v in act))
        self._n = max(self._n, n)
        self._now = n

    def diverged(self) -> dict[str, str]:
        out = {}
        for v in list(self._alive):
            if not np.all(np.isfinite(self._state(v, self._now))):
                out[v] = f"non-finite state at t={self._now / self.tick_hz:.1f}s"
                self.remove(v)
        return out

    def truth(self) -> dict[str, np.ndarray]:
        return {v: self._state(v, self._now) for v in self.ids if v in self._alive}

    def measure(self, t_s: float, active: Sequence[str]) -> Measurement:
        states = {}
        for v in active:
            x = self._state(v, self._now)
            states[v] = VehicleState(x[:2].copy(), x[2:].copy(), t_s)
        return Measurement(states=states, plans={v: p for v, p in self._plans.items() if v in active})

    def _close_segment(self, v: str) -> None:
        if self._now > self._seg0[v]:
            x, a = self._xs[v], self._acc[v]
            self._segments[v].append((self._seg0[v] / self.tick_hz, self._now / self.tick_hz, *x, *a,
                                      float(self._seg_active[v])))

    def command(self, t_s: float, out: PlannerOutput, active: Sequence[str]) -> None:
        now = {v: self._state(v, self._now) for v in self._alive}
        self._plans = {v: p for v, p in out.plans.items() if v in active}
        for v in self.ids:  # scenario order: the random stream is drawn in a fixed order
            if v not in self._alive:
                continue
            self._close_segment(v)
            acc = np.zeros(2)
            if v in active:
                plan = self._plans.get(v)
                bound = self._fraction * (self._limits[v].f_w_mps2 if self._bound is None else self._bound)
                away = plan.positions_m[-1] if plan is not None else now[v][:2]
                if self._mode == "sequence":
                    seq = self._sequence.get(v)
                    w = bound * seq[self._k] if seq is not None and self._k < len(seq) else np.zeros(2)
                    if self._frame == "nearest":
                        w = w * toward_nearest(v, now, active, away, self._k)
                else:
                    w = disturbance(self._mode, bound, v, now, active, away, self._rng, self._k)
                self.w_log[v].append(w.tolist())
                acc = held_input(plan, t_s) + w
            self._seg0[v], self._xs[v], self._acc[v] = self._now, now[v], acc
            self._seg_active[v] = v in active
        self._k += 1

    def remove(self, vid: str) -> None:
        if vid in self._alive:
            self._close_segment(vid)
            self._alive.discard(vid)

    def finish(self) -> WorldOutput:
        for v in list(self._alive):
            self._close_segment(v)
            self._seg0[v] = self._now
        tracks = {}
        for v in self.ids:
            s = self._samples[v]
            if not s:
                continue
            xs = np.array([e[1] for e in s]).reshape(-1, 4)
            z = np.full((xs.shape[0], 1), float(self._alt[v]))
            tracks[v] = Track(t_s=np.array([e[0] for e in s]), pos_m=np.hstack([xs[:, :2], z]),
                              vel_mps=np.hstack([xs[:, 2:], np.zeros_like(z)]),
                              active=np.array([e[2] for e in s], bool))
        segs = {v: np.array(rows, float).reshape(-1, 9) for v, rows in self._segments.items()}
        return WorldOutput(tracks=tracks, segments=segs,
                           info={"disturbance": self._mode, "fraction": self._fraction, "w": self.w_log,
                                 **({"bound_mps2": self._bound} if self._bound is not None else {})})
