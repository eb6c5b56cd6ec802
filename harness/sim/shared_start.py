"""A planner's first step shared between runs that start alike: a campaign's runs over turbulence severity.

The JSBSim world's state at t = 0 does not depend on the turbulence (it is switched on after the trim, and
nothing is flown before t = 0 without a lead-in), so the runs of one seed at every severity give their
planner the same first input. The first step is the initialisation, the costliest step of a run (cross5
designed for light turbulence needs up to 57 initialisation passes). :class:`StartMemo` keeps, per planner
setup and first input (compared whole, as bytes), the first step's output and the planner as it was after
it; a later run with the same setup and first input takes copies of both instead of solving again, and
then flies on from there. A planner is deterministic given its setup and inputs (no wall-clock limit
decides anything outside ``--realtime``), so the run is the same as if it had solved the step itself.
"""
from __future__ import annotations

import copy
import pickle
from typing import Any


class StartMemo:
    """First steps of the runs of one campaign group (harness/campaigns/worker.py run_group). ``hits``: how many
    runs took theirs from here."""

    def __init__(self) -> None:
        self._firsts: dict[bytes, tuple[Any, Any]] = {}
        self.hits = 0

    def wrap(self, planner, setup) -> SharedStartPlanner:
        """``planner`` (built from ``setup``) with its first step shared through this memo."""
        return SharedStartPlanner(planner, setup, self)

    def take(self, key: bytes) -> tuple[Any, Any] | None:
        """Copies of the first step's output and of the planner after it, for a setup and input seen before."""
        got = self._firsts.get(key)
        if got is None:
            return None
        self.hits += 1
        return copy.deepcopy(got[0]), copy.deepcopy(got[1])

    def keep(self, key: bytes, out, planner) -> None:
        """Keep copies of a first step's output and of the planner after it (one that cannot be copied is
        not kept: its runs solve their own first step)."""
        try:
            self._firsts[key] = (copy.deepcopy(out), copy.deepcopy(planner))
        except Exception:  # noqa: BLE001 - any copy failure means: do not share
            pass


class SharedStartPlanner:
    """``planner`` whose first step comes from the memo when an earlier run had the same planner class, setup
    and first input, and goes into it otherwise; every later step is the planner's own."""

    def __init__(self, planner, setup, memo: StartMemo) -> None:
        self._planner = planner
        self._setup = setup
        self._memo = memo
        self._first = True

    def step(self, inp):
        if not self._first:
            return self._planner.step(inp)
        self._first = False
        try:
            cls = type(self._planner)
            key = pickle.dumps((cls.__module__, cls.__qualname__, self._setup, inp), protocol=pickle.HIGHEST_PROTOCOL)
        except Exception:  # noqa: BLE001 - an input that cannot be compared is solved, never shared
            return self._planner.step(inp)
        got = self._memo.take(key)
        if got is not None:
            out, self._planner = got
            return out
        out = self._planner.step(inp)
        self._memo.keep(key, out, self._planner)
        return out
