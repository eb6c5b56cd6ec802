"""The rerun recording: built from three real JSBSim c172p flying straight for 20 s (the 6-DOF world)
and an analytic double-integrator twin (the linear world), written with write_recording, checked
with the `rerun rrd verify` CLI and read back with rerun.chunk.RrdReader."""
from __future__ import annotations

import io
import math
import shutil
import subprocess
from collections import defaultdict
from pathlib import Path

import numpy as np
import pymap3d
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from rerun.chunk import RrdReader

from harness.analysis.separation import pair_series
from harness.outputs.recording.recorder import RecordingError, attitude_quaternions, blueprint, write_recording
from harness.outputs.view import has_display, view
from harness.scenario.model import parse
from harness.sim.results import Event, PlannerStep, RunResult, Track, WorldResult
from planners.contract import Plan, SolveStats, VehicleLimits

ORIGIN = (47.0, 8.0, 400.0)  # lat, lon (deg), ground elevation (m MSL)
ALT_M = 1000.0  # assigned altitude, m MSL
FT = 0.3048
KT = 1852.0 / 3600.0
T_S = 5.0
TRUTH_HZ = 10.0
FDM_HZ = 120.0
DURATION_S = 20.0
HORIZON = 6
L_M = 500.0
# id, start (x, y) m, heading deg: A1 and A2 close head-on 300 m apart laterally (inside L), A3 crosses later.
FLEET = [("A1", (-1000.0, 0.0), 90.0), ("A2", (1000.0, 300.0), 270.0), ("A3", (0.0, -2500.0), 0.0)]


def _scenario():
    return parse({
        "name": "rec-test", "seed": 3,
        "origin": {"lat_deg": ORIGIN[0], "lon_deg": ORIGIN[1], "alt_m": ORIGIN[2]},
        "aircraft": [{"id": vid, "start": {"x_m": x, "y_m": y}, "heading_deg": h, "altitude_m": ALT_M,
                      "goal": {"x_m": -x, "y_m": -y},
                      "goal_changes": [{"t_s": 10.0, "x_m": 500.0, "y_m": 3000.0}] if vid == "A3" else []}
                     for vid, (x, y), h in FLEET],
        "planner": {"T_s": T_S, "horizon": HORIZON, "separation_L_m": L_M, "goal_tolerance_m": 300.0},
        "simulation": {"duration_s": DURATION_S, "truth_hz": TRUTH_HZ, "fdm_hz": FDM_HZ},
    })


def _fly_jsbsim() -> dict[str, Track]:
    """Three trimmed c172p flying straight and level, sampled at TRUTH_HZ (ENU about ORIGIN)."""
    import jsbsim

    jsbsim.set_logger(jsbsim.DefaultLogger(jsbsim.LogLevel.ERROR))
    fdms = {}
    for vid, (x, y), hdg in FLEET:
        lat, lon, _ = pymap3d.enu2geodetic(x, y, ALT_M - ORIGIN[2], *ORIGIN)
        f = jsbsim.FGFDMExec(None)
        f.set_debug_level(0)  # with the logger above: no banner, no mass and trim reports
        f.load_model("c172p")
        f.set_dt(1.0 / FDM_HZ)
        # Position first, speed last: setting the position after vc-kts changes the airspeed.
        f["ic/lat-geod-deg"] = lat
        f["ic/long-gc-deg"] = lon
        f["ic/h-sl-ft"] = ALT_M / FT
        f["ic/psi-true-deg"] = hdg
        f["ic/vc-kts"] = 100.0
        f.run_ic()
        f["propulsion/set-running"] = -1
        f["simulation/do_simple_trim"] = 1
        fdms[vid] = f
    n = int(round(DURATION_S * TRUTH_HZ)) + 1
    every = int(round(FDM_HZ / TRUTH_HZ))
    rows = defaultdict(list)
    for k in range(n):
        for vid, f in fdms.items():
            e, nn, u = pymap3d.geodetic2enu(f["position/lat-geod-deg"], f["position/long-gc-deg"],
                                            f["position/h-sl-meters"], *ORIGIN)
            rows[vid].append([k / TRUTH_HZ, e, nn, u,
                              f["velocities/v-east-fps"] * FT, f["velocities/v-north-fps"] * FT, -f["velocities/v-down-fps"] * FT,
                              f["attitude/phi-rad"], f["attitude/theta-rad"], f["attitude/psi-rad"],
                              f["velocities/vtrue-fps"] * FT, f["fcs/throttle-cmd-norm"], f["fcs/aileron-cmd-norm"],
                              f["fcs/elevator-cmd-norm"], f["fcs/rudder-cmd-norm"]])
        if k < n - 1:
            for f in fdms.values():
                for _ in range(every):
                    f.run()
    tracks = {}
    for vid, r in rows.items():
        a = np.array(r)
        tracks[vid] = Track(t_s=a[:, 0], pos_m=a[:, 1:4], vel_mps=a[:, 4:7], active=np.ones(len(a), bool),
                            att_rad=a[:, 7:10],
                            channels={"airspeed_mps": a[:, 10], "throttle_norm": a[:, 11], "aileron_norm": a[:, 12],
                                      "elevator_norm": a[:, 13], "rudder_norm": a[:, 14],
                                      "bank_cmd_rad": np.zeros(len(a))})
    return tracks


