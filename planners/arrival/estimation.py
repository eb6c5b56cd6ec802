"""The state a vehicle's agent plans from when position reports are noisy: a decentralized information
filter fusing the vehicle's own report with the reports its observers (in-neighbours, everyone, or no
one) make of it, each observer with its own sensor.

Units: m, s, m/s, m/s^2. Pure: numpy only.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from planners.arrival.agent import Agent
from planners.arrival.info_filter import InformationFilter, contribution, report_covariance


@dataclass(frozen=True)
class ReportNoise:
    """noise_m, noise_mps: std of each position (m) and velocity (m/s) report per axis; 0 = exact
    reports, no filter. process_noise_mps2: the filter's white-acceleration model (m/s^2 rms).
    observers: who reports on a vehicle besides itself: 'in_neighbours' | 'all' | 'none'."""

    noise_m: float
    noise_mps: float
    process_noise_mps2: float
    observers: str

    def estimate(self, ag: Agent, x_meas: np.ndarray, t: float, in_nb: Sequence[str], active: Sequence[str],
                 rng: np.random.Generator) -> tuple[np.ndarray, dict[str, Any]]:
        """(state (4,) the vehicle uses, diagnostics): the fused filter's estimate when report noise is
        set (reports drawn from ``rng`` around the true state x_meas), else x_meas itself."""
        if self.noise_m <= 0:
            return x_meas, {}
        R = report_covariance(self.noise_m, self.noise_mps)
        sd = np.array([self.noise_m, self.noise_m, self.noise_mps, self.noise_mps])
        if ag.filt is None:
            ag.filt = InformationFilter.empty(self.process_noise_mps2)
            ag.own_filt = InformationFilter.empty(self.process_noise_mps2)
        assert ag.own_filt is not None
        ag.filt.predict(t)
        ag.own_filt.predict(t)
        z_own = x_meas + sd * rng.standard_normal(4)
        own = contribution(z_own, R)
        if self.observers == "in_neighbours":
            observers = list(in_nb)
        elif self.observers == "all":
            observers = [v for v in active if v != ag.vid]
        else:
            observers = []
        # Each observer measures this vehicle with its own sensor and sends its contribution (i, I).
        contribs = [own] + [contribution(x_meas + sd * rng.standard_normal(4), R) for _ in observers]
        ag.filt.fuse(contribs)
        ag.own_filt.fuse([own])
        xf, xo = ag.filt.x, ag.own_filt.x
        diag = {
            "fused_err_m": float(np.linalg.norm(xf[:2] - x_meas[:2])),
            "own_err_m": float(np.linalg.norm(xo[:2] - x_meas[:2])),
            "report_err_m": float(np.linalg.norm(z_own[:2] - x_meas[:2])),
            "n_sources": len(contribs),
        }
        return xf, diag
