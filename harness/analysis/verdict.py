"""The run's answer for one world: the verdict and, in sentences, why. A pure function of the analysis.

Verdicts: held | held_although_assumption_broke | lost_assumption_broke | lost_assumptions_held (a
defect: the theorem's assumptions held and separation was lost) | lost_no_guarantee (the planner makes
no separation claim) | diverged (an aircraft's state could not be trusted: NaN, stall, ground, upset).

An assumption of the guarantee is broken when: the disturbance left its bound; the speed left the
planner's band; a sub-problem had no feasible plan; a candidate failed its checks; a planner step was
skipped (an active aircraft not heard); the planner worked on a stale state or on an older plan's
continuation (the plans were not exchanged every step); or the planner never ran at all. A first step
without a feasible plan is named on its own: the guarantee never began.
"""
from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, field
from typing import Any

from harness.analysis.audit import phase_of
from harness.sim.results import WorldResult


@dataclass
class BrokenAssumption:
    """One broken assumption: the first occurrence (vehicle, time, phase) and the worst (vehicle, time,
    size); count of steps or sub-problems; size in the assumption's own unit (unit)."""

    assumption: str
    count: int
    first_t_s: float | None
    vehicle: str | None
    phase: str | None
    worst_vehicle: str | None = None
    worst_t_s: float | None = None
    size: float | None = None
    unit: str = ""
    sentence: str = ""

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


@dataclass
class Verdict:
    verdict: str
    explanation: list[str]
    broken: list[BrokenAssumption] = field(default_factory=list)


def _t(x: float | None) -> str:
    return "n/a" if x is None else f"{x:.1f} s"


def _first_stat(world: WorldResult, pred: Callable[[Any], bool]) -> tuple[int, float | None, str | None]:
    hits = [(st.t_s, s.vehicle) for st in world.steps for s in st.stats if pred(s)]
    return len(hits), (hits[0][0] if hits else None), (hits[0][1] if hits else None)


def _phase(world: WorldResult, v: str | None, t: float | None, T_s: float) -> str | None:

    if v is None or t is None:
        return None
    first = next((st.t_s for st in world.steps if v in st.active), t)
    arr = world.arrivals_s.get(v)
    return phase_of(t, first, arr - T_s if arr is not None else None)


def _start(world: WorldResult) -> BrokenAssumption | None:
    """The first planner step left vehicles without a feasible plan: the recursive guarantee never began
    (a run flown anyway, harness run --allow-infeasible-start). The planner's own diagnosis when it gives
    one (PlannerOutput.info['start']['message'])."""
    first = next((st for st in world.steps if not st.skipped and not st.final), None)  # the first planner call
    stuck = [] if first is None else list(dict.fromkeys(s.vehicle for s in first.stats if s.infeasible))
    if first is None or not stuck:
        return None
    why = (first.info.get("start") or {}).get("message") if isinstance(first.info, Mapping) else None
    return BrokenAssumption("a feasible start", len(stuck), first.t_s, stuck[0], "start-up",
                            sentence=f"The guarantee never began: the first planning problem ({_t(first.t_s)}) had no "
                                     f"robust feasible plan for {', '.join(stuck)}" + (f": {why}" if why else "."))


