"""A campaign's runs that share their linear twin, grouped so that a worker flies the twin once.

The linear twin flies the planner's own model and never reads the JSBSim world's air or lead-in, the
link, the outputs or the analysis settings (harness.run.TWIN_FREE_PATHS). Runs that differ only in
those keys, as a sweep over turbulence severity, wind or link faults with common seeds does, fly the
same twin bit for bit: a group of them is one task, and its worker flies the twin once and each run's
other worlds after it (harness/sweep_worker.py, run_group). Each run keeps its own directory, report
and record, the same as flown alone but for the timing.

Groups are formed from the runs' overrides in the sweep process; the worker checks each run's whole
scenario against the twin's (harness.run.twin_view) before it uses the twin, so a run whose scenario
the twin could tell apart flies its own.
"""
from __future__ import annotations

from typing import Sequence

from harness.campaign import canonical
from harness.run import twin_free
from harness.sweep_worker import Task, TaskGroup

# Runs per group at most: a larger group saves little more (one twin in MAX_GROUP runs) and would
# leave workers idle at the end of a campaign. A fixed number, so the grouping (and each record's
# twin_shared) does not depend on the executor.
MAX_GROUP = 8


def twin_key(task: Task) -> str | None:
    """What the run's linear twin depends on among what varies between a campaign's runs (its seed,
    generator parameters and the overrides the twin reads); None when the run flies no linear twin."""
    if "linear" not in task.worlds:
        return None
    kept = [o for o in task.run.overrides if not twin_free(o.partition("=")[0])]
    return canonical([kept, task.run.generator_params])


def group_tasks(tasks: Sequence[Task]) -> list[Task | TaskGroup]:
    """The tasks as units for the executor: runs with the same twin key in groups of up to MAX_GROUP (in
    the campaign's order, each group where its first run was), every other run on its own."""
    members: dict[str, list[Task]] = {}
    order: list[str | Task] = []
    for t in tasks:
        k = twin_key(t)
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