def _linear_twin() -> dict[str, Track]:
    """Constant-velocity double integrators at 50 m/s on the same headings; A3 leaves the problem at 15 s."""
    t = np.arange(int(round(DURATION_S * TRUTH_HZ)) + 1) / TRUTH_HZ
    tracks = {}
    for vid, (x, y), hdg in FLEET:
        v = 50.0 * np.array([math.sin(math.radians(hdg)), math.cos(math.radians(hdg)), 0.0])
        pos = np.array([x, y, ALT_M - ORIGIN[2]]) + np.outer(t, v)
        tracks[vid] = Track(t_s=t, pos_m=pos, vel_mps=np.tile(v, (t.size, 1)),
                            active=(t < 15.0) if vid == "A3" else np.ones(t.size, bool))
    return tracks


def _steps(tracks: dict[str, Track]) -> list[PlannerStep]:
    """A planner step every T_S: straight-line plans from the truth state; one timeout, one fallback."""
    steps = []
    for k in range(int(DURATION_S / T_S)):
        tk = k * T_S
        j = int(round(tk * TRUTH_HZ))
        plans, stats = {}, []
        for vid, tr in tracks.items():
            if not tr.active[j]:
                continue
            p0, v0 = tr.pos_m[j, :2], tr.vel_mps[j, :2]
            tau = np.arange(HORIZON + 1)[:, None] * T_S
            plans[vid] = Plan(vehicle=vid, t0_s=tk, dt_s=T_S, positions_m=p0 + v0 * tau,
                              velocities_mps=np.tile(v0, (HORIZON + 1, 1)), accels_mps2=np.zeros((HORIZON, 2)))
            status = "Time limit reached" if (k, vid) == (2, "A2") else "optimal"
            stats.append(SolveStats(vehicle=vid, step=k, time_s=0.01 * (k + 1), status=status,
                                    fallback=(k, vid) == (3, "A1"), timed_out=(k, vid) == (2, "A2"), work=100 * (k + 1)))
        states = {v: np.r_[tracks[v].pos_m[j, :2], tracks[v].vel_mps[j, :2]] for v in plans}
        steps.append(PlannerStep(k=k, t_s=tk, states=states, plans=plans, stats=stats, truth=dict(states),
                                 active=tuple(plans)))
    return steps


def _loop_events() -> list[Event]:
    """What the loop logs for the steps above (harness/sim/loop.py writes these kinds)."""
    return [Event(2 * T_S, "timeout", "A2", "A2: sub-problem stopped on its solve budget"),
            Event(3 * T_S, "fallback", "A1", "A1 flew its candidate"),
            Event(10.0, "goal_change", "A1", "goal of A1 moved")]


