"""The run's rerun recording (rerun-sdk 0.41): both worlds, plans, separation, disturbance audit, events.

:func:`write_recording` turns a :class:`harness.sim.results.RunResult` into ``recording.rrd`` after the run
(the result holds everything, so nothing is logged from inside the loop). Dense tracks and time
series go in as columns (``send_columns``, one chunk per entity); only static styling is logged row by
row (static rows carry no timeline), so the file has the ``sim_time`` timeline only and no
``log_time``. The file is written to a temporary name in the same directory and renamed into place,
so a killed run never leaves a truncated ``recording.rrd`` behind. :func:`blueprint` gives the layout
the viewer opens on; it is stored in the file as its default blueprint.

Entity layout (``<w>`` is the world: ``linear`` = the planner's linear twin, ``jsbsim`` = the 6-DOF
run; ``<id>`` an aircraft id; ``<a>-<b>`` a pair in scenario order). Timeline ``sim_time``
(duration, seconds of simulated time). Frame: local ENU metres (x east, y north, z up), declared on
``/world`` as ``RIGHT_HAND_Z_UP``::

    /summary                           TextDocument (static): scenario, L, G, T, per world the verdict,
                                       minimum separation and the explanation
    /world                             ViewCoordinates RIGHT_HAND_Z_UP (static)
    /world/<w>/<id>/trail              Points3D, the truth position at the truth rate (the blueprint
                                       shows the last 60 s as a trail)
    /world/<w>/<id>/frame              Transform3D, translation = truth position (truth rate)
    /world/<w>/<id>/frame/label        Points3D at the aircraft, labelled <id> (static)
    /world/<w>/<id>/frame/body         Transform3D, rotation = roll, pitch, heading (truth rate; the
                                       linear twin: along its velocity, wings level) + a static
                                       LineStrips3D silhouette in body x forward, y left, z up,
                                       span 0.4 L (not to scale), so heading and bank show
    /world/<w>/<id>/frame/exclusion    Boxes3D, half-size (L/2, L/2, H/2), axis-aligned in ENU: two
                                       boxes touching horizontally = inf-norm separation L, vertically
                                       = the vertical separation H; rows only when the aircraft enters
                                       or leaves the problem (empty while out of it)
    /world/<w>/<id>/plan               LineStrips3D, the plan made at each planner step, drawn at the
                                       aircraft's altitude; empty at steps where it got no plan
    /world/<w>/<id>/goal               Boxes3D, the terminal box (half-size G) at t = 0 and at each goal change
    /plots/<w>/separation/<a>-<b>      Scalars, ||r_a - r_b||_inf (m, horizontal) at the truth rate,
                                       only samples where both are in the problem
    /plots/<w>/separation/L            Scalars, the reference line L (m)
    /plots/<w>/disturbance/<id>        Scalars, ||w_k||_inf / F_w at each planner step (disturbance audit)
    /plots/<w>/disturbance/bound       Scalars, the reference line 1.0
    /plots/<w>/<id>/speed_mps          Scalars [ground_speed (horizontal, the planner's |v|), then the
                                       track's *_mps channels, e.g. airspeed]
    /plots/<w>/<id>/altitude_m         Scalars [altitude (ENU z, m), then the track's *_m channels, e.g. agl]
    /plots/<w>/<id>/attitude_deg       Scalars [bank, pitch, then *_rad / *_deg channels in degrees,
                                       e.g. bank_cmd]
    /plots/<w>/<id>/controls_norm      Scalars, the *_norm channels [aileron, elevator, rudder, throttle]
    /plots/<w>/<id>/channels/<name>    Scalars, any other track channel
    /plots/<w>/solve_work/step         Scalars, deterministic solver work of each planner step (sum of its
                                       sub-problems; wall-clock figures stay out of the recording so the
                                       same seed gives the same recording)
    /plots/<w>/solve_work/<id>         Scalars, each vehicle's sub-problem work
    /events/<w>                        TextLog: the loop's events (goal change, join, drop-out, arrival,
                                       divergence, timeout, fallback, infeasible, skipped steps, stale
                                       states) and the analysis's separation lost/regained

Multi-series entities hold one scalar per series in each row, named by a static SeriesLines.
"""
from __future__ import annotations

import colorsys
import math
import os
import time
import uuid
from collections.abc import Mapping, Sequence
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np
import rerun as rr

