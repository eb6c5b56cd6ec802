"""A search gives the same trials, evaluation by evaluation, on local workers, on a Dask cluster, and
killed with kill -9 mid-way and resumed (nothing lost, nothing repeated)."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from harness.falsify.search import falsify

ROOT = Path(__file__).resolve().parents[2]


def _search(tmp_path: Path) -> Path:
    data = {"name": "rd", "base": str(ROOT / "scenarios" / "headon2.yaml"), "world": "linear", "seed": 2,
            "adversary": {"kind": "twin_disturbance", "hold_steps": 3}, "requirement": {"builtin": "separation"},
            "optimizer": {"name": "NGOpt", "batch": 2}, "budget": 6}
    f = tmp_path / "search.yaml"
    f.write_text(yaml.safe_dump(data))
    return f


def comparable(out: Path) -> list[tuple]:
    recs = [json.loads(line) for line in (out / "trials.jsonl").read_text().splitlines()]
    return [(r["key"], r["robustness"], r["adversary"], r["seed"], r["task"]) for r in recs]


@pytest.mark.slow
def test_local_dask_and_kill_9_resume_give_the_same_trials(tmp_path):
    distributed = pytest.importorskip("distributed")
    f = _search(tmp_path)
    assert falsify(f, tmp_path / "ref", workers=2, quiet=True) == 0
    ref = comparable(tmp_path / "ref")
    assert len(ref) == 6

    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl:
        assert falsify(f, tmp_path / "dask", dask=cl.scheduler_address, quiet=True) == 0
    assert comparable(tmp_path / "dask") == ref

    out = tmp_path / "killed"
    proc = subprocess.Popen([sys.executable, "-m", "harness.cli", "falsify", str(f), "--out", str(out),
                             "--workers", "1", "--quiet"], cwd=ROOT, start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    log = out / "trials.jsonl"
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and proc.poll() is None:
        if log.exists() and log.read_text().count("\n") >= 3:
            break
        time.sleep(0.02)
    os.killpg(proc.pid, signal.SIGKILL)  # the search and its worker, mid-search
    proc.wait()
    n = log.read_text().count("\n")
    assert 3 <= n < 6, "the search must be killed mid-way"
    assert falsify(f, out, workers=1, resume=True, quiet=True) == 0
    assert comparable(out) == ref
    assert sorted(os.listdir(out / "trials")) == [k for k, *_ in ref]  # no .partial-* left
    assert (out / "worst" / "REPLAY").is_file()