@pytest.fixture(scope="module")
def run_result():
    jsb = _fly_jsbsim()
    lin = _linear_twin()
    worlds = {
        "linear": WorldResult(world="linear", tracks=lin, steps=_steps(lin), events=_loop_events()),
        "jsbsim": WorldResult(world="jsbsim", tracks=jsb, steps=_steps(jsb),
                              events=_loop_events() + [Event(12.0, "link_loss", "A2", "A2: 9 packets lost in 2 s")]),
    }
    limits = {vid: VehicleLimits(v_max_mps=70.0, f_max_mps2=3.0, f_w_mps2=0.3, v_min_mps=35.0) for vid, _, _ in FLEET}
    return RunResult(scenario=_scenario(), worlds=worlds), limits


@pytest.fixture(scope="module")
def recording(run_result, tmp_path_factory):
    result, limits = run_result
    d = tmp_path_factory.mktemp("run")
    info = write_recording(result, d, limits)
    return d / "recording.rrd", info


def _verify(path: Path) -> subprocess.CompletedProcess:
    exe = shutil.which("rerun")
    assert exe, "the rerun CLI (from rerun-sdk) is not on PATH"
    return subprocess.run([exe, "rrd", "verify", str(path)], capture_output=True, text=True, timeout=120)


def _chunks(path: Path):
    """entity path -> (temporal rows, timelines seen, list of record batches)."""
    rows: dict[str, int] = defaultdict(int)
    timelines: set[str] = set()
    batches = defaultdict(list)
    for c in RrdReader(path).stream():
        if not c.is_static:
            rows[c.entity_path] += c.num_rows
            timelines.update(c.timeline_names)
        batches[c.entity_path].append(c.to_record_batch())
    return rows, timelines, batches


def test_recording_verifies_and_is_atomic(recording):
    path, info = recording
    assert path.is_file()
    assert info["bytes"] == path.stat().st_size > 0
    assert info["seconds"] >= 0.0
    proc = _verify(path)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    # The temporary file was renamed into place: nothing else is left in the run directory.
    assert sorted(p.name for p in path.parent.iterdir()) == ["recording.rrd"]


def test_truncated_recording_fails_verify(recording, tmp_path):
    path, _ = recording
    data = path.read_bytes()
    cut = tmp_path / "cut.rrd"
    cut.write_bytes(data[: int(len(data) * 0.6)])
    assert _verify(cut).returncode != 0


def test_every_aircraft_in_both_worlds(recording, run_result):
    path, _ = recording
    result, _ = run_result
    rows, timelines, _ = _chunks(path)
    # sim_time only: no wall-clock log_time noise.
    assert timelines == {"sim_time"}
    for w, world in result.worlds.items():
        for vid, tr in world.tracks.items():
            n = tr.t_s.size
            for leaf in ("trail", "frame", "frame/body"):
                assert rows[f"/world/{w}/{vid}/{leaf}"] == n, (w, vid, leaf)
            # One plan row per planner step (empty where the aircraft got none).
            assert rows[f"/world/{w}/{vid}/plan"] == len(world.steps)
            assert rows[f"/world/{w}/{vid}/goal"] >= 1
            assert rows[f"/world/{w}/{vid}/frame/exclusion"] >= 1
            for q in ("speed_mps", "altitude_m"):
                assert rows[f"/plots/{w}/{vid}/{q}"] == n
            if w == "jsbsim":
                assert rows[f"/plots/{w}/{vid}/attitude_deg"] == n
                assert rows[f"/plots/{w}/{vid}/controls_norm"] == n
    # A3 leaves the linear problem at 15 s: its exclusion box has a row to show it, then one to hide it.
    assert rows["/world/linear/A3/frame/exclusion"] == 2
    assert rows["/world/linear/A1/frame/exclusion"] == 1


