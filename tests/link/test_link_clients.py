"""The link with real clients: mavlogdump.py reads the tlog, MAVProxy watches the live mirror.

The aircraft are real JSBSim c172p flying trimmed straight and level; their states go through the link
and the positions mavlogdump prints must match them within the messages' quantisation.
"""
from __future__ import annotations

import csv
import io
import os
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pymap3d
import pytest

from aircraft.autopilot import DEFAULT_GAINS
from aircraft.profile import load_profile
from aircraft.state import AircraftState
from harness.link import DEFAULT_GCS_SYSTEM_ID, MavLinkNetwork, codec
from harness.link.gcs_params import Airframe
from harness.link.link_bench import straight_plan, straight_states
from harness.scenario.model import Link, Origin

ORIGIN = Origin(lat_deg=47.0, lon_deg=8.0, alt_m=400.0)
FT = 0.3048
KEY = "3c" * 32


def _mavlogdump(*args: str) -> str:
    exe = shutil.which("mavlogdump.py")
    cmd = [exe] if exe else [sys.executable, "-m", "pymavlink.tools.mavlogdump"]
    r = subprocess.run(cmd + list(args), capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr[-2000:]
    return r.stdout


class C172:
    """A real JSBSim c172p trimmed in level flight; state() gives the AircraftState the link encodes."""

    def __init__(self, east_m: float, north_m: float, alt_msl_m: float, heading_deg: float) -> None:
        import jsbsim

        jsbsim.set_logger(jsbsim.DefaultLogger(jsbsim.LogLevel.ERROR))
        self.fdm = f = jsbsim.FGFDMExec(None)
        f.set_debug_level(0)
        f.load_model("c172p")
        f.set_dt(1.0 / 120.0)
        lat, lon, _ = pymap3d.enu2geodetic(east_m, north_m, alt_msl_m - ORIGIN.alt_m, ORIGIN.lat_deg, ORIGIN.lon_deg, ORIGIN.alt_m)
        # Position first, speed last: a latitude set after the speed changes the airspeed JSBSim starts with
        # (90 kt became 101 kt).
        f["ic/lat-geod-deg"], f["ic/long-gc-deg"], f["ic/h-sl-ft"] = lat, lon, alt_msl_m / FT
        f["ic/terrain-elevation-ft"] = ORIGIN.alt_m / FT
        f["ic/psi-true-deg"] = heading_deg
        f["ic/vc-kts"] = 100.0
        f.run_ic()
        f["propulsion/set-running"] = -1
        f["simulation/do_simple_trim"] = 1

    def run_to(self, t_s: float) -> None:
        while self.fdm.get_sim_time() < t_s - 1e-9:
            self.fdm.run()

    def state(self) -> AircraftState:
        f = self.fdm
        lat, lon, alt = f["position/lat-geod-deg"], f["position/long-gc-deg"], f["position/h-sl-meters"]
        e, n, u = pymap3d.geodetic2enu(lat, lon, alt, ORIGIN.lat_deg, ORIGIN.lon_deg, ORIGIN.alt_m)
        vel = np.array([f["velocities/v-east-fps"], f["velocities/v-north-fps"], -f["velocities/v-down-fps"]]) * FT
        return AircraftState(
            f.get_sim_time(), lat, lon, alt, f["position/h-agl-ft"] * FT, np.array([e, n, u]), vel,
            f["attitude/phi-rad"], f["attitude/theta-rad"], f["attitude/psi-rad"], f["velocities/p-rad_sec"],
            f["velocities/q-rad_sec"], f["velocities/r-rad_sec"], f["velocities/vtrue-fps"] * FT,
            f["aero/alpha-rad"], f["fcs/throttle-pos-norm"], f["fcs/left-aileron-pos-norm"],
            f["fcs/elevator-pos-norm"], f["fcs/rudder-pos-norm"],
        )


def test_mavlogdump_reads_the_tlog_and_positions_match_jsbsim(tmp_path):
    ids = ["A1", "A2", "A3"]
    planes = [C172(-3000.0, 1500.0 * i, 1000.0 + 100 * i, 90.0 - 20 * i) for i in range(3)]
    net = MavLinkNetwork(Link(signing={"key_hex": KEY}, gcs_system_id=DEFAULT_GCS_SYSTEM_ID), ids, ORIGIN,
                         np.random.default_rng(0), tmp_path / "link.tlog")
    fed: dict[int, dict[int, AircraftState]] = {1: {}, 2: {}, 3: {}}
    dt = 1.0 / 40.0
    for k in range(int(12.0 / dt) + 1):
        t = k * dt
        for i, (a, p) in enumerate(zip(ids, planes)):
            p.run_to(t)
            s = p.state()
            fed[i + 1][codec.time_boot_ms(t)] = s
            net.vehicle_tick(t, a, s)
        net.advance(t)
        if k % 200 == 0:
            net.send_plans(t, {a: straight_plan(a, i, t) for i, a in enumerate(ids)})
    net.close()
    tlog = str(tmp_path / "link.tlog")

    for sysid in (1, 2, 3):
        out = _mavlogdump("--types", "GLOBAL_POSITION_INT", "--format", "csv", "--source-system", str(sysid), tlog)
        rows = list(csv.DictReader(io.StringIO(out)))
        assert len(rows) == 61  # 5 Hz for 12 s, both ends
        for r in rows:
            tb = int(r["GLOBAL_POSITION_INT.time_boot_ms"])
            s = fed[sysid][tb]
            assert abs(int(r["GLOBAL_POSITION_INT.lat"]) * 1e-7 - s.lat_deg) <= 0.5e-7 + 1e-12
            assert abs(int(r["GLOBAL_POSITION_INT.lon"]) * 1e-7 - s.lon_deg) <= 0.5e-7 + 1e-12
            assert abs(int(r["GLOBAL_POSITION_INT.alt"]) * 1e-3 - s.alt_msl_m) <= 0.5e-3 + 1e-9
            assert abs(int(r["GLOBAL_POSITION_INT.vx"]) * 1e-2 - s.vel_enu_mps[1]) <= 0.5e-2 + 1e-9
            assert abs(int(r["GLOBAL_POSITION_INT.vy"]) * 1e-2 - s.vel_enu_mps[0]) <= 0.5e-2 + 1e-9
            # The tlog stamp is simulated time on the fixed epoch (no latency here).
            assert float(r["timestamp"]) == pytest.approx(codec.SIM_EPOCH_UNIX_S + tb * 1e-3, abs=1e-6)
        out = _mavlogdump("--types", "LOCAL_POSITION_NED", "--format", "csv", "--source-system", str(sysid), tlog)
        for r in csv.DictReader(io.StringIO(out)):
            s = fed[sysid][int(r["LOCAL_POSITION_NED.time_boot_ms"])]
            assert float(r["LOCAL_POSITION_NED.x"]) == pytest.approx(s.pos_enu_m[1], abs=1e-3)
            assert float(r["LOCAL_POSITION_NED.y"]) == pytest.approx(s.pos_enu_m[0], abs=1e-3)
            assert float(r["LOCAL_POSITION_NED.z"]) == pytest.approx(-s.pos_enu_m[2], abs=1e-3)

    # Both directions are in the tlog: the ground's commands too (from the GCS system id).
    out = _mavlogdump("--show-source", tlog)
    gcs = {line.split(": ", 1)[1].split(" ", 1)[0] for line in out.splitlines()
           if f"srcSystem={DEFAULT_GCS_SYSTEM_ID} " in line}
    assert {"HEARTBEAT", "SET_POSITION_TARGET_LOCAL_NED"} <= gcs
    # Without the dialect (not installed: python -m harness.link.dialect install) the plan chunks are
    # shown raw, both ways; test_dialect_mavlogdump.py decodes them with it.
    assert sum(1 for line in out.splitlines() if "UNKNOWN_42950" in line) > 0
    assert "BAD_DATA" not in out


def test_mavlogdump_shows_corrupt_packets_as_bad_data(tmp_path):
    net = MavLinkNetwork(Link(impairments={"corrupt": 0.2}), ["A1"], ORIGIN, np.random.default_rng(3),
                         tmp_path / "link.tlog")
    times = np.arange(0, 401) * 0.025
    states = straight_states(ORIGIN, 0, times)
    for k, t in enumerate(times):
        net.vehicle_tick(float(t), "A1", states[k])
        net.advance(float(t))
    net.close()
    out = _mavlogdump(str(tmp_path / "link.tlog"))
    bad = sum(1 for line in out.splitlines() if "BAD_DATA" in line and "CRC" in line)
    assert bad == net.stats()["vehicle_to_ground"]["A1"]["crc_failures"] > 0


def _free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _wait_for(path: Path, text: str, timeout_s: float) -> bool:
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if path.exists() and text in path.read_text(errors="replace"):
            return True
        time.sleep(0.1)
    return False


def _start_mavproxy(tmp_path: Path, port: int, *extra: str) -> tuple[subprocess.Popen, Path]:
    out_path = tmp_path / "mavproxy.out"
    with open(out_path, "w") as out:
        proc = subprocess.Popen(
            ["mavproxy.py", f"--master=udpin:127.0.0.1:{port}", "--daemon", "--non-interactive",
             "--default-modules=", f"--state-basedir={tmp_path}", f"--logfile={tmp_path / 'mavproxy.tlog'}", *extra],
            stdout=out, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, cwd=tmp_path,
            env={**os.environ, "MAVLINK20": "1"},
        )
    return proc, out_path


def _stop(proc: subprocess.Popen) -> None:
    proc.terminate()
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


needs_mavproxy = pytest.mark.skipif(shutil.which("mavproxy.py") is None,
                                    reason="mavproxy.py is not installed (pip install --no-deps MAVProxy)")


@needs_mavproxy
@pytest.mark.slow
def test_mavproxy_sees_every_vehicle_on_the_live_mirror(tmp_path):
    ids = ["A1", "A2", "A3", "A4", "A5"]
    port = _free_udp_port()
    proc, out_path = _start_mavproxy(tmp_path, port)
    try:
        assert _wait_for(out_path, "Waiting for heartbeat", 30.0), out_path.read_text()
        net = MavLinkNetwork(Link(signing={"key_hex": KEY}, gcs_system_id=DEFAULT_GCS_SYSTEM_ID), ids, ORIGIN,
                             np.random.default_rng(0), None, mirror=f"udpout:127.0.0.1:{port}", realtime=True)
        times = np.arange(0, 81) * 0.025  # 2 s, paced to the wall clock (the pacing: test_link_pacing.py)
        states = [straight_states(ORIGIN, i, times) for i in range(len(ids))]
        for k, t in enumerate(times):
            for i, a in enumerate(ids):
                net.vehicle_tick(float(t), a, states[i][k])
            net.advance(float(t))
            if k == 40:
                net.send_plans(float(t), {a: straight_plan(a, i, float(t)) for i, a in enumerate(ids)})
        net.close()
        assert net.stats()["mirror"]["datagrams"] > 0
        for sysid in range(1, len(ids) + 1):
            assert _wait_for(out_path, f"Detected vehicle {sysid}:1", 15.0), out_path.read_text()
        assert _wait_for(out_path, "AUTO", 10.0), out_path.read_text()  # the mode after the plan arrived
        # The mirror reads what MAVProxy sends back (its own heartbeat) and routes it to the watcher ports,
        # which reject it: the link is signed and MAVProxy has no key.
        s = net.stats()
        assert s["mirror"]["from_watcher"].get("HEARTBEAT", 0) >= 1 and s["mirror"]["routed_to_aircraft"] >= 1
        assert s["watcher"]["aircraft"]["A1"]["rx"]["rejected_unsigned"] >= 1
        assert s["watcher"]["aircraft"]["A1"]["received"] == {}
    finally:
        _stop(proc)
    # MAVProxy's own tlog has every vehicle's heartbeat and position.
    mp_tlog = tmp_path / "mavproxy.tlog"
    assert mp_tlog.exists()
    for sysid in range(1, len(ids) + 1):
        out = _mavlogdump("--types", "HEARTBEAT,GLOBAL_POSITION_INT,ATTITUDE", "--source-system", str(sysid), str(mp_tlog))
        for t in ("HEARTBEAT", "GLOBAL_POSITION_INT", "ATTITUDE"):
            assert t in out, f"system {sysid}: no {t} in MAVProxy's tlog"


@needs_mavproxy
@pytest.mark.slow
def test_mavproxy_downloads_the_parameters_and_with_control_sets_the_stream_rates(tmp_path):
    """MAVProxy (its param module on) downloads each aircraft's parameters and requests its streamrate
    (4 Hz, REQUEST_DATA_STREAM) after it detects a vehicle; with link.watcher.control the aircraft obey
    it on their main channel too, and each change is logged."""
    ids = ["A1", "A2"]
    port = _free_udp_port()
    proc, out_path = _start_mavproxy(tmp_path, port, "--default-modules=param")
    try:
        assert _wait_for(out_path, "Waiting for heartbeat", 30.0), out_path.read_text()
        prof = load_profile("c172p")
        net = MavLinkNetwork(Link(watcher={"control": True}), ids, ORIGIN, np.random.default_rng(0), None,
                             mirror=f"udpout:127.0.0.1:{port}", realtime=True,
                             airframes={a: Airframe(prof, DEFAULT_GAINS, 1000.0) for a in ids})
        times = np.arange(0, 19 * 40 + 1) * 0.025  # 19 s, paced to the wall clock
        states = [straight_states(ORIGIN, i, times) for i in range(len(ids))]
        for k, t in enumerate(times):
            for i, a in enumerate(ids):
                net.vehicle_tick(float(t), a, states[i][k])
            net.advance(float(t))
            if all(net.vehicle_rates(a)["global_position_int_hz"] == 4.0 for a in ids) and \
                    net._vehicles[0].port.answered.get("PARAM_VALUE", 0) >= 45:
                break
        net.close()
        s = net.stats()
        assert s["mirror"]["from_watcher"].get("REQUEST_DATA_STREAM", 0) >= 1, (s["mirror"], out_path.read_text())
        for a in ids:
            r = net.vehicle_rates(a)
            assert (r["sys_status_hz"], r["global_position_int_hz"], r["attitude_hz"], r["vfr_hud_hz"]) == (4.0,) * 4
            assert r["heartbeat_hz"] == 1.0  # in no stream group, as on ArduPilot
            port_ = s["watcher"]["aircraft"][a]
            assert port_["rates"]["gps_raw_int_hz"] == 4.0  # the watcher port's EXTENDED_STATUS group too
            # MAVProxy repeats its request until it sees the rates; every change logged is that one request
            assert {c["what"] for c in port_["changes"]} == {"REQUEST_DATA_STREAM:MAV_DATA_STREAM_ALL"}
        # MAVProxy's param module downloads the parameters of its target system (1): the whole set
        assert s["watcher"]["aircraft"]["A1"]["answered"]["PARAM_VALUE"] >= 45
        assert not s["watcher"]["reproducible"]
        assert s["ground_to_vehicle"]["total"]["rejected_sysid"] == 0
        assert _wait_for(out_path, "Received 45 parameters", 10.0), out_path.read_text()
    finally:
        _stop(proc)
    assert "SYSID_THISMAV" in (tmp_path / "mav.parm").read_text()
