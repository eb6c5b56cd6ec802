"""Holding simulated time to the wall clock (``--realtime``), for a ground station watching live."""
from __future__ import annotations

import time


class WallClockPacer:
    """Simulated time t_s is reached no earlier than t_s - t_first seconds after the first call."""

    def __init__(self) -> None:
        self._t0_sim: float | None = None
        self._t0_wall = 0.0

    def pace(self, t_s: float) -> None:
        now = time.monotonic()
        if self._t0_sim is None:
            self._t0_sim, self._t0_wall = t_s, now
            return
        ahead = (t_s - self._t0_sim) - (now - self._t0_wall)
        if ahead > 0.0:
            time.sleep(ahead)
