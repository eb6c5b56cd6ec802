"""The layout the rerun viewer opens a recording on (rerun-sdk 0.41 blueprint), stored in the .rrd as its
default blueprint by harness/outputs/recording/recorder.py."""
from __future__ import annotations

from collections.abc import Sequence
from types import MappingProxyType

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from harness.worlds import WORLDS

WORLD_LABELS = MappingProxyType({"linear": "linear twin", "jsbsim": "6-DOF"})
TIMELINE = "sim_time"


def entity(part: str) -> str:
    """An aircraft id as one entity-path part (ids may hold spaces or slashes)."""
    return rr.escape_entity_path_part(part)



def blueprint(aircraft: Sequence[str] = (), *, worlds: Sequence[str] = WORLDS, trail_s: float = 60.0,
              grid_spacing_m: float | None = None, scene_center_m: Sequence[float] | None = None,
              scene_size_m: float | None = None) -> rrb.Blueprint:
    """The layout the viewer opens on.

    Top: the worlds side by side in 3-D (a tab overlays them), seen obliquely from above. Bottom:
    the separation plots of both worlds with L, and the disturbance audit with its bound; further tabs
    hold per-aircraft plots (speed, altitude, attitude, controls of both worlds), planner solve times
    and the event log. aircraft: ids (for trails and per-aircraft tabs; without them those are left
    out). trail_s: trail length (s). grid_spacing_m: ground grid spacing (e.g. L). scene_center_m,
    scene_size_m: where to put the eye (ENU m); the viewer fits the scene when None.
    """
    trail = rrb.VisibleTimeRanges(timeline=TIMELINE, start=rrb.TimeRangeBoundary.cursor_relative(seconds=-float(trail_s)),
                                  end=rrb.TimeRangeBoundary.cursor_relative())
    eye = None
    if scene_center_m is not None and scene_size_m is not None:
        c = np.asarray(scene_center_m, dtype=float)
        s = float(scene_size_m)
        eye = rrb.EyeControls3D(kind="Orbital", position=c + np.array([0.0, -0.35 * s, 1.5 * s]), look_target=c, eye_up=[0.0, 0.0, 1.0])
    grid = rrb.LineGrid3D(visible=True, spacing=grid_spacing_m) if grid_spacing_m else None

    def space(origin: str, name: str, ws: Sequence[str]) -> rrb.Spatial3DView:
        return rrb.Spatial3DView(origin=origin, name=name, eye_controls=eye, line_grid=grid,
                                 overrides={f"/world/{w}/{entity(vid)}/trail": trail for w in ws for vid in aircraft} or None)

    # Plots open on the whole run. (Linking the axes, LinkToGlobal, makes the viewer ignore this
    # range and open on +-30 s about the cursor, in rerun 0.41.)
    whole = rrb.TimeAxis(link="Independent", view_range=rrb.TimeRange(start=rrb.TimeRangeBoundary.infinite(),
                                                                        end=rrb.TimeRangeBoundary.infinite()))

    def plot(**kw) -> rrb.TimeSeriesView:
        return rrb.TimeSeriesView(axis_x=whole, plot_legend=rrb.PlotLegend(visible=True), **kw)

    worlds = tuple(worlds)
    side = rrb.Horizontal(*[space(f"/world/{w}", WORLD_LABELS.get(w, w), [w]) for w in worlds], name="side by side")
    overlay = space("/world", "overlay", worlds)
    sep = [plot(origin=f"/plots/{w}/separation", name=f"separation {WORLD_LABELS.get(w, w)} (inf-norm, m)") for w in worlds]
    dist = plot(origin="/plots", name="disturbance audit |w|inf / F_w", contents=[f"+ /plots/{w}/disturbance/**" for w in worlds])
    per_aircraft = []
    for vid in aircraft:
        views = [plot(origin="/plots", name=f"{vid} {q}", contents=[f"+ /plots/{w}/{entity(vid)}/{q}" for w in worlds])
                 for q in ("speed_mps", "altitude_m", "attitude_deg", "controls_norm")]
        per_aircraft.append(rrb.Grid(*views, grid_columns=2, name=vid))
    planner = rrb.Horizontal(
        plot(origin="/plots", name="solver work per step", contents=[f"+ /plots/{w}/solve_work/**" for w in worlds]),
        rrb.TextLogView(origin="/events", name="events"),
        name="planner & events",
    )
    top = rrb.Tabs(side, overlay, rrb.TextDocumentView(origin="/summary", name="summary"), active_tab=0)
    bottom = rrb.Tabs(rrb.Horizontal(*sep, dist, name="separation & disturbance"), planner, *per_aircraft, active_tab=0)
    return rrb.Blueprint(rrb.Vertical(top, bottom, row_shares=[3, 2]),
                         rrb.BlueprintPanel(state="collapsed"), rrb.SelectionPanel(state="collapsed"),
                         rrb.TimePanel(timeline=TIMELINE, state="collapsed", play_state="paused"), collapse_panels=False)