def broken_assumptions(world: WorldResult, audit: Mapping[str, Any], T_s: float) -> list[BrokenAssumption]:
    out: list[BrokenAssumption] = []
    start = _start(world)
    if start is not None:
        out.append(start)
    if audit.get("steps_exceeding", 0) > 0:
        fe, wo = audit["first_exceedance"], audit["worst"]
        out.append(BrokenAssumption(
            "disturbance bound F_w", audit["steps_exceeding"], fe["t_s"], fe["vehicle"], fe["phase"],
            wo["vehicle"], wo["t_s"], wo["ratio"], "x F_w",
            f"The disturbance left its bound F_w on {audit['steps_exceeding']} of {audit['steps']} aircraft-steps: "
            f"first {fe['vehicle']} at {_t(fe['t_s'])} ({fe['phase']}, {fe['ratio']:.2f}x), worst {wo['vehicle']} at "
            f"{_t(wo['t_s'])} ({wo['phase']}, {wo['ratio']:.2f}x)."))
    for e in audit.get("speed_excursions", []):
        word, way = ("below v_min", "down") if e["kind"] == "below_v_min" else ("above v_max", "up")
        out.append(BrokenAssumption(
            f"speed band ({e['kind']})", e["steps"], e["first_t_s"], e["vehicle"], e["phase"], e["vehicle"],
            e["worst_t_s"], e["worst_speed_mps"], "m/s",
            f"{e['vehicle']} flew {word} ({e['limit_mps']:.1f} m/s) on {e['steps']} steps from {_t(e['first_t_s'])} "
            f"({e['phase']}), {way} to {e['worst_speed_mps']:.1f} m/s at {_t(e['worst_t_s'])}."))
    for name, pred, what in (("sub-problem feasibility", lambda s: s.infeasible, "had no feasible plan"),
                             ("candidate feasibility", lambda s: s.candidate_feasible is False,
                              "had a candidate that failed the constraint checks")):
        n, t, v = _first_stat(world, pred)
        if n:
            ph = _phase(world, v, t, T_s)
            out.append(BrokenAssumption(name, n, t, v, ph, sentence=f"{n} sub-problems {what}; the first: {v} at {_t(t)} ({ph})."))
    skipped = [st for st in world.steps if st.skipped]
    if skipped:
        out.append(BrokenAssumption(
            "every planner step runs", len(skipped), skipped[0].t_s, None, None,
            sentence=f"{len(skipped)} of {sum(1 for s in world.steps if not s.final)} planner steps were skipped (an active aircraft had never "
                     f"been heard), the first at {_t(skipped[0].t_s)}."))
    for name, attr, what in (("fresh states", "stale", "a stale state (dead-reckoned past the staleness limit)"),
                             ("plans exchanged every step", "predicted", "an older plan's continuation")):
        hits = [(st.t_s, v) for st in world.steps for v in getattr(st, attr)]
        if hits:
            t, v = hits[0]
            ph = _phase(world, v, t, T_s)
            out.append(BrokenAssumption(name, len(hits), t, v, ph,
                                        sentence=f"The planner worked on {what} {len(hits)} times; the first: {v} at {_t(t)} ({ph})."))
    if not any(st.plans for st in world.steps):
        out.append(BrokenAssumption("the planner ran", 0, None, None, None,
                                    sentence="The planner never produced a plan: nothing it guarantees was in force."))
    return out


def decide(world: WorldResult, min_sep: float | None, L_m: float, broken: Sequence[BrokenAssumption],
           claims_separation: bool, non_finite: Sequence[str] = (), notes: Sequence[str] = ()) -> Verdict:
    """The verdict from the analysed minimum separation (m; None = no pair was ever in the problem together)."""
    why = [b.sentence for b in broken]
    if world.diverged or non_finite:
        reasons = [f"{k}: {v}" for k, v in world.diverged.items()] + [f"{v}: non-finite truth" for v in non_finite]
        return Verdict("diverged", [f"An aircraft's state could not be trusted ({'; '.join(reasons)})."] + why, list(broken))
    if min_sep is not None and not math.isfinite(min_sep):
        return Verdict("diverged", ["The separation could not be computed (non-finite)."] + why, list(broken))
    if min_sep is None:
        held, head = True, "No two aircraft were in the problem at the same time: there was no separation to keep."
    else:
        held = min_sep >= L_m * (1.0 - 1e-9)
        head = (f"Separation held: the closest approach was {min_sep:.1f} m against L = {L_m:g} m." if held else
                f"Separation was lost: the closest approach was {min_sep:.1f} m against L = {L_m:g} m.")
    if held:
        v = "held_although_assumption_broke" if broken else "held"
        tail = ["It held by margin, not by proof: the guarantee's assumptions broke."] if broken else \
               ["Every audited assumption held."]
        return Verdict(v, [head] + list(notes) + why + tail, list(broken))
    if not claims_separation:
        return Verdict("lost_no_guarantee", [head, "This planner does not avoid collisions, so there was no guarantee to keep."]
                       + list(notes) + why, list(broken))
    if broken:
        return Verdict("lost_assumption_broke", [head] + list(notes) + why, list(broken))
    return Verdict("lost_assumptions_held", [head] + list(notes) +
                   ["Every audited assumption held: this is a defect of the planner or of the harness to investigate."],
                   list(broken))