from harness.analysis.world_analysis import WorldAnalysis, analyse_run
from harness.outputs.recording.airframe_geometry import attitude_quaternions  # noqa: F401
from harness.outputs.recording.airframe_geometry import silhouette as _silhouette
from harness.outputs.recording.blueprint import TIMELINE, WORLD_LABELS, WORLDS, blueprint  # noqa: F401
from harness.outputs.recording.blueprint import entity as _e
from harness.sim.results import Event, RunResult, Track, WorldResult
from planners.contract import VehicleLimits

APPLICATION_ID = "flight-harness"
RECORDING_NAME = "recording.rrd"

_LEVELS = MappingProxyType({
    "separation_lost": "ERROR",
    "divergence": "ERROR",
    "infeasible": "ERROR",
    "timeout": "WARN",
    "fallback": "WARN",
    "link_loss": "WARN",
    "separation_regained": "INFO",
    "goal_change": "INFO",
    "arrival": "INFO",
})


# Names used beside aircraft ids under /plots/<w>/.
_RESERVED = frozenset({"separation", "disturbance", "solve_work"})


class RecordingError(ValueError):
    """Bad input to the recording: the message is one line naming the problem."""


def _tag(world: str) -> str:
    """Short world prefix for series names, where both worlds share a plot."""
    return {"linear": "lin", "jsbsim": "6dof"}.get(world, world)


def _palette(i: int, world: str) -> list[int]:
    """A colour per aircraft; the linear twin is a paler shade of the same hue so overlays pair up."""
    h = (0.08 + 0.618034 * i) % 1.0
    s, v = (0.35, 1.0) if world == "linear" else (0.85, 0.95)
    r, g, b = colorsys.hsv_to_rgb(h, s, v)
    return [int(255 * r), int(255 * g), int(255 * b)]


def _time(t_s: np.ndarray | Sequence[float]) -> list[rr.TimeColumn]:
    return [rr.TimeColumn(TIMELINE, duration=np.asarray(t_s, dtype=float))]


def _scalars(rec: rr.RecordingStream, path: str, t_s: np.ndarray | Sequence[float], y: np.ndarray | Sequence[float],
             name: str, color: list[int] | None = None, width: float | None = None) -> None:
    y = np.asarray(y, dtype=float)
    if y.size == 0:
        return
    rec.send_columns(path, indexes=_time(t_s), columns=rr.Scalars.columns(scalars=y))
    rec.log(path, rr.SeriesLines(names=name, colors=color, widths=width), static=True)


def _reference(rec: rr.RecordingStream, path: str, t0: float, t1: float, value: float, name: str) -> None:
    """A horizontal reference line: two samples spanning the run."""
    if not t1 > t0:
        t1 = t0 + 1.0
    _scalars(rec, path, np.array([t0, t1]), np.array([value, value]), name, [200, 200, 200], 1.0)


def _z_at(track: Track, t_s: float) -> float:
    """Altitude (m, ENU z) of the track at t_s (nearest finite sample; 0 if none)."""
    z = track.pos_m[:, 2]
    ok = np.isfinite(z)
    if not ok.any():
        return 0.0
    t = track.t_s[ok]
    return float(z[ok][int(np.argmin(np.abs(t - t_s)))])


def _check(result: RunResult, limits: Mapping[str, VehicleLimits]) -> tuple[Any, float, float, float]:
    scn = result.scenario
    if scn is None or not hasattr(scn, "planner") or not hasattr(scn, "aircraft"):
        raise RecordingError("recording: result.scenario must be a harness.scenario.model.Scenario")
    if not result.worlds:
        raise RecordingError("recording: the result has no worlds to record")
    for w, world in result.worlds.items():
        for vid, tr in world.tracks.items():
            n = np.asarray(tr.t_s).shape[0]
            if np.asarray(tr.pos_m).shape != (n, 3) or np.asarray(tr.vel_mps).shape != (n, 3):
                raise RecordingError(f"recording: world {w!r} aircraft {vid!r}: pos_m and vel_mps must be (n, 3) for n = len(t_s) = {n}")
            if np.asarray(tr.active).shape != (n,):
                raise RecordingError(f"recording: world {w!r} aircraft {vid!r}: active must have shape ({n},)")
            if tr.att_rad is not None and np.asarray(tr.att_rad).shape != (n, 3):
                raise RecordingError(f"recording: world {w!r} aircraft {vid!r}: att_rad must be (n, 3) or None")
            for name, ch in tr.channels.items():
                if np.asarray(ch).shape != (n,):
                    raise RecordingError(f"recording: world {w!r} aircraft {vid!r}: channel {name!r} must have shape ({n},)")
        clash = sorted(set(world.tracks) & _RESERVED)
        if clash:
            raise RecordingError(f"recording: aircraft id {clash[0]!r} is reserved for a plot; rename the aircraft")
        planned = {vid for step in world.steps for vid in step.plans}
        missing = sorted(planned - set(limits))
        if missing:
            raise RecordingError(f"recording: no VehicleLimits for {', '.join(missing)} (world {w!r}); limits has: {', '.join(sorted(limits)) or 'nothing'}")
    p = scn.planner
    return scn, float(p.separation_L_m), float(p.goal_tolerance_m), float(p.T_s)


