"""A real third-party ground station on a --realtime run: MAVSDK (the native binding, ``pip install
'flight-harness[gcs]'``) connected to the live mirror of cross5 sees exactly the five aircraft,
identifies them, downloads their parameters and their missions (the plans they fly, checked against the
plans in the run's tlog), names their flight mode, finds them healthy, at home and with GPS, and sets
a rate, which takes effect (the run allows it: --mavlink-control, link.watcher.control) and is logged in the report."""
from __future__ import annotations

import json
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pymap3d
import pytest

import harness
from harness.link import codec
from harness.link import mavlink_dialect as mav2
from tests.link.test_link import tlog_packets

mavsdk = pytest.importorskip("mavsdk", reason="MAVSDK is not installed (pip install 'flight-harness[gcs]')")
from mavsdk.component_type import ComponentType  # noqa: E402
from mavsdk.mavsdk import Configuration, Mavsdk  # noqa: E402
from mavsdk.plugins.info import Info  # noqa: E402
from mavsdk.plugins.mission_raw import MissionRaw  # noqa: E402
from mavsdk.plugins.param import Param  # noqa: E402
from mavsdk.plugins.telemetry import FixType, FlightMode, LandedState, Telemetry  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
ORIGIN3 = (38.0, -98.0, 0.0)  # scenarios/cross5.yaml
ALT_MSL = 1000.0


def _free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _plans_in_tlog(path: Path, sysid: int) -> list:
    """Every plan aircraft ``sysid`` echoed (the plans it flew), from the run's tlog."""
    parser = mav2.MAVLink(None)
    asm = codec.PlanAssembler(str(sysid))
    plans = []
    for _, data in tlog_packets(path):
        if data[5] != sysid or (data[7] | data[8] << 8 | data[9] << 16) != mav2.MAVLINK_MSG_ID_HARNESS_PLAN_CHUNK:
            continue
        done = asm.add(parser.decode(bytearray(data)))
        if done is not None:
            plans.append(done[1])
    return plans


def _plugins(system) -> tuple:
    return Info(system), Param(system), Telemetry(system), MissionRaw(system)


def _query(plugins) -> dict:
    """What a ground station asks of each vehicle on connecting, through MAVSDK's plugins."""
    info, par, tel, mis = plugins
    params = par.get_all_params()
    return {
        "ident": info.get_identification(), "version": info.get_version(),
        "ints": {p.name: p.value for p in params.int_params}, "floats": {p.name: p.value for p in params.float_params},
        "mission": mis.download_mission(), "mode": tel.flight_mode(), "health_all_ok": tel.health_all_ok(),
        "home": tel.home(), "gps": tel.gps_info(), "raw_gps": tel.raw_gps(), "in_air": tel.in_air(),
        "landed": tel.landed_state(), "set_rate": tel.set_rate_position(10.0),
    }


@pytest.mark.slow
def test_mavsdk_reads_and_sets_what_a_ground_station_needs_on_a_realtime_cross5(tmp_path):
    port = _free_udp_port()
    m = Mavsdk(Configuration.create_with_component_type(ComponentType.GROUND_STATION))
    try:
        assert int(m.add_any_connection(f"udpin://127.0.0.1:{port}")) == 0
        run = subprocess.Popen(
            [sys.executable, "-m", "harness.cli", "run", "--exit-zero", str(ROOT / "scenarios/cross5.yaml"), "--world", "jsbsim",
             "--realtime", "--mavlink", f"udpout:127.0.0.1:{port}", "--quiet", "--out", str(tmp_path / "run"),
             "--set", "simulation.duration_s=40", "--mavlink-control",
             "--set", "outputs.recording=false", "--set", "outputs.plots=false"],
            cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        end = time.monotonic() + 90.0
        while len(m.get_systems()) < 5 and time.monotonic() < end and run.poll() is None:
            time.sleep(0.2)
        systems = sorted(m.get_systems(), key=lambda s: s.get_system_id())
        assert [s.get_system_id() for s in systems] == [1, 2, 3, 4, 5]  # the harness's GCS is not one
        plugins = {s.get_system_id(): _plugins(s) for s in systems}
        time.sleep(3.0)  # the plugins' own requests on connecting (version, home, rates) are answered meanwhile
        got = {sysid: _query(p) for sysid, p in plugins.items()}
        _, err = run.communicate(timeout=180)
        assert run.returncode == 0, err[-2000:]
    finally:
        m.destroy()
    major, minor, patch = (int(x) for x in harness.__version__.split(".")[:3] if x.isdigit())
    for sysid, g in got.items():
        assert g["ident"].legacy_uid == sysid
        assert (g["version"].flight_sw_major, g["version"].flight_sw_minor, g["version"].flight_sw_patch) == (major, minor, patch)
        assert g["ints"]["SYSID_THISMAV"] == sysid and g["ints"]["SYSID_MYGCS"] == 245
        assert np.isclose(g["floats"]["HRN_F_MAX"], 0.78) and g["floats"]["HRN_ALT"] == ALT_MSL
        assert len(g["ints"]) + len(g["floats"]) == 45
        assert g["mode"] == FlightMode.MISSION and g["health_all_ok"] is True
        assert (g["home"].latitude_deg, g["home"].longitude_deg) == pytest.approx(ORIGIN3[:2], abs=1e-7)
        assert g["gps"].fix_type == FixType.FIX_3D and abs(g["raw_gps"].absolute_altitude_m - ALT_MSL) < 30.0
        assert g["in_air"] is True and g["landed"] == LandedState.IN_AIR
        # the mission downloaded is one of the plans the aircraft flew, sample for sample
        items = g["mission"]
        assert items[0].seq == 0 and (items[0].x, items[0].y) == (380000000, -980000000)
        lat = np.array([i.x for i in items[1:]]) * 1e-7
        lon = np.array([i.y for i in items[1:]]) * 1e-7
        e, n, _ = pymap3d.geodetic2enu(lat, lon, ALT_MSL, *ORIGIN3)
        flown = [p for p in _plans_in_tlog(tmp_path / "run" / "link.tlog", sysid) if len(p.positions_m) == len(e)]
        assert min(np.abs(np.c_[e, n] - p.positions_m).max() for p in flown) < 0.05
    report = json.loads((tmp_path / "run" / "report.json").read_text())
    link = report["worlds"]["jsbsim"]["link"]
    w = link["watcher"]
    assert w["control"] and not w["reproducible"] and w["changes_accepted"] >= 5
    for aid in ("a1", "a2", "a3", "a4", "a5"):
        assert link["streams"][aid]["global_position_int_hz"] == 10.0  # MAVSDK's set_rate_position took effect
        assert any(c["what"] == "SET_MESSAGE_INTERVAL:GLOBAL_POSITION_INT" for c in w["aircraft"][aid]["changes"])
    assert link["mirror"]["routed_to_aircraft"] > 0
    print(json.dumps({"from_watcher": link["mirror"]["from_watcher"], "routed": link["mirror"]["routed_to_aircraft"],
                      "answered_a1": w["aircraft"]["a1"]["answered"], "refused": w["refused"]}, indent=1))