def test_separation_series_have_the_expected_samples(recording, run_result):
    path, _ = recording
    result, _ = run_result
    rows, _, batches = _chunks(path)
    for w, world in result.worlds.items():
        series = pair_series(world)
        assert len(series) == 3
        for (a, b), s in series.items():
            ent = f"/plots/{w}/separation/{a}-{b}"
            assert rows[ent] == int(s["active"].sum()), ent
            # The values are the inf-norm separations themselves, in order.
            vals = np.concatenate([np.array(rb.column("Scalars:scalars").to_pylist(), dtype=float).ravel()
                                   for rb in batches[ent] if "Scalars:scalars" in rb.schema.names])
            np.testing.assert_allclose(vals, s["sep_inf_m"][s["active"]], rtol=1e-9)
        assert rows[f"/plots/{w}/separation/L"] == 2
        assert rows[f"/plots/{w}/disturbance/bound"] == 2
        for vid in world.tracks:
            assert rows[f"/plots/{w}/disturbance/{vid}"] >= 1
        assert rows[f"/plots/{w}/solve_work/step"] == len(world.steps)
        assert not any(e.startswith(f"/plots/{w}/solve_time") for e in rows)  # no wall clock in the recording
    # A3 left the linear problem at 15 s: its pairs have only the samples before.
    assert rows["/plots/linear/separation/A1-A3"] == 150


def test_event_log(recording):
    path, _ = recording
    _, _, batches = _chunks(path)
    texts = {w: [t for rb in batches[f"/events/{w}"] if "TextLog:text" in rb.schema.names
                 for t in rb.column("TextLog:text").to_pylist()] for w in ("linear", "jsbsim")}
    joined = {w: "\n".join(str(x) for x in v) for w, v in texts.items()}
    for w in ("linear", "jsbsim"):
        # A1 and A2 pass 300 m apart laterally, inside L = 500 m, in both worlds.
        assert "A1-A2: separation lost" in joined[w]
        assert "timeout" in joined[w] and "fallback" in joined[w] and "goal_change" in joined[w]
    assert "link_loss" in joined["jsbsim"] and "link_loss" not in joined["linear"]


def test_blueprint_is_stored_with_the_recording(recording):
    path, _ = recording
    reader = RrdReader(path)
    assert len(reader.recordings()) == 1
    bps = reader.blueprints()
    assert len(bps) == 1
    names = set()
    for c in reader.stream(store=bps[0]):
        rb = c.to_record_batch()
        for col in rb.schema.names:
            if col.endswith(":display_name") or col.endswith("name"):
                names.update(str(x) for x in rb.column(col).to_pylist())
    text = " ".join(names)
    assert "separation 6-DOF" in text and "separation linear twin" in text and "disturbance audit" in text


def test_blueprint_builds_without_aircraft():
    import rerun.blueprint as rrb

    assert isinstance(blueprint(), rrb.Blueprint)
    assert isinstance(blueprint(["A 1", "B/2"], grid_spacing_m=500.0, scene_center_m=[0, 0, 600], scene_size_m=5000.0),
                      rrb.Blueprint)


def test_missing_limits_is_a_clear_error(run_result, tmp_path):
    result, limits = run_result
    partial = {k: v for k, v in limits.items() if k != "A2"}
    with pytest.raises(RecordingError, match="no VehicleLimits for A2"):
        write_recording(result, tmp_path, partial)
    assert list(tmp_path.iterdir()) == []