def _span(result: RunResult) -> tuple[float, float]:
    t0, t1 = math.inf, -math.inf
    for world in result.worlds.values():
        for tr in world.tracks.values():
            if len(tr.t_s):
                t0, t1 = min(t0, float(tr.t_s[0])), max(t1, float(tr.t_s[-1]))
    return (0.0, 1.0) if not math.isfinite(t0) else (t0, t1)


def _scene_box(result: RunResult) -> tuple[np.ndarray, float] | None:
    """Centre (ENU m) and horizontal size (m) of everything drawn: tracks and goals."""
    pts = [tr.pos_m[np.all(np.isfinite(tr.pos_m), axis=1)] for w in result.worlds.values() for tr in w.tracks.values()]
    pts = [p for p in pts if p.size]
    if not pts:
        return None
    z = float(np.median(np.concatenate([p[:, 2] for p in pts])))
    for a in result.scenario.aircraft:
        pts.append(np.array([[a.goal.x_m, a.goal.y_m, z]] + [[c.x_m, c.y_m, z] for c in a.goal_changes]))
    allp = np.vstack(pts)
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    return (lo + hi) / 2.0, float(max(np.max(hi[:2] - lo[:2]), 1.0))


def _log_track(rec: rr.RecordingStream, w: str, vid: str, i: int, tr: Track, L: float, H: float) -> None:
    root = f"/world/{w}/{_e(vid)}"
    color = _palette(i, w)
    t = np.asarray(tr.t_s, dtype=float)
    pos = np.asarray(tr.pos_m, dtype=float)
    ok = np.all(np.isfinite(pos), axis=1)  # a diverged aircraft's NaN samples are left out
    t, pos = t[ok], pos[ok]
    active = np.asarray(tr.active, dtype=bool)[ok]
    if t.size == 0:
        return
    rec.send_columns(f"{root}/trail", indexes=_time(t), columns=rr.Points3D.columns(positions=pos))
    rec.log(f"{root}/trail", rr.Points3D.from_fields(radii=rr.Radius.ui_points(1.5), colors=color), static=True)

    # The aircraft's frame carries the translation only, so the exclusion box below it stays
    # axis-aligned (the inf-norm is taken in ENU) and needs rows only when the aircraft enters
    # or leaves the problem.
    rec.send_columns(f"{root}/frame", indexes=_time(t), columns=rr.Transform3D.columns(translation=pos))
    rec.log(f"{root}/frame/label", rr.Points3D([[0.0, 0.0, 0.0]], radii=rr.Radius.ui_points(4.0), colors=color,
                                               labels=vid, show_labels=True), static=True)
    if tr.att_rad is not None:
        att = np.asarray(tr.att_rad, dtype=float)[ok]
        quat = attitude_quaternions(np.where(np.isfinite(att), att, 0.0))
    else:
        # No attitude (the linear twin): point the silhouette along the velocity, wings level.
        vel = np.asarray(tr.vel_mps, dtype=float)[ok]
        hdg = np.nan_to_num(np.arctan2(vel[:, 0], vel[:, 1]))
        quat = attitude_quaternions(np.column_stack([np.zeros_like(hdg), np.zeros_like(hdg), hdg]))
    rec.send_columns(f"{root}/frame/body", indexes=_time(t), columns=rr.Transform3D.columns(quaternion=quat))
    rec.log(f"{root}/frame/body", rr.LineStrips3D(_silhouette(0.4 * L), colors=color, radii=rr.Radius.ui_points(1.5)), static=True)

    edges = np.flatnonzero(np.diff(active.astype(np.int8))) + 1
    rows = np.concatenate([[0], edges])
    lengths = active[rows].astype(np.int32)
    half = np.tile([L / 2.0, L / 2.0, H / 2.0], (int(lengths.sum()), 1))
    rec.send_columns(f"{root}/frame/exclusion", indexes=_time(t[rows]),
                     columns=rr.Boxes3D.columns(half_sizes=half).partition(lengths))
    rec.log(f"{root}/frame/exclusion", rr.Boxes3D.from_fields(colors=color + [160], radii=rr.Radius.ui_points(1.0)), static=True)


