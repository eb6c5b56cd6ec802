"""Analyse a world once: :func:`analyse` -> :class:`WorldAnalysis`, read by report.json, report.md, the
recording, ``harness compare`` and campaigns (none of them recompute it).

Separation is judged in the metric the planner claims (the inf-norm of the horizontal offset, L) over
continuous time while both aircraft of a pair are in the problem: exactly in the linear world (ZOH
segments), from the samples plus an inter-sample bound in the JSBSim world (harness/analysis/separation.py).
Beside it, losses of separation as air traffic control counts them: horizontal distance < L and vertical
separation < H, where two aircraft level at assigned altitudes H or more apart (each within
:data:`LEVEL_TOL_M` of its own) are vertically separated whatever small deviations they fly. NMAC is
500 ft horizontal and 100 ft vertical.
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from aircraft.profile import load_profile
from harness.analysis import audit as audit_mod
from harness.analysis import separation as sep
from harness.analysis.verdict import Verdict, broken_assumptions, decide
from harness.sim.results import WorldResult
from planners.contract import VehicleLimits, capabilities_of

NMAC_HORIZONTAL_M = 500 * 0.3048
NMAC_VERTICAL_M = 100 * 0.3048
LEVEL_TOL_M = 200 * 0.3048  # ICAO: an aircraft is at its assigned level within +-200 ft


@dataclass(frozen=True)
class AnalysisContext:
    """What the analysis needs besides the world: L (m), H (m), planner step T_s (s), the planner's
    limits, each aircraft's assigned altitude as ENU z (m), and the planner's claim."""

    L_m: float
    H_m: float
    T_s: float
    limits: Mapping[str, VehicleLimits]
    assigned_z_m: Mapping[str, float]
    claims_separation: bool = True
    arrival_metrics: bool = False
    routes: Mapping[str, np.ndarray] = field(default_factory=dict)  # waypoints (n, 2) m, the last the goal
    start_speed_mps: Mapping[str, float] = field(default_factory=dict)


@dataclass
class WorldAnalysis:
    """Everything the harness says about one world. ``series`` and ``disturbance`` hold arrays for plots
    and the recording; :meth:`to_dict` is the report.json form (no wall-clock figure)."""

    world: str
    L_m: float
    H_m: float
    separation_method: str
    pairs: list[dict[str, Any]]
    min_separation_m: float | None
    min_separation_lower_bound_m: float | None
    worst_pair: tuple[str, str] | None
    t_closest_s: float | None
    time_inside_L_s: float
    nmac: bool
    operational_losses: list[dict[str, Any]]
    separation_events: list[dict[str, Any]]
    audit: dict[str, Any]
    health: dict[str, Any]
    verdict: Verdict
    arrivals: dict[str, dict[str, Any]]
    path_efficiency: dict[str, dict[str, Any]]
    never_arrived: dict[str, str]
    diverged: dict[str, str]
    flight: dict[str, Any]
    events: list[dict[str, Any]]
    sim_time_s: float
    link: dict[str, Any] | None = None
    arrival: dict[str, Any] | None = None
    info: dict[str, Any] = field(default_factory=dict)
    series: dict = field(default_factory=dict, repr=False)
    disturbance: dict = field(default_factory=dict, repr=False)

    def to_dict(self) -> dict[str, Any]:
        v = self.verdict
        out = {
            "verdict": v.verdict,
            "explanation": v.explanation,
            "broken_assumptions": [b.to_dict() for b in v.broken],
            "separation_method": self.separation_method,
            "min_separation_m": self.min_separation_m,
            "min_separation_lower_bound_m": self.min_separation_lower_bound_m,
            "worst_pair": list(self.worst_pair) if self.worst_pair else None,
            "t_closest_s": self.t_closest_s,
            "time_inside_L_s": self.time_inside_L_s,
            "nmac": self.nmac,
            "vertical_separation_H_m": self.H_m,
            "operational_losses": self.operational_losses,
            "pairs": self.pairs,
            "arrivals": self.arrivals,
            "path_efficiency": self.path_efficiency,
            "never_arrived": self.never_arrived,
            "diverged": self.diverged,
            "disturbance_audit": self.audit,
            "planner_health": self.health,
            "separation_events": self.separation_events,
            "events": self.events,
            "sim_time_s": self.sim_time_s,
            "flight": self.flight,
            "info": self.info,
        }
        if self.link is not None:
            out["link"] = self.link
        if self.arrival is not None:
            out["arrival"] = self.arrival
        return out


def _time_inside(t: np.ndarray, inside: np.ndarray) -> float:
    """Time (s) spent inside: each sample inside counts its sample interval."""
    if t.size < 2 or not inside.any():
        return 0.0
    dt = np.diff(t, append=t[-1] + (t[-1] - t[-2]))
    return float(np.sum(dt[inside]))


def _vertically_separated(world: WorldResult, a: str, b: str, s: Mapping[str, np.ndarray], ctx: AnalysisContext) -> np.ndarray:
    za, zb = ctx.assigned_z_m.get(a), ctx.assigned_z_m.get(b)
    ok = s["vertical_m"] >= ctx.H_m
    if za is not None and zb is not None and abs(za - zb) >= ctx.H_m - 1e-9:
        A, B = world.tracks[a], world.tracks[b]
        ha = A.channels.get("agl_m", A.pos_m[:, 2])[s["ia"]]
        hb = B.channels.get("agl_m", B.pos_m[:, 2])[s["ib"]]
        ok = ok | ((np.abs(ha - za) <= LEVEL_TOL_M) & (np.abs(hb - zb) <= LEVEL_TOL_M))
    return ok


def _pairs(world: WorldResult, series: Mapping[tuple[str, str], Any], ctx: AnalysisContext, exact: Mapping[Any, Any] | None,
           bounds: Mapping[Any, Any] | None) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    rows, losses = [], []
    for (a, b), s in series.items():
        act = s["active"]
        row: dict[str, Any] = {"a": a, "b": b}
        if not act.any():
            row.update(min_separation_m=None, t_closest_s=None, min_separation_sampled_m=None, lower_bound_m=None,
                       time_inside_L_s=0.0, min_horizontal_m=None, min_vertical_m=None, nmac=False,
                       operational_loss_s=0.0, samples=0)
            rows.append(row)
            continue
        sepv = np.where(act, s["sep_inf_m"], np.inf)
        hz = np.where(act, s["horizontal_m"], np.inf)
        i = int(np.lexsort((hz, sepv))[0])  # the inf-norm has plateaus: break ties by horizontal distance
        sampled, t_cl = float(sepv[i]), float(s["t_s"][i])
        m, lb = sampled, None
        if exact is not None and (a, b) in exact and np.isfinite(exact[(a, b)][0]):
            m, t_cl = min(exact[(a, b)][0], sampled), (exact[(a, b)][1] if exact[(a, b)][0] < sampled else t_cl)
            lb = m
        elif bounds is not None:
            lb = bounds.get((a, b))
        vsep = _vertically_separated(world, a, b, s, ctx)
        op = act & (s["horizontal_m"] < ctx.L_m) & ~vsep
        nmac = bool(np.any(act & (s["horizontal_m"] < NMAC_HORIZONTAL_M) & (s["vertical_m"] < NMAC_VERTICAL_M)))
        row.update(min_separation_m=m, t_closest_s=t_cl, min_separation_sampled_m=sampled, lower_bound_m=lb,
                   time_inside_L_s=_time_inside(s["t_s"], act & (s["sep_inf_m"] < ctx.L_m)),
                   min_horizontal_m=float(np.min(hz)), min_vertical_m=float(np.min(np.where(act, s["vertical_m"], np.inf))),
                   nmac=nmac, operational_loss_s=_time_inside(s["t_s"], op), samples=int(act.sum()))
        if op.any():
            j = int(np.flatnonzero(op)[0])
            losses.append({"a": a, "b": b, "first_t_s": float(s["t_s"][j]), "duration_s": row["operational_loss_s"],
                           "min_horizontal_m": float(np.min(s["horizontal_m"][op])),
                           "min_vertical_m": float(np.min(s["vertical_m"][op]))})
        rows.append(row)
    return rows, losses


def separation_events(series: Mapping[tuple[str, str], Any], L_m: float) -> list[dict[str, Any]]:
    """Times at which a pair's sampled separation fell below L and came back (for the event log)."""
    ev = []
    for (a, b), s in series.items():
        inside = s["active"] & (s["sep_inf_m"] < L_m)
        state = bool(inside[0]) if inside.size else False
        if state:
            ev.append({"t_s": float(s["t_s"][0]), "kind": "separation_lost", "pair": [a, b]})
        for e in np.flatnonzero(np.diff(inside.astype(np.int8))):
            state = not state
            ev.append({"t_s": float(s["t_s"][e + 1]), "kind": "separation_lost" if state else "separation_regained",
                       "pair": [a, b]})
    return sorted(ev, key=lambda r: r["t_s"])


