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

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from harness.sim.results import Event, PlannerStep, WorldResult
from harness.worlds.protocol import World
from planners.contract import PlannerInput, PlannerOutput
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


@dataclass
class _Flight:
    """What the loop keeps between planner steps: who is in the problem, the goals, and what happened."""

    goals: dict[str, np.ndarray]
    pending: dict[str, list[tuple[float, np.ndarray]]]  # goal changes still to come, by time (s)
    member: dict[str, tuple[float, float | None]]  # (join_s, drop_out_s or None)
    waiting: list[str]  # flying, not yet in the problem
    active: list[str]
    gone: set[str] = field(default_factory=set)
    steps: list[PlannerStep] = field(default_factory=list)
    events: list[Event] = field(default_factory=list)
    arrivals: dict[str, float | None] = field(default_factory=dict)
    diverged: dict[str, str] = field(default_factory=dict)

    @classmethod
    def start(cls, tl: Timeline) -> _Flight:
        member = {v: tl.membership.get(v, (0.0, None)) for v in tl.ids}
        waiting = [v for v in tl.ids if member[v][0] > _DUE_S]
        return cls(goals={v: np.asarray(g, float).copy() for v, g in tl.goals.items()},
                   pending={v: sorted(((float(t), np.asarray(g, float)) for t, g in tl.goal_changes.get(v, ())),
                                      key=lambda e: e[0]) for v in tl.ids},
                   member=member, waiting=waiting, active=[v for v in tl.ids if v not in waiting],
                   arrivals={v: None for v in tl.ids})

    @property
    def flying(self) -> bool:
        return bool(self.active or self.waiting)

    def leave(self, world: World, v: str) -> None:
        for group in (self.active, self.waiting):
            if v in group:
                group.remove(v)
        if v not in self.gone:
            self.gone.add(v)
            world.remove(v)


def _run(world: World, planner, tl: Timeline, progress, pool) -> WorldResult:
    hz = world.tick_hz
    f = _Flight.start(tl)
    k = 0
    n = 0
    end = 0
    while n <= tl.end_tick and f.flying:
        t = n / hz
        world.advance_to(n, tuple(f.active))
        end = n  # the last tick simulated
        _leave_diverged(world, f, t)
        if f.flying:
            _apply_goal_changes(tl, f, t)
            _apply_membership(world, f, t)
        if not f.flying:
            break
        f.active = [v for v in tl.ids if v in f.active]  # keep scenario order whatever joined when
        n, end = _planner_step(world, planner, tl, f, k, n, end, pool, progress)
        k += 1
        if progress is not None:
            progress(t)
        n += tl.plan_ticks
    if f.flying:
        # the duration ran out between planner steps: fly the last part with the plans in hand
        end = tl.end_tick
        world.advance_to(end, tuple(f.active))
    out = world.finish()
    return WorldResult(
        world=world.name, tracks=out.tracks, steps=f.steps, events=sorted(f.events, key=lambda e: e.t_s),
        arrivals_s=f.arrivals, diverged=f.diverged, link=out.link, segments=out.segments,
        info={**out.info, "sim_time_s": end / hz, "unfinished": list(f.active) + list(f.waiting)},
    )


def _leave_diverged(world: World, f: _Flight, t: float) -> None:
    for v, why in world.diverged().items():
        if v in f.gone:
            continue
        f.diverged[v] = why
        f.events.append(Event(t, "divergence", v, f"{v} diverged: {why}"))
        f.leave(world, v)


def _apply_goal_changes(tl: Timeline, f: _Flight, t: float) -> None:
    for v in tl.ids:
        while f.pending[v] and f.pending[v][0][0] <= t + _DUE_S:
            _, g = f.pending[v].pop(0)
            f.goals[v] = g.copy()
            f.events.append(Event(t, "goal_change", v, f"goal of {v} moved to ({g[0]:.0f}, {g[1]:.0f}) m"))


