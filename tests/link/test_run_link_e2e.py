"""A real harness run over an impaired link, checked against expectations that do not come from the
harness's own counters: the configured rate, loss and latency as they show in the tlog's bytes (read by
mavlogdump.py, the real client), and separation minima recomputed from each world's truth.csv.
`harness compare` is checked on two runs that differ, never on a run against itself."""
import csv
import io
import json
import math
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
EPOCH_S = 1_735_689_600  # the tlog's fixed epoch for simulated time 0 (codec.SIM_EPOCH_UNIX_S)
LOSS, LATENCY_S, FIX_HZ, DURATION_S = 0.3, 0.5, 5.0, 40.0

pytestmark = pytest.mark.slow


def _mavlogdump():
    exe = shutil.which("mavlogdump.py")
    return [exe] if exe else [sys.executable, "-m", "pymavlink.tools.mavlogdump"]


def _run(out: Path, *sets: str, world: str | None = None) -> Path:
    cmd = [sys.executable, "-m", "harness.cli", "run", "--exit-zero", str(ROOT / "scenarios/headon2.yaml"), "--out", str(out), "--quiet",
           "--set", f"simulation.duration_s={DURATION_S:g}", "--set", "outputs.plots=false"]
    for s in sets:
        cmd += ["--set", s]
    if world:
        cmd += ["--world", world]
    p = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 0, p.stderr[-3000:]
    return out


@pytest.fixture(scope="module")
def lossy_run(tmp_path_factory):
    return _run(tmp_path_factory.mktemp("lossy") / "run", f"link.impairments.loss={LOSS}",
                f"link.impairments.latency_s={LATENCY_S}")


@pytest.fixture(scope="module")
def clean_run(tmp_path_factory):
    return _run(tmp_path_factory.mktemp("clean") / "run", world="jsbsim")


def _fixes(run: Path, sysid: int) -> list[tuple[float, float]]:
    """(tlog stamp - epoch, time_boot_ms / 1000) of every GLOBAL_POSITION_INT the ground got from sysid."""
    q = subprocess.run([*_mavlogdump(), "--types", "GLOBAL_POSITION_INT", "--format", "csv", "--source-system",
                        str(sysid), str(run / "link.tlog")], capture_output=True, text=True)
    assert q.returncode == 0, q.stderr
    return [(float(r["timestamp"]) - EPOCH_S, int(r["GLOBAL_POSITION_INT.time_boot_ms"]) * 1e-3)
            for r in csv.DictReader(io.StringIO(q.stdout))]


def _packets_by_source(show_source: str) -> dict[int, int]:
    """Packets per source system in ``mavlogdump.py --show-source`` output. Without the dialect the plan
    chunks print as UNKNOWN_42950 with their raw bytes (byte 5 is the source system) instead."""
    out: dict[int, int] = {}
    for line in show_source.splitlines():
        m = re.search(r"UNKNOWN_\d+ \{data:\['fd', '[0-9a-f]+', '[0-9a-f]+', '[0-9a-f]+', '[0-9a-f]+', '([0-9a-f]+)'", line)
        if m is not None:
            sysid = int(m.group(1), 16)  # its srcSystem is shown as 0: pymavlink did not parse the header
        else:
            m = re.search(r" srcSystem=(\d+) ", line)
            if m is None:
                continue
            sysid = int(m.group(1))
        out[sysid] = out.get(sysid, 0) + 1
    return out


