"""Geometry of the recording: aircraft attitude as rerun quaternions, and the aeroplane silhouette."""
from __future__ import annotations

import math

import numpy as np


def _qmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product of xyzw quaternions (broadcasting over leading axes)."""
    ax, ay, az, aw = np.moveaxis(a, -1, 0)
    bx, by, bz, bw = np.moveaxis(b, -1, 0)
    return np.stack([aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw,
                     aw * bw - ax * bx - ay * by - az * bz], axis=-1)


# ENU <- NED is a half turn about (1, 1, 0)/sqrt2; FRD <- FLU a half turn about x (xyzw).
_Q_ENU_FROM_NED = np.array([math.sqrt(0.5), math.sqrt(0.5), 0.0, 0.0])
_Q_FRD_FROM_FLU = np.array([1.0, 0.0, 0.0, 0.0])


def attitude_quaternions(att_rad: np.ndarray) -> np.ndarray:
    """Quaternions (n, 4) xyzw rotating body FLU (x forward, y left, z up) into local ENU.

    att_rad: (n, 3) roll, pitch, heading (rad; heading clockwise from north, positive roll = right
    wing down, positive pitch = nose up): the aerospace R_ned<-frd = Rz(heading) Ry(pitch) Rx(roll),
    re-expressed between ENU and FLU. Closed form: scipy's from_euler was the largest single cost of a write.
    """
    att = np.asarray(att_rad, dtype=float).reshape(-1, 3)
    h = 0.5 * att
    cr, sr = np.cos(h[:, 0]), np.sin(h[:, 0])
    cp, sp = np.cos(h[:, 1]), np.sin(h[:, 1])
    cy, sy = np.cos(h[:, 2]), np.sin(h[:, 2])
    q_ned_frd = np.column_stack([sr * cp * cy - cr * sp * sy,
                                 cr * sp * cy + sr * cp * sy,
                                 cr * cp * sy - sr * sp * cy,
                                 cr * cp * cy + sr * sp * sy])
    return _qmul(_qmul(_Q_ENU_FROM_NED, q_ned_frd), _Q_FRD_FROM_FLU)


def silhouette(span_m: float) -> list[np.ndarray]:
    """Line strips of a small aeroplane in body FLU (m): fuselage, wing, tailplane, fin."""
    s = span_m
    return [
        np.array([[0.45 * s, 0, 0], [-0.55 * s, 0, 0]]),
        np.array([[0.1 * s, 0.5 * s, 0], [0.1 * s, -0.5 * s, 0]]),
        np.array([[-0.5 * s, 0.18 * s, 0], [-0.5 * s, -0.18 * s, 0]]),
        np.array([[-0.55 * s, 0, 0], [-0.55 * s, 0, 0.15 * s]]),
        # A nose marker: makes the heading readable from above.
        np.array([[0.45 * s, 0, 0], [0.3 * s, 0.06 * s, 0], [0.3 * s, -0.06 * s, 0], [0.45 * s, 0, 0]]),
    ]
