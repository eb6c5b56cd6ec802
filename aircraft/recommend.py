"""From measurements to the planner's numbers: the speed band, the force bound F and the disturbance bound F_w.

Inputs are an along-track authority scan (aircraft.envelope.scan) and a calibration flight
(aircraft.calibration.calibrate) flown at a force bound F inside a speed band. The rules:

* band: the widest contiguous speeds around cruise where the authority (the smaller of full-throttle
  acceleration and idle deceleration) is at least F / headroom and the stall margin holds at the bank
  limit (aircraft.envelope.band_for): the planner may ask F anywhere in it and the autopilot keeps
  (1 - headroom) of the authority for its corrections;
* F: the bound flown, with the largest F that band would support reported beside it;
* F_w: the chosen quantile of ||w_k||_inf over the flight's steps (1.0 = the largest), rounded up to a
  0.005 m/s^2 grid;
* the robust planner tightens its force bound by d = 3 sqrt(2) F_w (the deadbeat-gain margin, from two
  steps of the disturbance): F - d must stay > 0, and it is the force the planner has left for its own
  plans after the first step.

Units: m/s, m/s^2.
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from aircraft.envelope import band_for
from aircraft.profile import Profile

F_W_GRID_MPS2 = 0.005
FORCE_MARGIN_FACTOR = 3.0 * math.sqrt(2.0)  # d = 3 sqrt(2) F_w


def round_up(x: float, grid: float = F_W_GRID_MPS2) -> float:
    """x rounded up to the grid (a bound must not shrink by rounding); exact grid values stay."""
    return round(math.ceil(x / grid - 1e-9) * grid, 6)


def quantile_of(values: Any, quantile: float) -> float:
    """The quantile (0 < q <= 1; 1 = the largest) of values, 0 for none."""
    if not 0.0 < quantile <= 1.0:
        raise ValueError(f"quantile must be in (0, 1], got {quantile!r}")
    a = np.asarray(values, float)
    return float(np.quantile(a, quantile)) if a.size else 0.0


def margins(f_max_mps2: float, f_w_mps2: float, v_min_mps: float) -> dict[str, Any]:
    """The robust force margin d = 3 sqrt(2) F_w, what it leaves of F, and the planner's tightest turn at
    v_min with what is left (m)."""
    d = FORCE_MARGIN_FACTOR * f_w_mps2
    left = f_max_mps2 - d
    return {
        "force_margin_mps2": d,
        "force_left_mps2": left,
        "holds": bool(left > 0),
        "f_w_limit_mps2": f_max_mps2 / FORCE_MARGIN_FACTOR,
        "tightest_turn_radius_m": v_min_mps**2 / left if left > 0 else math.inf,
    }


def recommend(profile: Profile, envelope_scan: Mapping[str, Any], flight: Mapping[str, Any], *, quantile: float = 1.0,
              headroom: float = 0.9) -> dict[str, Any]:
    """The recommended v_min, v_max, F, F_w (with the quantile used) and their margins, JSON-ready."""
    if not 0.0 < headroom <= 1.0:
        raise ValueError(f"headroom must be in (0, 1], got {headroom!r}")
    f = float(flight["f_max_mps2"])
    band = band_for(envelope_scan, profile, f, headroom)
    v = np.asarray(envelope_scan["speed_mps"], float)
    auth = np.asarray(envelope_scan["authority_mps2"], float)
    supported = None
    if band is not None:
        inside = (v >= band[0] - 1e-9) & (v <= band[1] + 1e-9)
        supported = float(headroom * auth[inside].min())
    elif v.size:
        i = int(np.argmin(np.abs(v - profile.cruise_mps)))
        supported = float(headroom * auth[i])
    w = quantile_of(flight["w_inf_series_mps2"], quantile)
    f_w = round_up(w)
    v_min = band[0] if band is not None else float(flight["v_band_mps"][0])
    out = {
        "v_min_mps": band[0] if band is not None else None,
        "v_max_mps": band[1] if band is not None else None,
        "f_max_mps2": f,
        "f_max_supported_mps2": supported,
        "f_w_mps2": f_w,
        "quantile": quantile,
        "w_at_quantile_mps2": w,
        "headroom": headroom,
        "band_found": band is not None,
    }
    out.update(margins(f, f_w, v_min))
    return out