def flight_envelope(world: WorldResult, assigned_z_m: Mapping[str, float]) -> dict[str, Any]:
    """Per aircraft while in the problem: worst altitude deviation from the assigned altitude (m),
    min/max airspeed (m/s), max bank (deg), min height above ground (m)."""
    out = {}
    for vid, tr in world.tracks.items():
        m = tr.active
        if not m.any():
            continue
        row: dict[str, Any] = {}
        ch = tr.channels
        if vid in assigned_z_m:
            # Height above the flat ground is what the autopilot holds (ENU z sags by d^2/2R with range).
            z = ch["agl_m"][m] if "agl_m" in ch else tr.pos_m[m, 2]
            row["max_altitude_error_m"] = float(np.max(np.abs(z - assigned_z_m[vid])))
        if "airspeed_mps" in ch:
            row["min_airspeed_mps"] = float(ch["airspeed_mps"][m].min())
            row["max_airspeed_mps"] = float(ch["airspeed_mps"][m].max())
        if tr.att_rad is not None:
            row["max_bank_deg"] = float(np.degrees(np.max(np.abs(tr.att_rad[m, 0]))))
        if "agl_m" in ch:
            row["min_agl_m"] = float(ch["agl_m"][m].min())
        out[vid] = row
    return out


def path_efficiency(world: WorldResult, ctx: AnalysisContext) -> dict[str, dict[str, Any]]:
    """Per aircraft that arrived: the horizontal path flown while in the problem against its route (start,
    waypoints, then the point where it arrived), in m and %, and its arrival against the unconstrained
    flight (the route at the planner's top speed V, as a minimum-time planner alone would fly it), in s."""
    out = {}
    for v, t_arr in world.arrivals_s.items():
        tr = world.tracks.get(v)
        if t_arr is None or tr is None or not tr.active.any():
            continue
        xy = tr.pos_m[tr.active, :2]
        flown = float(np.sum(np.hypot(*np.diff(xy, axis=0).T))) if len(xy) > 1 else 0.0
        wps = np.asarray(ctx.routes.get(v, np.zeros((0, 2))), float).reshape(-1, 2)[:-1]  # the goal is where it arrived
        pts = np.vstack([xy[:1], wps, xy[-1:]])
        route = float(np.sum(np.hypot(*np.diff(pts, axis=0).T)))
        v0 = ctx.limits[v].v_max_mps if v in ctx.limits else ctx.start_speed_mps.get(v)
        t0 = float(tr.t_s[tr.active][0])
        unconstrained = t0 + route / v0 if v0 else None
        out[v] = {"flown_m": flown, "route_m": route, "extra_m": flown - route,
                  "extra_pct": 100.0 * (flown - route) / route if route > 0 else None,
                  "arrival_s": float(t_arr), "unconstrained_s": unconstrained,
                  "delay_s": (float(t_arr) - unconstrained) if unconstrained is not None else None}
    return out