def test_the_tlog_shows_the_configured_rate_loss_and_latency(lossy_run):
    rep = json.loads((lossy_run / "report.json").read_text())
    link = rep["worlds"]["jsbsim"]["link"]
    t_end = rep["worlds"]["jsbsim"]["sim_time_s"]
    q = subprocess.run([*_mavlogdump(), "--show-source", str(lossy_run / "link.tlog")], capture_output=True, text=True)
    assert q.returncode == 0 and "BAD_DATA" not in q.stdout
    shown = _packets_by_source(q.stdout)
    for aid, sysid in link["system_ids"]["aircraft"].items():
        fixes = _fixes(lossy_run, sysid)
        # Every fix reached the ground exactly the configured latency after the aircraft sent it.
        assert max(abs(stamp - sent - LATENCY_S) for stamp, sent in fixes) < 1e-5
        # The aircraft sent one every 1/FIX_HZ s; those due to land by the end could be received.
        sent_times = {round(k / FIX_HZ, 3) for k in range(int(math.floor((t_end - LATENCY_S) * FIX_HZ)) + 1)}
        got = {round(sent, 3) for _, sent in fixes}
        assert got <= sent_times and len(got) == len(fixes)  # on the 5 Hz grid, none twice
        n = len(sent_times)
        lost = n - len(got)
        assert abs(lost - LOSS * n) < 5 * math.sqrt(n * LOSS * (1 - LOSS)), (aid, lost, n)  # binomial, 5 sd
        # The report's receiver counts are the tlog's: every packet the ground accepted is in it.
        assert shown.get(sysid, 0) == link["vehicle_to_ground"][aid]["received"]


def _sample_minima(truth_csv: Path) -> dict[tuple[str, str], float]:
    """Per pair, the minimum over common samples of the horizontal inf-norm distance (m)."""
    by_t: dict[str, dict[str, tuple[float, float]]] = {}
    for r in csv.DictReader(truth_csv.open()):
        by_t.setdefault(r["t_s"], {})[r["aircraft"]] = (float(r["x_m"]), float(r["y_m"]))
    out: dict[tuple[str, str], float] = {}
    for pos in by_t.values():
        ids = sorted(pos)
        for i, a in enumerate(ids):
            for b in ids[i + 1:]:
                d = float(np.max(np.abs(np.subtract(pos[a], pos[b]))))
                out[(a, b)] = min(out.get((a, b), math.inf), d)
    return out


def _row(stdout: str, pair: str) -> list[float]:
    line = next(line for line in stdout.splitlines() if line.startswith(pair))
    return [float(x) for x in line[len(pair):].split()]


