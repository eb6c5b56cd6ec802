"""When a route sub-problem's MILP runs again after it found nothing better (options.milp_backoff).

A vehicle held behind others on its route (a crossing it must let pass first) keeps the same best plan for
minutes: its candidate is the last plan one step on, the bounds leave a few steps of possible gain that the
ordering will not grant, and the MILP, called every step the bounds allow a gain, proves every step that
the anchored plan stands. In disturbed flight that is nearly half of a long route's solver time (long5 in
the JSBSim world: 49 MILPs in a row for one aircraft, from 0 to 240 s, 44 of them finding nothing).

So after a MILP that improves nothing, the vehicle's next MILPs wait 1, 2, 4, ... planner steps (at most
``max_steps``) while its sub-problem keeps its *shape*: the lanes offered, the terminal of its best plan,
the orderings and the avoidance binaries in the model. Any change of shape, or an improvement, lets the
MILP run at the next step the bounds call for it. Only MILPs wait: the plan flown is then the anchored plan,
which passed every check, as on the anchored exit, so the guarantee is untouched; what is given up is an
improvement found a few steps later. The waits count planner steps, so the same run solves the same way
on any machine.
"""
from __future__ import annotations

from collections.abc import Hashable


class MilpBackoff:
    """Per vehicle: the first planner step its MILP may run again, the wait that led there, the shape.

    max_steps: the longest wait (planner steps); 0 = never wait."""

    def __init__(self, max_steps: int) -> None:
        self.max_steps = int(max_steps)
        self._due: dict[str, tuple[int, int, Hashable]] = {}  # vehicle -> (first step, wait, shape)

    def resting(self, vehicle: str, step: int, shape: Hashable) -> bool:
        """True if the vehicle's MILP waits at this step (the same shape as when it last found nothing)."""
        d = self._due.get(vehicle)
        return d is not None and d[2] == shape and step < d[0]

    def ran(self, vehicle: str, step: int, shape: Hashable, improved: bool) -> None:
        """Record a MILP run at ``step``: an improvement clears the wait; none doubles it (from 1), unless
        the shape changed since the last run."""
        if improved or self.max_steps <= 0:
            self._due.pop(vehicle, None)
            return
        d = self._due.get(vehicle)
        wait = 1 if (d is None or d[2] != shape) else min(2 * d[1], self.max_steps)
        self._due[vehicle] = (step + 1 + wait, wait, shape)

    def forget(self, vehicle: str) -> None:
        """The vehicle replans from scratch (a new goal) or leaves: its next MILP runs when called for."""
        self._due.pop(vehicle, None)