def _apply_membership(world: World, f: _Flight, t: float) -> None:
    for v, (join_s, drop_s) in f.member.items():
        if v in f.waiting and t >= join_s - _DUE_S:
            f.waiting.remove(v)
            f.active.append(v)
            f.events.append(Event(t, "join", v, f"{v} joined the problem"))
        if v in f.active and drop_s is not None and t >= drop_s - _DUE_S:
            f.events.append(Event(t, "drop_out", v, f"{v} dropped out of the problem"))
            f.leave(world, v)


def _planner_step(world: World, planner, tl: Timeline, f: _Flight, k: int, n: int, end: int, pool,
                  progress) -> tuple[int, int]:
    """Measure, plan (or record the final tick / a skipped step), command and let arrivals leave; returns the
    tick counter and the last tick simulated (both move on under --realtime while the planner solves)."""
    t = n / world.tick_hz
    truth = world.truth()
    meas = world.measure(t, tuple(f.active))
    for v in meas.stale:
        f.events.append(Event(t, "stale_state", v, f"{v}: newest state older than the staleness limit"))
    for v in meas.predicted:
        f.events.append(Event(t, "predicted_plan", v, f"{v}: planner used an older plan's continuation"))
    missing = [v for v in f.active if v not in meas.states]
    if n == tl.end_tick:
        # the run ends here: no plan made now would be flown; the truth closes the audit of the last step
        f.steps.append(PlannerStep(k, t, {}, {}, [], {}, truth=truth, active=tuple(f.active), final=True))
        return n, end
    if missing:
        f.events.append(Event(t, "step_skipped", None, f"planner step {k} skipped: no state yet from {', '.join(missing)}"))
        f.steps.append(PlannerStep(k, t, {}, {}, [], {}, truth=truth, skipped=True, active=tuple(f.active),
                                   stale=tuple(meas.stale), predicted=tuple(meas.predicted)))
        return n, end
    inp = PlannerInput(t_s=t, step=k, states=meas.states, goals=dict(f.goals), plans=meas.plans,
                       active=tuple(f.active), messages=meas.messages, routes=tl.routes)
    t_cmd = t
    if pool is None:
        out = planner.step(inp)
    else:
        out, n_ready = _solve_beside(pool, world, planner, inp, n, tl, f.active)
        t_cmd, end = n_ready / world.tick_hz, n_ready
        n = max(n, ((n_ready + tl.plan_ticks - 1) // tl.plan_ticks - 1) * tl.plan_ticks)
    check_output(_label(planner), inp, out)
    if k == 0 and progress is not None and hasattr(progress, "note"):
        progress.note("")
    f.events.extend(_solve_events(out, t))
    for v in f.active:
        if v not in out.plans and v not in out.arrived:
            f.events.append(Event(t, "no_plan", v, f"planner returned no plan for active {v}"))
    f.steps.append(PlannerStep(k, t, {v: s.as_vector() for v, s in meas.states.items()}, dict(out.plans),
                               list(out.stats), dict(out.info), truth=truth, active=tuple(f.active),
                               stale=tuple(meas.stale), predicted=tuple(meas.predicted), arrived=tuple(out.arrived)))
    world.command(t_cmd, out, tuple(v for v in f.active if v not in out.arrived))
    for v in out.arrived:
        if v in f.active:
            f.arrivals[v] = t
            f.events.append(Event(t, "arrival", v, f"{v} reached its goal and left the problem"))
            f.leave(world, v)
    return n, end


def _solve_events(out: PlannerOutput, t: float) -> list[Event]:
    """The events a planner step's solve statistics report (time-outs, fallbacks, infeasible problems)."""
    ev = []
    for st in out.stats:
        if st.timed_out:
            ev.append(Event(t, "timeout", st.vehicle, f"{st.vehicle}: sub-problem stopped on its solve budget"))
        if st.fallback:
            ev.append(Event(t, "fallback", st.vehicle, f"{st.vehicle} flew its candidate ({st.status})"))
        if st.infeasible:
            ev.append(Event(t, "infeasible", st.vehicle, f"{st.vehicle}: no feasible plan ({st.status})"))
        if st.candidate_feasible is False:
            ev.append(Event(t, "candidate_infeasible", st.vehicle, f"{st.vehicle}: its candidate failed the checks"))
    return ev