def _log_plans(rec: rr.RecordingStream, w: str, world: WorldResult, ids: Mapping[str, int]) -> None:
    if not world.steps:
        return
    times = np.array([s.t_s for s in world.steps], dtype=float)
    for vid, i in ids.items():
        tr = world.tracks.get(vid)
        strips, lengths = [], []
        for step in world.steps:
            plan = step.plans.get(vid)
            if plan is None or np.asarray(plan.positions_m).size == 0:
                lengths.append(0)
                continue
            xy = np.asarray(plan.positions_m, dtype=float).reshape(-1, 2)
            z = _z_at(tr, step.t_s) if tr is not None else 0.0
            strips.append(np.column_stack([xy, np.full(len(xy), z)]))
            lengths.append(1)
        if not strips:
            continue
        path = f"/world/{w}/{_e(vid)}/plan"
        rec.send_columns(path, indexes=_time(times),
                         columns=rr.LineStrips3D.columns(strips=strips).partition(lengths))
        rec.log(path, rr.LineStrips3D.from_fields(colors=_palette(i, w), radii=rr.Radius.ui_points(2.0)), static=True)


def _log_goals(rec: rr.RecordingStream, w: str, world: WorldResult, scn: Any, G: float, ids: Mapping[str, int]) -> None:
    specs = {a.id: a for a in scn.aircraft}
    for vid, i in ids.items():
        spec = specs.get(vid)
        if spec is None:
            continue
        rows = [(0.0, spec.goal.x_m, spec.goal.y_m)] + [(c.t_s, c.x_m, c.y_m) for c in sorted(spec.goal_changes, key=lambda c: c.t_s)]
        tr = world.tracks.get(vid)
        t = np.array([r[0] for r in rows])
        centers = np.array([[x, y, _z_at(tr, tt) if tr is not None else 0.0] for tt, x, y in rows])
        half = np.tile([G, G, 15.0], (len(rows), 1))
        path = f"/world/{w}/{_e(vid)}/goal"
        rec.send_columns(path, indexes=_time(t), columns=rr.Boxes3D.columns(centers=centers, half_sizes=half))
        rec.log(path, rr.Boxes3D.from_fields(colors=_palette(i, w), labels=f"goal {vid}", show_labels=True,
                                             radii=rr.Radius.ui_points(1.0)), static=True)


def _channel_group(name: str) -> tuple[str, str, float]:
    """Plot entity, series name and scale for a track channel (angles shown in degrees)."""
    if name.endswith("_norm"):
        return "controls_norm", name[: -len("_norm")], 1.0
    if name.endswith("_rad"):
        return "attitude_deg", name[: -len("_rad")], 180.0 / math.pi
    if name.endswith("_deg"):
        return "attitude_deg", name[: -len("_deg")], 1.0
    if name.endswith("_mps"):
        return "speed_mps", name[: -len("_mps")], 1.0
    if name.endswith("_m"):
        return "altitude_m", name[: -len("_m")], 1.0
    return f"channels/{name}", name, 1.0


def _multi(rec: rr.RecordingStream, path: str, t: np.ndarray, cols: Sequence[np.ndarray], names: Sequence[str],
           colors: Sequence[list[int]]) -> None:
    """Several series in one entity: one row per sample holding one scalar per series."""
    y = np.column_stack([np.asarray(c, dtype=float) for c in cols])
    k = y.shape[1]
    rec.send_columns(path, indexes=_time(t), columns=rr.Scalars.columns(scalars=y.ravel()).partition(np.full(len(t), k)))
    rec.log(path, rr.SeriesLines(names=list(names), colors=list(colors)), static=True)


