"""Decentralized information filter (information-form Kalman filter, fused by adding contributions) for
a 2-D constant-velocity vehicle.

State x = (x, y, vx, vy) in m and m/s. The filter carries the information state y = P^-1 x and the
Fisher information Y = P^-1. Every source that reports on the vehicle (its own navigation, neighbours
that observe it) turns its report z with covariance R into a contribution i = H^T R^-1 z, I = H^T R^-1 H
and sends it; the owner fuses by adding contributions: y += sum i, Y += sum I. Adding is why it scales and
needs no central node. Reports here are full-state (H = I), independent between sources.

Pure: numpy only.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def cv_model(dt_s: float, q_mps2: float) -> tuple[np.ndarray, np.ndarray]:
    """Transition F and process noise Q of a 2-D constant-velocity model (white acceleration q_mps2 rms)."""
    F = np.eye(4)
    F[0, 2] = F[1, 3] = dt_s
    q = q_mps2**2
    q11, q12, q22 = dt_s**4 / 4 * q, dt_s**3 / 2 * q, dt_s**2 * q
    Q = np.array(
        [[q11, 0, q12, 0], [0, q11, 0, q12], [q12, 0, q22, 0], [0, q12, 0, q22]], dtype=float
    )
    return F, Q


def contribution(z: np.ndarray, R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Information contribution (i, I) of a full-state report z (4,) with covariance R (4, 4)."""
    Ri = np.linalg.inv(R)
    return Ri @ np.asarray(z, float), Ri


def report_covariance(sigma_pos_m: float, sigma_vel_mps: float) -> np.ndarray:
    """Diagonal covariance of a full-state report (per-axis standard deviations)."""
    return np.diag([sigma_pos_m**2, sigma_pos_m**2, sigma_vel_mps**2, sigma_vel_mps**2])


@dataclass
class InformationFilter:
    """Information-form Kalman filter. Starts with (almost) no information: Y0 = eps I, y0 = 0: a small
    non-zero Y0 keeps Y invertible for the first prediction while assuming nothing about the unknown
    initial statistics (the first reports then dominate)."""

    q_mps2: float
    y: np.ndarray
    Y: np.ndarray
    t_s: float | None = None

    @classmethod
    def empty(cls, q_mps2: float, eps: float = 1e-9) -> InformationFilter:
        return cls(q_mps2=q_mps2, y=np.zeros(4), Y=eps * np.eye(4))

    def predict(self, t_s: float) -> None:
        """Propagate to t_s (covariance form for the prediction, then back to information form)."""
        if self.t_s is not None and t_s > self.t_s:
            F, Q = cv_model(t_s - self.t_s, self.q_mps2)
            P = np.linalg.inv(self.Y)
            x = P @ self.y
            x = F @ x
            P = F @ P @ F.T + Q
            self.Y = np.linalg.inv(P)
            self.Y = 0.5 * (self.Y + self.Y.T)
            self.y = self.Y @ x
        self.t_s = t_s

    def fuse(self, contributions: list[tuple[np.ndarray, np.ndarray]]) -> None:
        """Add information contributions (i, I) from any number of sources."""
        for i, I in contributions:
            self.y = self.y + i
            self.Y = self.Y + I

    @property
    def x(self) -> np.ndarray:
        """State estimate x = Y^-1 y."""
        return np.linalg.solve(self.Y, self.y)

    @property
    def P(self) -> np.ndarray:
        return np.linalg.inv(self.Y)