def test_compare_matches_minima_recomputed_from_truth(lossy_run):
    rep = json.loads((lossy_run / "report.json").read_text())
    p = subprocess.run([sys.executable, "-m", "harness.cli", "compare", str(lossy_run)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    (pair,) = rep["worlds"]["jsbsim"]["pairs"]
    name = f"{pair['a']}-{pair['b']}"
    lin, jsb, diff = _row(p.stdout, name)
    for world, shown in (("linear", lin), ("jsbsim", jsb)):
        key = tuple(sorted((pair["a"], pair["b"])))
        sampled = _sample_minima(lossy_run / world / "truth.csv")[key]
        # The reported minimum is the samples' or lower (between samples); never lower than closing at
        # the pair's full speed (<= 2 x 55 m/s here) for one truth period (0.1 s) would allow.
        assert sampled - 2 * 55.0 * 0.1 - 0.05 <= shown <= sampled + 0.05, (world, shown, sampled)
    assert diff == pytest.approx(jsb - lin, abs=0.11)
    assert abs(jsb - lin) > 1.0  # the worlds fly differently: a comparison that printed zeros would fail


def test_compare_two_runs_shows_their_difference(lossy_run, clean_run):
    a = json.loads((lossy_run / "report.json").read_text())["worlds"]["jsbsim"]
    b = json.loads((clean_run / "report.json").read_text())["worlds"]["jsbsim"]
    p = subprocess.run([sys.executable, "-m", "harness.cli", "compare", str(lossy_run), str(clean_run)],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    (pair,) = a["pairs"]
    sa, sb, diff = _row(p.stdout, f"{pair['a']}-{pair['b']}")
    assert sa == pytest.approx(a["min_separation_m"], abs=0.05) and sb == pytest.approx(b["min_separation_m"], abs=0.05)
    assert diff == pytest.approx(b["min_separation_m"] - a["min_separation_m"], abs=0.05)
    assert abs(diff) > 0.1  # 30 % loss and 0.5 s latency change the flight: not a run against itself
    p3 = subprocess.run([sys.executable, "-m", "harness.cli", "compare", str(lossy_run / "nope")], capture_output=True, text=True)
    assert p3.returncode == 2 and "no report.json" in p3.stderr


DISPLAY_STREAMS = ("attitude", "vfr_hud", "local_position_ned", "sys_status")


def test_display_streams_off_leave_the_flight_unchanged(clean_run, tmp_path):
    """The ground's picture of an aircraft is GLOBAL_POSITION_INT alone, so on an unimpaired link the
    streams only a ground station's displays use can be turned off (a campaign's cheaper link) and the
    JSBSim world flies the same, bit for bit, with those messages gone from the tlog."""
    quiet = _run(tmp_path / "run", *(f"link.rates.{s}_hz=0" for s in DISPLAY_STREAMS), world="jsbsim")
    assert (quiet / "jsbsim" / "truth.csv").read_bytes() == (clean_run / "jsbsim" / "truth.csv").read_bytes()
    counts = {}
    for run in (clean_run, quiet):
        q = subprocess.run([*_mavlogdump(), "--types", "ATTITUDE,GLOBAL_POSITION_INT", str(run / "link.tlog")],
                           capture_output=True, text=True)
        assert q.returncode == 0, q.stderr
        counts[run] = {t: q.stdout.count(f" {t} {{") for t in ("ATTITUDE", "GLOBAL_POSITION_INT")}
    # headon2's two aircraft at 10 Hz ATTITUDE and 5 Hz GLOBAL_POSITION_INT for 40 s
    assert counts[clean_run]["ATTITUDE"] > 700 and counts[quiet]["ATTITUDE"] == 0
    assert counts[quiet]["GLOBAL_POSITION_INT"] == counts[clean_run]["GLOBAL_POSITION_INT"] > 350


@pytest.fixture(scope="module")
def arrival_run(tmp_path_factory):
    """arrival4 in JSBSim with its consensus carried over a delayed link (0.2 s per hop)."""
    out = tmp_path_factory.mktemp("arrival") / "run"
    p = subprocess.run([sys.executable, "-m", "harness.cli", "run", "--exit-zero", str(ROOT / "scenarios/arrival4.yaml"), "--out", str(out),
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
    # Over two 0.2-s hops the team still agreed: every aircraft arrived (the spread: the test below).
    arr = w["arrival"]
    assert arr["not_arrived"] == []
    # The ground station's own copy of the values: NAMED_VALUE_FLOAT ARR_T from every aircraft, each
    # stamped one hop (the configured 0.2 s) after its sender's time stamp.
    sysids = w["link"]["system_ids"]["aircraft"]
    for aid, sid in sysids.items():
        q = subprocess.run([*_mavlogdump(), "--types", "NAMED_VALUE_FLOAT", "--format", "csv", "--source-system", str(sid),
                            str(arrival_run / "link.tlog")], capture_output=True, text=True)
        assert q.returncode == 0, q.stderr
        rows = list(csv.DictReader(io.StringIO(q.stdout)))
        assert len(rows) == coord[aid]["heard_by_ground"], aid
        assert all(r["NAMED_VALUE_FLOAT.name"] == "ARR_T" for r in rows)
        lag = [float(r["timestamp"]) - EPOCH_S - int(r["NAMED_VALUE_FLOAT.time_boot_ms"]) * 1e-3 for r in rows]
        assert max(abs(x - 0.2) for x in lag) < 1e-5


def test_arrival_over_a_delayed_link_arrives_within_a_second(arrival_run):
    arr = json.loads((arrival_run / "report.json").read_text())["worlds"]["jsbsim"]["arrival"]
    assert arr["not_arrived"] == [] and arr["spread_s"] < 1.0