def _log_series(rec: rr.RecordingStream, w: str, vid: str, i: int, tr: Track) -> None:
    root = f"/plots/{w}/{_e(vid)}"
    t = np.asarray(tr.t_s, dtype=float)
    if t.size == 0:
        return
    tag = _tag(w)
    vel = np.asarray(tr.vel_mps, dtype=float)
    groups: dict[str, list[tuple[str, np.ndarray]]] = {
        "speed_mps": [("ground_speed", np.hypot(vel[:, 0], vel[:, 1]))],
        "altitude_m": [("altitude", np.asarray(tr.pos_m, dtype=float)[:, 2])],
    }
    if tr.att_rad is not None:
        att = np.degrees(np.asarray(tr.att_rad, dtype=float))
        groups["attitude_deg"] = [("bank", att[:, 0]), ("pitch", att[:, 1])]
    for name, values in sorted(tr.channels.items()):
        group, sname, scale = _channel_group(name)
        groups.setdefault(group, []).append((sname, np.asarray(values, dtype=float) * scale))
    for group, series in groups.items():
        # Shades of the aircraft's hue keep several series in one plot apart.
        colors = [_palette(i + 3 * j, w) for j in range(len(series))]
        _multi(rec, f"{root}/{group}", t, [v for _, v in series], [f"{tag} {vid} {n}" for n, _ in series], colors)


def _log_separation(rec: rr.RecordingStream, w: str, series: Mapping, L: float, t0: float, t1: float) -> None:
    root = f"/plots/{w}/separation"
    for k, ((a, b), s) in enumerate(series.items()):
        act = s["active"]
        _scalars(rec, f"{root}/{_e(f'{a}-{b}')}", s["t_s"][act], s["sep_inf_m"][act], f"{a}-{b}", _palette(k, "jsbsim"))
    _reference(rec, f"{root}/L", t0, t1, L, f"L = {L:g} m")


def _log_disturbance(rec: rr.RecordingStream, w: str, dist: Mapping, ids: Mapping[str, int], t0: float, t1: float) -> None:
    root = f"/plots/{w}/disturbance"
    for vid, i in ids.items():
        d = dist.get(vid)
        if d is None:
            continue
        ratio = np.where(np.isfinite(d["ratio"]), d["ratio"], np.nan)
        _scalars(rec, f"{root}/{_e(vid)}", d["t_s"], ratio, f"{_tag(w)} {vid} |w|inf/F_w", _palette(i, w))
    if dist:
        _reference(rec, f"{root}/bound", t0, t1, 1.0, f"{_tag(w)} bound F_w")


def _log_solve_work(rec: rr.RecordingStream, w: str, world: WorldResult, ids: Mapping[str, int]) -> None:
    steps = [s for s in world.steps if s.stats]
    if not steps:
        return
    root = f"/plots/{w}/solve_work"
    _scalars(rec, f"{root}/step", [s.t_s for s in steps], [float(sum(x.work for x in s.stats)) for s in steps],
             f"{_tag(w)} step work (sum of sub-problems)", [230, 230, 230] if w == "jsbsim" else [150, 150, 150])
    for vid, i in ids.items():
        t = [s.t_s for s in steps if any(x.vehicle == vid for x in s.stats)]
        y = [float(sum(x.work for x in s.stats if x.vehicle == vid)) for s in steps if any(x.vehicle == vid for x in s.stats)]
        _scalars(rec, f"{root}/{_e(vid)}", t, y, f"{_tag(w)} {vid} work", _palette(i, w))


def world_events(an: WorldAnalysis) -> list[Event]:
    """The loop's events and the analysis's separation events, sorted by time."""
    events = [Event(e["t_s"], e["kind"], e["vehicle"], e["text"]) for e in an.events]
    for e in an.separation_events:
        a, b = e["pair"]
        word = "lost (< L)" if e["kind"] == "separation_lost" else "regained (>= L)"
        events.append(Event(e["t_s"], e["kind"], None, f"{a}-{b}: separation {word}, L = {an.L_m:g} m"))
    return sorted(events, key=lambda e: e.t_s)


def _log_events(rec: rr.RecordingStream, w: str, events: Sequence[Event]) -> None:
    if not events:
        return
    rec.send_columns(f"/events/{w}", indexes=_time([e.t_s for e in events]),
                     columns=rr.TextLog.columns(text=[f"[{WORLD_LABELS.get(w, w)}] {e.kind}: {e.text}" for e in events],
                                                level=[_LEVELS.get(e.kind, "INFO") for e in events]))


