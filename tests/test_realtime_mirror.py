"""A live ground station on the mirror of a --realtime run: telemetry keeps flowing while the planner
solves (the solve runs beside the loop), so MAVProxy never declares the link down."""
import csv
import io
import os
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("mavproxy.py") is None, reason="mavproxy.py is not installed")
def test_mavproxy_never_sees_the_link_down_during_a_realtime_cross5(tmp_path):
    port = _free_udp_port()
    out_path = tmp_path / "mavproxy.out"
    with open(out_path, "w") as out:
        mp = subprocess.Popen(["mavproxy.py", f"--master=udpin:127.0.0.1:{port}", "--daemon", "--non-interactive",
                               "--default-modules=", f"--state-basedir={tmp_path}", f"--logfile={tmp_path / 'mp.tlog'}"],
                              stdout=out, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, cwd=tmp_path,
                              env={**os.environ, "MAVLINK20": "1"})
    try:
        time.sleep(3.0)
        run = subprocess.run([sys.executable, "-m", "harness.cli", "run", str(ROOT / "scenarios/cross5.yaml"),
                              "--world", "jsbsim", "--realtime", "--mavlink", f"udpout:127.0.0.1:{port}", "--quiet",
                              "--out", str(tmp_path / "run"), "--set", "simulation.duration_s=15",
                              "--set", "outputs.recording=false", "--set", "outputs.plots=false"],
                             capture_output=True, text=True, cwd=ROOT, timeout=300)
        assert run.returncode == 0, run.stderr[-2000:]
        time.sleep(1.0)
    finally:
        mp.terminate()
        try:
            mp.wait(timeout=10)
        except subprocess.TimeoutExpired:
            mp.kill()
    text = out_path.read_text(errors="replace")
    assert "Detected vehicle 1:1" in text, text
    # before the run starts MAVProxy has heard nothing yet ("link 1 down" while the harness imports and
    # trims); once the aircraft are talking, the link must never go down
    assert "link 1 down" not in text.split("Detected vehicle 1:1", 1)[1], text
    # MAVProxy stamps its tlog with its own wall clock: positions of aircraft 1 never stop for 2 s
    dump = subprocess.run(["mavlogdump.py", "--types", "GLOBAL_POSITION_INT", "--source-system", "1", "--format", "csv",
                           str(tmp_path / "mp.tlog")], capture_output=True, text=True, timeout=60)
    rows = list(csv.DictReader(io.StringIO(dump.stdout)))
    t = [float(r["timestamp"]) for r in rows]
    assert len(t) > 40, dump.stdout[:500]
    gaps = [b - a for a, b in zip(t, t[1:])]
    assert max(gaps) < 2.0, max(gaps)
