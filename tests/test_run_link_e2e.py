"""A real harness run over an impaired link: the tlog is read by mavlogdump (the real client), every
vehicle is in it, the counters show the losses, and `harness compare` reads the run."""
import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _mavlogdump():
    exe = shutil.which("mavlogdump.py")
    return [exe] if exe else [sys.executable, "-m", "pymavlink.tools.mavlogdump"]


@pytest.fixture(scope="module")
def lossy_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("lossy") / "run"
    p = subprocess.run([sys.executable, "-m", "harness.cli", "run", str(ROOT / "scenarios/headon2.yaml"), "--out", str(out),
                        "--quiet", "--set", "simulation.duration_s=40", "--set", "link.impairments.loss=0.3",
                        "--set", "link.impairments.latency_s=0.5", "--set", "outputs.plots=false"],
                       capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 0, p.stderr[-3000:]
    assert "jsbsim:" in p.stdout and "linear:" in p.stdout
    return out


def test_tlog_lists_every_vehicle_and_counters_show_losses(lossy_run):
    rep = json.loads((lossy_run / "report.json").read_text())
    link = rep["worlds"]["jsbsim"]["link"]
    down = link["vehicle_to_ground"]["total"]
    assert down["sent"] > 500
    assert 0.2 < down["lost"] / down["sent"] < 0.4  # 30 % loss, binomial spread
    assert link["vehicle_to_ground"]["total"]["latency_s"]["mean"] >= 0.5 - 1e-9
    p = subprocess.run([*_mavlogdump(), "--types", "GLOBAL_POSITION_INT", str(lossy_run / "link.tlog")],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    sysids = {int(s) for s in link["system_ids"]["aircraft"].values()}
    seen = set()
    for line in p.stdout.splitlines():
        if "GLOBAL_POSITION_INT" in line:
            seen.add(line)
    assert len(seen) > 50
    for sid in sysids:
        q = subprocess.run([*_mavlogdump(), "--types", "GLOBAL_POSITION_INT", "--source-system", str(sid),
                            str(lossy_run / "link.tlog")], capture_output=True, text=True)
        assert q.stdout.count("GLOBAL_POSITION_INT") > 20, sid


def test_compare_cli(lossy_run):
    p = subprocess.run([sys.executable, "-m", "harness.cli", "compare", str(lossy_run)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert "west-east" in p.stdout and "verdict" in p.stdout
    p2 = subprocess.run([sys.executable, "-m", "harness.cli", "compare", str(lossy_run), str(lossy_run)],
                        capture_output=True, text=True)
    assert p2.returncode == 0, p2.stderr
    row = next(line for line in p2.stdout.splitlines() if line.startswith("west-east"))
    assert row.split()[-1] in ("0.0", "-0.0")  # a run against itself differs by nothing
    p3 = subprocess.run([sys.executable, "-m", "harness.cli", "compare", str(lossy_run / "nope")], capture_output=True, text=True)
    assert p3.returncode == 2 and "no report.json" in p3.stderr


@pytest.fixture(scope="module")
def arrival_run(tmp_path_factory):
    """arrival4 in JSBSim with its consensus carried over a delayed link (0.2 s per hop)."""
    out = tmp_path_factory.mktemp("arrival") / "run"
    p = subprocess.run([sys.executable, "-m", "harness.cli", "run", str(ROOT / "scenarios/arrival4.yaml"), "--out", str(out),
                        "--quiet", "--world", "jsbsim", "--set", "link.impairments.latency_s=0.2", "--set", "outputs.plots=false",
                        "--set", "outputs.recording=false"],
                       capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 0, p.stderr[-3000:]
    return out


def test_arrival_consensus_travels_over_the_link(arrival_run):
    rep = json.loads((arrival_run / "report.json").read_text())
    w = rep["worlds"]["jsbsim"]
    coord = w["link"]["coordination"]
    ids = sorted(coord)
    assert ids == ["uav1", "uav2", "uav3", "uav4"]
    sent = sum(c["sent"] for c in coord.values())
    heard = sum(c["heard_by_ground"] for c in coord.values())
    received = sum(c["received_from_others"] for c in coord.values())
    # No loss: the ground hears every broadcast and routes it to the three others (the last ones are
    # still in flight, or reach aircraft that have arrived and left, when the run ends).
    assert sent > 200 and sent - len(ids) <= heard <= sent  # at most the last broadcast each in flight
    assert 0.95 < received / (3 * sent) <= 1.0
    # Over two 0.2-s hops the team still agreed: every aircraft arrived, within a second of each
    # other (uncoordinated, the same aircraft arrive ~47 s apart).
    arr = w["arrival"]
    assert arr["not_arrived"] == [] and arr["spread_s"] < 1.0
    # The ground station's own copy of the values: NAMED_VALUE_FLOAT ARR_T from every aircraft.
    sysids = w["link"]["system_ids"]["aircraft"]
    for aid, sid in sysids.items():
        q = subprocess.run([*_mavlogdump(), "--types", "NAMED_VALUE_FLOAT", "--source-system", str(sid),
                            str(arrival_run / "link.tlog")], capture_output=True, text=True)
        assert q.returncode == 0, q.stderr
        assert q.stdout.count("ARR_T") == coord[aid]["heard_by_ground"], aid