def _summary(scn: Any, L: float, G: float, T: float, analyses: Mapping[str, WorldAnalysis]) -> str:
    lines = [f"# {scn.name}", "", f"L = {L:g} m (inf-norm), G = {G:g} m, T = {T:g} s, planner `{scn.planner.name}`", ""]
    for w, an in analyses.items():
        ms = an.min_separation_m
        txt = f"{ms:.1f} m" if ms is not None else "n/a"
        lines += [f"- **{WORLD_LABELS.get(w, w)}**: `{an.verdict.verdict}`, minimum separation {txt}", ""]
        lines += [f"  {x}" for x in an.verdict.explanation] + [""]
    return "\n".join(lines) + "\n"


def write_recording(result: RunResult, path: Path, limits: Mapping[str, VehicleLimits],
                    analyses: Mapping[str, WorldAnalysis] | None = None) -> dict[str, Any]:
    """Write the run's recording and return {'seconds': wall time to write (s), 'bytes': file size, 'path'}.

    path: the .rrd file, or a directory (then ``<path>/recording.rrd``). limits: VehicleLimits per
    aircraft id. analyses: the run's analysis per world (computed here when not given). The file appears
    atomically: it is written to a temporary name in the same directory and renamed over the target
    when complete.
    """
    t_start = time.perf_counter()
    path = Path(path)
    if path.is_dir() or path.suffix != ".rrd":
        path = path / RECORDING_NAME
    scn, L, G, T = _check(result, limits)
    if analyses is None:
        analyses = analyse_run(result, limits)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.{uuid.uuid4().hex[:8]}.tmp")

    ids_all = list(scn.ordered_ids())
    for world in result.worlds.values():
        ids_all += [v for v in world.tracks if v not in ids_all]
    t0, t1 = _span(result)
    box = _scene_box(result)

    # The same scenario and seed give the same recording id: a re-run replaces, not duplicates, in the viewer.
    rec = rr.RecordingStream(APPLICATION_ID, recording_id=str(uuid.uuid5(uuid.NAMESPACE_URL, f"{scn.name}/{scn.seed}")))
    try:
        # Wall-clock log_time would only add noise: everything here is on sim_time or static.
        rec.set_log_time_enabled(False)
        bp = blueprint(ids_all, worlds=[w for w in WORLDS if w in result.worlds] + [w for w in result.worlds if w not in WORLDS],
                       grid_spacing_m=L, scene_center_m=None if box is None else tuple(float(c) for c in box[0]),
                       scene_size_m=None if box is None else box[1])
        rec.save(tmp)
        # Active as well as default: a layout the user kept from another run (other aircraft ids)
        # must not hide this run's.
        rec.send_blueprint(bp, make_active=True, make_default=True)
        rec.send_recording_name(f"{scn.name} (seed {scn.seed})")
        rec.log("/world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        for w, world in result.worlds.items():
            an = analyses[w]
            # Colour index from the scenario order, so an aircraft has the same hue everywhere.
            ids = {v: i for i, v in enumerate(ids_all) if v in world.tracks or any(v in s.plans for s in world.steps)}
            for i, vid in enumerate(ids_all):
                tr = world.tracks.get(vid)
                if tr is not None:
                    _log_track(rec, w, vid, i, tr, L, an.H_m)
                    _log_series(rec, w, vid, i, tr)
            _log_plans(rec, w, world, ids)
            _log_goals(rec, w, world, scn, G, ids)
            _log_separation(rec, w, an.series, L, t0, t1)
            _log_disturbance(rec, w, an.disturbance, ids, t0, t1)
            _log_solve_work(rec, w, world, ids)
            _log_events(rec, w, world_events(an))
        rec.log("/summary", rr.TextDocument(_summary(scn, L, G, T, analyses), media_type=rr.MediaType.MARKDOWN), static=True)
        rec.flush()
        rec.disconnect()  # closes the file and writes the footer
        os.replace(tmp, path)
    except BaseException:
        try:
            rec.disconnect()
        finally:
            tmp.unlink(missing_ok=True)
        raise
    return {"seconds": time.perf_counter() - t_start, "bytes": path.stat().st_size, "path": str(path)}