def test_failed_write_keeps_the_previous_recording(run_result, tmp_path):
    result, limits = run_result
    write_recording(result, tmp_path, limits)
    before = (tmp_path / "recording.rrd").read_bytes()
    # A plan made well and then broken (an odd number of coordinates) fails half-way through the write.
    lin = result.worlds["linear"]
    broken = Plan("A1", 19.0, T_S, np.zeros((2, 2)), np.zeros((2, 2)), np.zeros((1, 2)))
    broken.positions_m = np.zeros(3)
    bad_step = PlannerStep(k=99, t_s=19.0, states={}, stats=[], plans={"A1": broken})
    bad = RunResult(scenario=result.scenario, worlds={
        "linear": WorldResult(world="linear", tracks=lin.tracks, steps=lin.steps + [bad_step]),
        "jsbsim": result.worlds["jsbsim"]})
    with pytest.raises(ValueError):
        write_recording(bad, tmp_path, limits)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["recording.rrd"]
    assert (tmp_path / "recording.rrd").read_bytes() == before


def test_bad_track_shape_is_a_clear_error(run_result, tmp_path):
    result, limits = run_result
    tr = result.worlds["jsbsim"].tracks["A1"]
    broken = Track(t_s=tr.t_s, pos_m=tr.pos_m[:, :2], vel_mps=tr.vel_mps, active=tr.active)
    bad = RunResult(scenario=result.scenario, worlds={"jsbsim": WorldResult(world="jsbsim", tracks={"A1": broken}, steps=[])})
    with pytest.raises(RecordingError, match="'A1': pos_m and vel_mps must be"):
        write_recording(bad, tmp_path, limits)


@settings(max_examples=200, deadline=None)
@given(roll=st.floats(-1.5, 1.5), pitch=st.floats(-1.4, 1.4), heading=st.floats(-math.pi, 2 * math.pi))
def test_attitude_quaternion_points_the_nose_and_drops_the_right_wing(roll, pitch, heading):
    from scipy.spatial.transform import Rotation

    q = attitude_quaternions(np.array([[roll, pitch, heading]]))
    assert np.isclose(np.linalg.norm(q), 1.0)
    R = Rotation.from_quat(q[0]).as_matrix()
    nose = R @ [1.0, 0.0, 0.0]  # body x forward, in ENU
    # Heading clockwise from north: east = sin, north = cos; pitch up = nose up.
    np.testing.assert_allclose(nose, [math.sin(heading) * math.cos(pitch), math.cos(heading) * math.cos(pitch),
                                      math.sin(pitch)], atol=1e-9)
    right_wing = R @ [0.0, -1.0, 0.0]  # body -y (left is +y)
    # Positive roll lowers the right wing: its up component is -sin(roll) cos(pitch).
    assert math.isclose(right_wing[2], -math.sin(roll) * math.cos(pitch), abs_tol=1e-9)


def test_view_missing_recording_is_one_line_error(tmp_path):
    err = io.StringIO()
    assert view(str(tmp_path / "nope"), err=err) == 2
    msg = err.getvalue()
    assert msg.count("\n") == 1 and "no recording" in msg


def test_view_without_display_prints_the_command(recording):
    path, _ = recording
    out = io.StringIO()
    assert view(str(path.parent), env={}, out=out) == 0
    text = out.getvalue()
    assert "rerun" in text and str(path.resolve()) in text
    assert view(str(path), env={}, out=io.StringIO()) == 0  # the .rrd itself is accepted too


def test_has_display():
    assert not has_display({}, "linux")
    assert has_display({"DISPLAY": ":0"}, "linux")
    assert has_display({"WAYLAND_DISPLAY": "wayland-0"}, "linux")
    assert has_display({}, "darwin")


def test_summary_carries_each_world_s_verdict(recording, run_result):
    """The recording's /summary shows the verdict and explanation of the run's analysis."""
    from harness.analysis.world_analysis import analyse_run

    path, _ = recording
    result, limits = run_result
    _, _, batches = _chunks(path)
    text = " ".join(str(t) for rb in batches["/summary"] if "TextDocument:text" in rb.schema.names
                    for t in rb.column("TextDocument:text").to_pylist())
    for w, an in analyse_run(result, limits).items():
        assert f"`{an.verdict.verdict}`" in text, w
        assert an.verdict.explanation[0] in text
