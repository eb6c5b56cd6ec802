"""A campaign's runs that share work, grouped so that one worker does it once for all of them.

- The linear twin flies the planner's own model and never reads the JSBSim world's air or lead-in, the
  link, the outputs or the analysis settings (harness.sim.run_worlds.TWIN_FREE_PATHS). Runs that differ only in
  those keys, as a sweep over turbulence severity, wind or link faults with common seeds does, fly the
  same twin bit for bit: the group's worker flies it once.
- The JSBSim world's start (its state at t = 0 and its planner's setup) does not read the turbulence
  (harness.sim.run_worlds.START_FREE_PATHS): the runs of one seed at every severity give their planner the same
  first input, and the first step, the initialisation, is solved once (harness/sim/shared_start.py).

Runs with both worlds are grouped by what their twin reads, runs of the JSBSim world alone by what their
start reads. Each run keeps its own directory, report and record, the same as flown alone but for the
timing (harness/campaigns/worker.py, run_group). Groups are formed from the runs' overrides in the sweep
process; the worker checks each run's whole scenario against the twin's (harness.sim.run_worlds.twin_view), and the
planner's whole setup and first input against those of the step it would share, so a run that differs
flies its own.
"""
from __future__ import annotations

from collections.abc import Sequence

from harness.campaigns.spec import canonical
from harness.campaigns.worker import Task, TaskGroup
from harness.sim.run_worlds import start_free, twin_free

# Runs per group at most: a larger group saves little more (one twin and one start in MAX_GROUP runs) and
# would leave workers idle at the end of a campaign. A fixed number, so the grouping (and each record's
# twin_shared and start_shared) does not depend on the executor.
MAX_GROUP = 8


def share_key(task: Task) -> str | None:
    """What the work a run can share depends on among what varies between a campaign's runs (its seed,
    generator parameters and the overrides its linear twin reads, or with the JSBSim world alone the ones
    its start reads); None when the run flies neither world."""
    if "linear" in task.worlds:
        free = twin_free
    elif "jsbsim" in task.worlds:
        free = start_free
    else:
        return None
    kept = [o for o in task.run.overrides if not free(o.partition("=")[0])]
    return canonical([kept, task.run.generator_params])


def group_tasks(tasks: Sequence[Task]) -> list[Task | TaskGroup]:
    """The tasks as units for the executor: runs with the same share key in groups of up to MAX_GROUP (in
    the campaign's order, each group where its first run was), every other run on its own."""
    members: dict[str, list[Task]] = {}
    order: list[str | Task] = []
    for t in tasks:
        k = share_key(t)
        if k is None:
            order.append(t)
            continue
        if k not in members:
            members[k] = []
            order.append(k)
        members[k].append(t)
    units: list[Task | TaskGroup] = []
    for item in order:
        if isinstance(item, Task):
            units.append(item)
            continue
        runs = members[item]
        for i in range(0, len(runs), MAX_GROUP):
            chunk = tuple(runs[i:i + MAX_GROUP])
            units.append(chunk[0] if len(chunk) == 1 else TaskGroup(chunk))
    return units