def _never_arrived(world: WorldResult, flight: Mapping[str, Any], dropped: set) -> dict[str, str]:
    out = {}
    for v, t in world.arrivals_s.items():
        if t is not None or v in dropped:
            continue
        if v in world.diverged:
            out[v] = f"diverged ({world.diverged[v]})"
            continue
        f = flight.get(v, {})
        bits = []
        if "max_altitude_error_m" in f:
            bits.append(f"altitude error up to {f['max_altitude_error_m']:.0f} m")
        if "min_airspeed_mps" in f:
            bits.append(f"airspeed down to {f['min_airspeed_mps']:.1f} m/s")
        out[v] = "still flying when the run ended" + (f" ({', '.join(bits)})" if bits else "")
    return out


def _portable_link(link: Mapping[str, Any] | None) -> dict[str, Any] | None:
    """The link statistics with file paths relative to the run directory: the same run written to two
    directories gives the same report."""
    if link is None:
        return None
    out = dict(link)
    tlog = out.get("tlog")
    if isinstance(tlog, Mapping) and tlog.get("path"):
        from pathlib import Path

        out["tlog"] = {**tlog, "path": Path(str(tlog["path"])).name}
    return out


def analyse(world: WorldResult, ctx: AnalysisContext) -> WorldAnalysis:
    """The one analysis of a world; see the module doc."""
    series = sep.pair_series(world)
    exact = sep.exact_min_separation(world) if world.segments else None
    bounds = None if exact is not None else sep.intersample_lower_bound(world, series)
    pairs, losses = _pairs(world, series, ctx, exact, bounds)
    known = [p for p in pairs if p["min_separation_m"] is not None]
    worst = min(known, key=lambda p: p["min_separation_m"], default=None)
    lbs = [p["lower_bound_m"] for p in known if p["lower_bound_m"] is not None]
    # the speed band is audited as the planner bounds it: relative to the world's steady wind
    dseries = audit_mod.disturbance_series(world, ctx.T_s, ctx.limits, tuple(world.info.get("wind_mps", (0.0, 0.0))))
    aud = audit_mod.disturbance_audit(dseries, ctx.limits)
    health = audit_mod.planner_health(world)
    non_finite = [v for v, tr in world.tracks.items() if not np.all(np.isfinite(tr.pos_m[tr.active]))]
    min_sep = worst["min_separation_m"] if worst else None
    notes = []
    if exact is None and lbs and min_sep is not None:
        lb = min(lbs)
        notes.append(f"Between truth samples the separation is bounded below by {lb:.1f} m, {lb - ctx.L_m:+.1f} m from L"
                     + ("." if lb >= ctx.L_m else ": between samples it is not proven to have held."))
    if losses:
        notes.append(f"As air traffic control counts it (horizontal < L and vertical < H = {ctx.H_m:g} m), "
                     f"{len(losses)} pair(s) lost separation: " + ", ".join(
                         f"{o['a']}-{o['b']} at {o['first_t_s']:.1f} s for {o['duration_s']:.1f} s" for o in losses) + ".")
    elif min_sep is not None and min_sep < ctx.L_m:
        notes.append(f"As air traffic control counts it (horizontal < L and vertical < H = {ctx.H_m:g} m), no pair "
                     "lost separation: the aircraft that came closer than L were vertically separated.")
    broken = broken_assumptions(world, aud, ctx.T_s)
    verdict = decide(world, min_sep, ctx.L_m, broken, ctx.claims_separation, non_finite, notes)
    flight = flight_envelope(world, ctx.assigned_z_m)
    dropped = {e.vehicle for e in world.events if e.kind == "drop_out"}
    arrival = None
    if ctx.arrival_metrics:
        from harness.analysis.arrival_metrics import arrival_metrics

        arrival = arrival_metrics(world)
    return WorldAnalysis(
        world=world.world, L_m=ctx.L_m, H_m=ctx.H_m,
        separation_method="exact (ZOH segments)" if exact is not None else "truth samples + inter-sample bound",
        pairs=pairs, min_separation_m=min_sep, min_separation_lower_bound_m=min(lbs) if lbs else None,
        worst_pair=(worst["a"], worst["b"]) if worst else None, t_closest_s=worst["t_closest_s"] if worst else None,
        time_inside_L_s=float(sum(p["time_inside_L_s"] for p in pairs)), nmac=any(p["nmac"] for p in pairs),
        operational_losses=losses, separation_events=separation_events(series, ctx.L_m), audit=aud, health=health,
        verdict=verdict,
        arrivals={v: {"t_s": t, "reached": t is not None} for v, t in world.arrivals_s.items()},
        path_efficiency=path_efficiency(world, ctx),
        never_arrived=_never_arrived(world, flight, dropped), diverged=dict(world.diverged), flight=flight,
        events=[{"t_s": e.t_s, "kind": e.kind, "vehicle": e.vehicle, "text": e.text} for e in world.events],
        sim_time_s=float(world.info.get("sim_time_s", 0.0)), link=_portable_link(world.link), arrival=arrival,
        info={k: v for k, v in world.info.items() if k not in ("w",)}, series=series, disturbance=dseries,
    )


