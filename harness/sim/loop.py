"""The one loop: the only place that knows the order and the rates of the planner and its world.

``run_world(world, planner, timeline)`` flies one world with one planner and returns its
:class:`harness.sim.results.WorldResult`. Both worlds (harness/worlds/) go through here, so goal changes,
membership (join, drop-out, arrival, divergence), skipped steps and events are written once.

Time is an integer tick count at ``world.tick_hz`` (the FDM rate): the planner fires on exact multiples of
its period in ticks, so no rate drifts or fires late. Per planner step, in order: the world advances to
the step's tick (sampling truth up to and including it); diverged aircraft leave; goal changes and
membership due by now apply; the world is measured; the planner steps (or the step is skipped when an
active aircraft has never been heard: the aircraft keep flying what they have); the output is commanded;
arrived aircraft leave.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Mapping, Sequence

import numpy as np

from harness.sim.results import Event, PlannerStep, WorldResult
from harness.worlds.protocol import World
from planners.contract import PlannerInput
from planners.output_check import check_output

# Tolerance (s) for "is due by now": times come from one integer tick clock, so only rounding remains.
_DUE_S = 1e-9


@dataclass(frozen=True)
class Timeline:
    """What happens when, independent of the world.

    ids: aircraft in scenario order. plan_ticks: planner period in ticks. end_tick: the last tick
    (duration). goals: initial goal (2,) per aircraft (m, ENU). goal_changes: per aircraft
    [(t_s, goal (2,))], applied at the first planner step at or after t_s. membership: per aircraft
    (join_s, drop_out_s or None).
    """

    ids: tuple[str, ...]
    plan_ticks: int
    end_tick: int
    goals: Mapping[str, np.ndarray]
    goal_changes: Mapping[str, Sequence[tuple[float, np.ndarray]]] = field(default_factory=dict)
    membership: Mapping[str, tuple[float, float | None]] = field(default_factory=dict)
    routes: Mapping[str, np.ndarray] = field(default_factory=dict)  # waypoints (n, 2) m, the last the goal
    # Paced to the wall clock (--realtime): the planner solves beside the loop, and the world goes on in
    # steps of hold_ticks (the autopilot period) meanwhile, the aircraft flying their last plans (which the
    # candidate allows), so telemetry never stalls while the ground thinks.
    realtime: bool = False
    hold_ticks: int = 1


def _solve_beside(pool, world: World, planner, inp: PlannerInput, n: int, tl: Timeline, active: Sequence[str]):
    """Under --realtime: the planner step in a worker thread (HiGHS releases the GIL while it solves) while
    the world flies on; returns the output and the tick at which it became available."""
    fut = pool.submit(planner.step, inp)
    m = n
    while not fut.done():
        m += tl.hold_ticks
        world.advance_to(m, tuple(active))
    return fut.result(), m


def _label(planner: object) -> str:
    """The planner's name for error messages: its own ``label`` when it has one (a wrapper's), else its class."""
    return str(getattr(planner, "label", type(planner).__qualname__))


def run_world(world: World, planner, tl: Timeline, progress: Callable[[float], None] | None = None) -> WorldResult:
    """Fly ``planner`` (already constructed for this world) in ``world``; see the module doc."""
    pool = None
    if tl.realtime:
        from concurrent.futures import ThreadPoolExecutor

        pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="planner")
    try:
        return _run(world, planner, tl, progress, pool)
    finally:
        if pool is not None:
            pool.shutdown()


def _run(world: World, planner, tl: Timeline, progress, pool) -> WorldResult:
    hz = world.tick_hz
    goals = {v: np.asarray(g, float).copy() for v, g in tl.goals.items()}
    pending = {v: sorted(((float(t), np.asarray(g, float)) for t, g in tl.goal_changes.get(v, ())),
                         key=lambda e: e[0]) for v in tl.ids}
    member = {v: tl.membership.get(v, (0.0, None)) for v in tl.ids}
    waiting = [v for v in tl.ids if member[v][0] > _DUE_S]  # flying, not yet in the problem
    active = [v for v in tl.ids if v not in waiting]
    gone: set[str] = set()
    steps: list[PlannerStep] = []
    events: list[Event] = []
    arrivals: dict[str, float | None] = {v: None for v in tl.ids}
    diverged: dict[str, str] = {}
    k = 0
    n = 0
    end = 0

    def leave(v: str) -> None:
        for group in (active, waiting):
            if v in group:
                group.remove(v)
        if v not in gone:
            gone.add(v)
            world.remove(v)

    while n <= tl.end_tick and (active or waiting):
        t = n / hz
        world.advance_to(n, tuple(active))
        end = n  # the last tick simulated
        for v, why in world.diverged().items():
            if v in gone:
                continue
            diverged[v] = why
            events.append(Event(t, "divergence", v, f"{v} diverged: {why}"))
            leave(v)
        if not (active or waiting):
            break
        for v in tl.ids:
            while pending[v] and pending[v][0][0] <= t + _DUE_S:
                _, g = pending[v].pop(0)
                goals[v] = g.copy()
                events.append(Event(t, "goal_change", v, f"goal of {v} moved to ({g[0]:.0f}, {g[1]:.0f}) m"))
        for v, (join_s, drop_s) in member.items():
            if v in waiting and t >= join_s - _DUE_S:
                waiting.remove(v)
                active.append(v)
                events.append(Event(t, "join", v, f"{v} joined the problem"))
            if v in active and drop_s is not None and t >= drop_s - _DUE_S:
                events.append(Event(t, "drop_out", v, f"{v} dropped out of the problem"))
                leave(v)
        if not (active or waiting):
            break
        active = [v for v in tl.ids if v in active]  # keep scenario order whatever joined when
        truth = world.truth()
        meas = world.measure(t, tuple(active))
        for v in meas.stale:
            events.append(Event(t, "stale_state", v, f"{v}: newest state older than the staleness limit"))
        for v in meas.predicted:
            events.append(Event(t, "predicted_plan", v, f"{v}: planner used an older plan's continuation"))
        missing = [v for v in active if v not in meas.states]
        if n == tl.end_tick:
            # the run ends here: no plan made now would be flown; the truth closes the audit of the last step
            steps.append(PlannerStep(k, t, {}, {}, [], {}, truth=truth, active=tuple(active), final=True))
        elif missing:
            events.append(Event(t, "step_skipped", None,
                                f"planner step {k} skipped: no state yet from {', '.join(missing)}"))
            steps.append(PlannerStep(k, t, {}, {}, [], {}, truth=truth, skipped=True,
                                     active=tuple(active), stale=tuple(meas.stale), predicted=tuple(meas.predicted)))
        else:
            inp = PlannerInput(t_s=t, step=k, states=meas.states, goals=dict(goals), plans=meas.plans,
                               active=tuple(active), messages=meas.messages, routes=tl.routes)
            t_cmd = t
            if pool is None:
                out = planner.step(inp)
            else:
                out, n_ready = _solve_beside(pool, world, planner, inp, n, tl, active)
                t_cmd, end = n_ready / hz, n_ready
                n = max(n, ((n_ready + tl.plan_ticks - 1) // tl.plan_ticks - 1) * tl.plan_ticks)
            check_output(_label(planner), inp, out)
            if k == 0 and progress is not None and hasattr(progress, "note"):
                progress.note("")
            for st in out.stats:
                if st.timed_out:
                    events.append(Event(t, "timeout", st.vehicle, f"{st.vehicle}: sub-problem stopped on its solve budget"))
                if st.fallback:
                    events.append(Event(t, "fallback", st.vehicle, f"{st.vehicle} flew its candidate ({st.status})"))
                if st.infeasible:
                    events.append(Event(t, "infeasible", st.vehicle, f"{st.vehicle}: no feasible plan ({st.status})"))
                if st.candidate_feasible is False:
                    events.append(Event(t, "candidate_infeasible", st.vehicle, f"{st.vehicle}: its candidate failed the checks"))
            for v in active:
                if v not in out.plans and v not in out.arrived:
                    events.append(Event(t, "no_plan", v, f"planner returned no plan for active {v}"))
            steps.append(PlannerStep(k, t, {v: s.as_vector() for v, s in meas.states.items()}, dict(out.plans),
                                     list(out.stats), dict(out.info), truth=truth, active=tuple(active),
                                     stale=tuple(meas.stale), predicted=tuple(meas.predicted),
                                     arrived=tuple(out.arrived)))
            world.command(t_cmd, out, tuple(v for v in active if v not in out.arrived))
            for v in out.arrived:
                if v in active:
                    arrivals[v] = t
                    events.append(Event(t, "arrival", v, f"{v} reached its goal and left the problem"))
                    leave(v)
        k += 1
        if progress is not None:
            progress(t)
        n += tl.plan_ticks
    if active or waiting:
        # the duration ran out between planner steps: fly the last part with the plans in hand
        end = tl.end_tick
        world.advance_to(end, tuple(active))
    out = world.finish()
    return WorldResult(
        world=world.name, tracks=out.tracks, steps=steps, events=sorted(events, key=lambda e: e.t_s),
        arrivals_s=arrivals, diverged=diverged, link=out.link, segments=out.segments,
        info={**out.info, "sim_time_s": end / hz, "unfinished": list(active) + list(waiting)},
    )
