"""A live ground station on the mirror of a --realtime run: telemetry keeps flowing while the planner
solves (the solve runs beside the loop), so MAVProxy never declares the link down."""
import csv
import io
import os
import shutil
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("mavproxy.py") is None, reason="mavproxy.py is not installed")
def test_mavproxy_never_sees_the_link_down_during_a_realtime_cross5(tmp_path):
    port = _free_udp_port()
    # each line MAVProxy prints, stamped with the wall clock it stamps its tlog with (unbuffered, so the
    # stamp is when it printed)
    lines: list[tuple[float, str]] = []
    mp = subprocess.Popen(["mavproxy.py", f"--master=udpin:127.0.0.1:{port}", "--daemon", "--non-interactive",
                           "--default-modules=", f"--state-basedir={tmp_path}", f"--logfile={tmp_path / 'mp.tlog'}"],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, cwd=tmp_path,
                          text=True, env={**os.environ, "MAVLINK20": "1", "PYTHONUNBUFFERED": "1"})
    reader = threading.Thread(target=lambda: [lines.append((time.time(), ln.rstrip("\n"))) for ln in mp.stdout],
                              daemon=True)
    reader.start()
    try:
        time.sleep(3.0)
        run = subprocess.run([sys.executable, "-m", "harness.cli", "run", "--exit-zero", str(ROOT / "scenarios/cross5.yaml"),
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
    reader.join(timeout=10)
    text = "\n".join(ln for _, ln in lines)
    # MAVProxy stamps its tlog with its own wall clock: positions of aircraft 1 never stop for 2 s
    dump = subprocess.run(["mavlogdump.py", "--types", "GLOBAL_POSITION_INT", "--source-system", "1", "--format", "csv",
                           str(tmp_path / "mp.tlog")], capture_output=True, text=True, timeout=60)
    rows = list(csv.DictReader(io.StringIO(dump.stdout)))
    t = [float(r["timestamp"]) for r in rows]
    assert len(t) > 40, dump.stdout[:500]
    gaps = [b - a for a, b in zip(t, t[1:])]
    assert max(gaps) < 2.0, max(gaps)
    # before the run MAVProxy has heard nothing yet ("link 1 down" while the harness imports and trims), and
    # after the last position the run is over (its report is being written): between the first vehicle
    # detected and the last position received, the link must never go down
    first = next((ts for ts, ln in lines if "Detected vehicle 1:1" in ln), None)
    assert first is not None, text
    during = [ln for ts, ln in lines if first <= ts <= t[-1]]
    assert not any("link 1 down" in ln for ln in during), text