def context_for(scn: Any, limits: Mapping[str, VehicleLimits]) -> AnalysisContext:
    """The analysis context of a scenario: its L, H, T_s, assigned altitudes and the planner's claims."""

    caps = capabilities_of(scn.planner.planner_class())
    return AnalysisContext(
        L_m=scn.planner.separation_L_m, H_m=scn.analysis.vertical_separation_m, T_s=scn.planner.T_s, limits=limits,
        assigned_z_m={a.id: a.altitude_m - scn.origin.alt_m for a in scn.aircraft},
        claims_separation=caps.claims_separation, arrival_metrics=caps.arrival_metrics,
        routes={a.id: np.array([[w.x_m, w.y_m] for w in a.route]) for a in scn.aircraft if a.route},
        start_speed_mps={a.id: float(a.speed_mps if a.speed_mps is not None else limits_cruise(a, scn)) for a in scn.aircraft})


def limits_cruise(a: Any, scn: Any) -> float:
    """An aircraft's start speed when the scenario leaves it to the profile (its cruise speed, m/s)."""

    return load_profile(a.profile).cruise_mps


def analyse_run(result: Any, limits: Mapping[str, VehicleLimits]) -> dict[str, WorldAnalysis]:
    """The analysis of every world of a RunResult."""
    ctx = context_for(result.scenario, limits)
    return {name: analyse(w, ctx) for name, w in result.worlds.items()}
