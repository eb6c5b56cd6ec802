"""Adversaries: what the search may choose besides the scenario's key paths, as a vector in [0, 1]^n
turned into ordinary scenario overrides (so every evaluation is an ordinary, replayable run).

* :class:`TwinAdversary` chooses the linear twin's disturbance, per planner step and axis, inside
  [-B, B] (m/s^2): ``simulation.linear_disturbance`` in mode ``sequence`` with the world's own bound B
  (the airframes' F_w by default, whatever the planner assumes). The theorem covers every such sequence
  when B <= the planner's F_w; the vertex heuristic of mode worst_case is one of them.
* :class:`GustAdversary` chooses discrete 1-cosine gusts per aircraft in the JSBSim world
  (``simulation.turbulence.gusts``): onset (s), the direction they blow from (deg), amplitude (m/s) and
  ramp length (s), each inside the search file's envelope.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from harness.campaigns.spec import override_text
from harness.falsify.search_spec import FalsifyError, Gusts, SearchPlan, TwinDisturbance

DIGITS = 6  # the chosen values as written into the overrides (the optimizer is told the run flown)


def _ids(spec_ids: list[str] | None, scn, source: str) -> tuple[str, ...]:
    ids = scn.ordered_ids()
    if spec_ids is None:
        return ids
    bad = [v for v in spec_ids if v not in ids]
    if bad or len(set(spec_ids)) != len(spec_ids):
        raise FalsifyError(f"{source}: adversary.aircraft: {bad[0] if bad else 'a repeated id'!r} is not one of "
                           f"the scenario's aircraft once; allowed: {', '.join(ids)}")
    return tuple(spec_ids)


@dataclass(frozen=True)
class TwinAdversary:
    """n = aircraft x knots x 2 values; knot j holds over planner steps [j h, (j + 1) h)."""

    ids: tuple[str, ...]
    bound_mps2: float
    knots: int
    hold_steps: int
    steps: int
    frame: str = "nearest"

    @property
    def size(self) -> int:
        return len(self.ids) * self.knots * 2

    def fractions(self, vec: np.ndarray) -> dict[str, np.ndarray]:
        """Per aircraft the (steps, 2) fractions of the bound in [-1, 1]."""
        f = np.round(2.0 * np.clip(np.asarray(vec, float), 0.0, 1.0) - 1.0, DIGITS).reshape(len(self.ids), self.knots, 2)
        return {v: np.repeat(f[i], self.hold_steps, axis=0)[:self.steps] for i, v in enumerate(self.ids)}

    def overrides(self, vec: np.ndarray) -> list[str]:
        seq = {v: [[float(a), float(b)] for a, b in rows] for v, rows in self.fractions(vec).items()}
        return [override_text("simulation.linear_disturbance.mode", "sequence"),
                override_text("simulation.linear_disturbance.fraction", 1.0),
                override_text("simulation.linear_disturbance.bound_mps2", self.bound_mps2),
                override_text("simulation.linear_disturbance.sequence_frame", self.frame),
                override_text("simulation.linear_disturbance.sequence", seq)]

    def extreme_point(self) -> list[str]:
        return self.overrides(np.ones(self.size))

    def heuristic(self) -> np.ndarray | None:
        """The vector of mode worst_case's vertex sequence (all +1 in the frame 'nearest'), the search's
        first point; None in the frame 'enu', where no vector is that sequence."""
        return np.ones(self.size) if self.frame == "nearest" else None

    def describe(self, vec: np.ndarray, world: dict[str, Any], T_s: float) -> str:
        """The worst case in words: what the pair closest to each other was pushed with before it met."""
        pair, t = world.get("worst_pair"), world.get("t_closest_s")
        if not pair or t is None:
            return f"a disturbance sequence within +-{self.bound_mps2:g} m/s^2 per axis"
        fr = self.fractions(vec)
        k = int(math.floor(t / T_s + 1e-9))
        parts = []
        for v in pair:
            if v not in fr:
                parts.append(f"{v} undisturbed")
                continue
            rows = fr[v][max(0, k - 3):k + 1]
            at_bound = float(np.mean(np.abs(rows) >= 0.999)) if rows.size else 0.0
            mean = rows.mean(axis=0) * self.bound_mps2 if rows.size else np.zeros(2)
            axes = "towards the nearest other aircraft per axis" if self.frame == "nearest" else "east/north"
            parts.append(f"{v} pushed by ({mean[0]:+.3f}, {mean[1]:+.3f}) m/s^2 {axes} on average over the "
                         f"{len(rows)} steps before, {at_bound:.0%} of its components at the bound")
        return (f"the disturbance (within +-{self.bound_mps2:g} m/s^2 per axis) brought {pair[0]} and {pair[1]} to "
                f"{world.get('min_separation_m', float('nan')):.1f} m at {t:.1f} s: " + "; ".join(parts))


@dataclass(frozen=True)
class GustAdversary:
    """n = aircraft x per_aircraft x 4 values: onset, direction, amplitude, length, each scaled into its range."""

    ids: tuple[str, ...]
    per_aircraft: int
    onset_s: tuple[float, float]
    direction_deg: tuple[float, float]
    amplitude_mps: tuple[float, float]
    length_s: tuple[float, float]

    @property
    def size(self) -> int:
        return len(self.ids) * self.per_aircraft * 4

    def gusts(self, vec: np.ndarray) -> list[dict[str, Any]]:
        u = np.clip(np.asarray(vec, float), 0.0, 1.0).reshape(len(self.ids), self.per_aircraft, 4)

        def scale(x: float, lo_hi: tuple[float, float]) -> float:
            return round(lo_hi[0] + float(x) * (lo_hi[1] - lo_hi[0]), 3)

        out = []
        for i, v in enumerate(self.ids):
            for g in u[i]:
                out.append({"aircraft": v, "onset_s": scale(g[0], self.onset_s),
                            "from_deg": scale(g[1], self.direction_deg) % 360.0,
                            "amplitude_mps": scale(g[2], self.amplitude_mps), "length_s": scale(g[3], self.length_s)})
        return out

    def overrides(self, vec: np.ndarray) -> list[str]:
        return [override_text("simulation.turbulence.gusts", self.gusts(vec))]

    def extreme_point(self) -> list[str]:
        return self.overrides(np.ones(self.size))

    def heuristic(self) -> np.ndarray | None:
        """No known heuristic gust: the search starts where its optimizer does."""
        return None

    def describe(self, vec: np.ndarray, world: dict[str, Any], T_s: float) -> str:
        """"a 9.0 m/s gust from 240 deg reaching a3 4 s before its closest approach", for the gust whose
        peak came nearest before the closest approach of the worst pair (or the strongest)."""
        gs = self.gusts(vec)
        pair, t = world.get("worst_pair") or [], world.get("t_closest_s")
        mine = [g for g in gs if g["aircraft"] in pair] or gs
        if t is not None:
            before = [g for g in mine if g["onset_s"] + g["length_s"] <= t]
            g = max(before, key=lambda g: g["onset_s"] + g["length_s"]) if before else max(mine, key=lambda g: g["amplitude_mps"])
        else:
            g = max(mine, key=lambda g: g["amplitude_mps"])
        peak = g["onset_s"] + g["length_s"]
        when = (f"{t - peak:.0f} s before its closest approach ({t:.1f} s)" if t is not None and peak <= t
                else f"at {peak:.1f} s")
        return (f"a {g['amplitude_mps']:.1f} m/s gust from {g['from_deg']:.0f} deg reaching {g['aircraft']} {when}, "
                f"rising over {g['length_s']:.1f} s ({len(gs)} gusts in all)")


def adversary_for(plan: SearchPlan, scn) -> TwinAdversary | GustAdversary | None:
    """The adversary of a search for its base scenario (FalsifyError, one line, when it does not fit)."""
    spec = plan.search.adversary
    src = f"{plan.source}"
    if spec is None:
        return None
    ids = _ids(spec.aircraft, scn, src)
    duration, T_s = scn.simulation.duration_s, scn.planner.T_s
    if isinstance(spec, TwinDisturbance):
        bound = spec.bound_mps2
        if bound is None:
            from aircraft.profile import load_profile

            bound = min(float(load_profile(a.profile).f_w_mps2) for a in scn.aircraft if a.id in ids)
        steps = spec.steps or int(math.ceil(duration / T_s - 1e-9))
        return TwinAdversary(ids, float(bound), int(math.ceil(steps / spec.hold_steps)), spec.hold_steps, steps,
                             spec.frame)
    assert isinstance(spec, Gusts)
    onset = spec.onset_s or (0.0, duration)
    if onset[1] > duration:
        raise FalsifyError(f"{src}: adversary.onset_s: {onset[1]:g} is after the scenario's duration {duration:g} s")
    return GustAdversary(ids, spec.per_aircraft, tuple(onset), spec.direction_deg, spec.amplitude_mps, spec.length_s)
