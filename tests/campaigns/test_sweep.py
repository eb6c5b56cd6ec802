"""harness sweep with real runs (headon2, linear twin, DMPC on HiGHS): the local pool and a Dask cluster
give the same records run by run; a sweep killed with kill -9 resumes with no run lost or repeated; a
failing run and a dying worker are recorded and the campaign goes on; bad directories are refused."""
from __future__ import annotations

import io
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Literal

import pytest
import yaml
from pydantic import BaseModel, ConfigDict

from harness.campaigns.spec import CampaignError
from harness.campaigns.store import LOG
from harness.campaigns.sweep import sweep
from tests.user_planners import GoStraight

ROOT = Path(__file__).resolve().parents[2]
WALL_CLOCK = ("wall_s", "step_time_mean_s", "step_time_max_s")
TRUST = ("tests.campaigns.test_sweep",)  # the planners below are imported from here


class Exploding(GoStraight):
    """GoStraight that fails on its first step: 'raise' raises (a run's own failure), 'die' ends the
    worker process at once (a crash under the run)."""

    class Options(BaseModel):
        model_config = ConfigDict(extra="forbid")
        mode: Literal["fly", "raise", "die"] = "fly"

    def step(self, inp):
        mode = self.setup.options["mode"]
        if mode == "raise":
            raise RuntimeError("planner exploded on purpose")
        if mode == "die":
            os._exit(3)
        return super().step(inp)

    def __init__(self, setup):
        self.setup = setup


def campaign(tmp_path: Path, name: str = "small", **kw) -> Path:
    data = {"name": name, "base": str(ROOT / "scenarios" / "headon2.yaml"), "seeds": 2,
            "axes": {"simulation.linear_disturbance.mode": ["random", "worst_case"],
                     "simulation.linear_disturbance.fraction": [0.5, 1.0]},
            "set": {"simulation.duration_s": 40}, "worlds": "linear", "keep": "report", **kw}
    p = tmp_path / f"{name}.yaml"
    p.write_text(yaml.safe_dump(data, sort_keys=False))
    return p


def records(out: Path) -> list[dict]:
    return [json.loads(line) for line in (out / LOG).read_text().splitlines()]


def comparable(recs: list[dict]) -> dict[str, dict]:
    """Records by key without the wall-clock figures (the only fields a machine's load may change)."""
    out = {}
    for r in recs:
        r = {k: v for k, v in r.items() if k not in WALL_CLOCK}
        r["worlds"] = {w: {k: v for k, v in d.items() if k not in WALL_CLOCK} for w, d in r["worlds"].items()}
        out[r["key"]] = r
    return out


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The small campaign flown once, uninterrupted, on two local worker processes."""
    tmp = tmp_path_factory.mktemp("ref")
    out = tmp / "out"
    code = sweep(campaign(tmp), out, workers=2, quiet=True)
    return code, out, records(out)


def test_local_sweep_records_every_run(reference):
    code, out, recs = reference
    assert code == 0
    keys = [r["key"] for r in recs]
    assert len(keys) == 8 == len(set(keys))
    assert sorted(os.listdir(out / "runs")) == sorted(keys)
    for r in recs:
        lin = r["worlds"]["linear"]
        assert r["failure"] is None and lin["verdict"] and lin["min_separation_m"] > 0 and lin["max_ratio"] > 0
        assert (out / "runs" / r["key"] / "report.json").is_file()
        assert not (out / "runs" / r["key"] / "PARTIAL").exists()
        rep = json.loads((out / "runs" / r["key"] / "report.json").read_text())
        assert rep["seed"] == r["seed"] and rep["worlds"]["linear"]["min_separation_m"] == lin["min_separation_m"]
    # worst_case pushes the aircraft together: its realised ratio sits on the bound, random's below it
    by = comparable(recs)
    assert by["mode=worst_case,fraction=1,rep=0"]["worlds"]["linear"]["max_ratio"] == pytest.approx(1.0, abs=1e-6)
    assert by["mode=random,fraction=0.5,rep=0"]["worlds"]["linear"]["max_ratio"] <= 0.5 + 1e-9
    # the covering bound is the run's largest ||w||: the profile's F_w under the worst case (the linear
    # world has no counterfactual, so nothing says whether a larger bound would be feasible)
    wc = by["mode=worst_case,fraction=1,rep=0"]["worlds"]["linear"]
    assert wc["covering_f_w_mps2"] == pytest.approx(0.05, rel=1e-6) and wc["covering_bound_feasible"] is None
    s = json.loads((out / "summary.json").read_text())
    assert (s["runs_total"], s["runs_done"], s["runs_failed"]) == (8, 8, 0)
    assert len(s["groups"]) == 4 and all(g["n"] == 2 for g in s["groups"])
    md = (out / "report.md").read_text()
    assert "plots/rates.png" in md and (out / "plots" / "separation.png").stat().st_size > 1000


@pytest.mark.slow  # ~8-10 s: in the full suite, not the fast tier
def test_dask_cluster_gives_the_same_runs(reference, tmp_path):
    distributed = pytest.importorskip("distributed")
    _, _, ref = reference
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl:
        code = sweep(campaign(tmp_path), tmp_path / "dask", dask=cl.scheduler_address, quiet=True)
    assert code == 0
    got = records(tmp_path / "dask")
    assert len(got) == 8
    assert comparable(got) == comparable(ref)


def test_dask_workers_with_threads_are_refused(tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None) as cl:
        with pytest.raises(CampaignError, match="--nthreads 1"):
            sweep(campaign(tmp_path), tmp_path / "o", dask=cl.scheduler_address, quiet=True)
    assert not (tmp_path / "o").exists()  # a fixed command line runs without --resume


def test_dask_missing_is_one_line(tmp_path):
    code = ("import sys; sys.modules['distributed'] = None\n"
            "from harness.cli import main\n"
            f"sys.exit(main(['sweep', {str(campaign(tmp_path))!r}, '--out', {str(tmp_path / 'o')!r}, '--dask', 'local:2']))")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert proc.returncode == 2
    assert proc.stderr == "harness sweep: --dask needs Dask distributed, which is not installed: pip install -e '.[dask]'\n"
    assert not (tmp_path / "o").exists()


def test_kill_9_then_resume_loses_and_repeats_nothing(reference, tmp_path):
    _, _, ref = reference
    camp, out = campaign(tmp_path), tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "harness.cli", "sweep", str(camp), "--out", str(out),
                             "--workers", "1", "--quiet"], cwd=ROOT, start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    log = out / LOG
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        if log.exists() and log.read_text().count("\n") >= 3:
            break
        time.sleep(0.02)
    os.killpg(proc.pid, signal.SIGKILL)  # the sweep and its worker, mid-campaign
    proc.wait()
    before = records(out)
    assert 3 <= len(before) < 8, "the sweep must be killed mid-way"
    # A kill between publishing a run and logging it: drop the last line (its directory is complete);
    # a kill while writing a line: a torn one.
    lines = log.read_text().splitlines(keepends=True)
    adopted = json.loads(lines[-1])
    log.write_text("".join(lines[:-1]) + '{"key": "mode=random,fr')
    assert sweep(camp, out, workers=1, resume=True, quiet=True) == 0
    after = records(out)
    keys = [r["key"] for r in after]
    assert len(keys) == 8 == len(set(keys))
    assert comparable(after) == comparable(ref)
    # the finished directory was adopted, not flown again
    assert next(r for r in after if r["key"] == adopted["key"])["wall_s"] == adopted["wall_s"]
    assert sorted(os.listdir(out / "runs")) == sorted(keys)  # no .partial-* left
    assert json.loads((out / "summary.json").read_text())["runs_done"] == 8


def test_failing_run_is_recorded_and_the_campaign_goes_on(tmp_path):
    camp = campaign(tmp_path, seeds=1, axes={"planner.options.mode": ["fly", "raise"]},
                    set={"simulation.duration_s": 30, "planner.name": "tests.campaigns.test_sweep:Exploding"})
    out, err = tmp_path / "out", io.StringIO()
    assert sweep(camp, out, workers=1, stream=err, trusted_planners=TRUST) == 1
    recs = {r["key"]: r for r in records(out)}
    assert recs["mode=raise,rep=0"]["failure"] == "RuntimeError: planner exploded on purpose"
    assert recs["mode=raise,rep=0"]["worlds"] == {}
    assert recs["mode=fly,rep=0"]["failure"] is None and recs["mode=fly,rep=0"]["worlds"]["linear"]["verdict"]
    assert "Traceback" in (out / "runs" / "mode=raise,rep=0" / "error.txt").read_text()
    s = json.loads((out / "summary.json").read_text())
    assert (s["runs_done"], s["runs_failed"]) == (2, 1)
    lines = [ln for ln in err.getvalue().splitlines() if ln.startswith("sweep ")]
    assert len(lines) == 2 and all("eta" in ln for ln in lines) and "FAILED RuntimeError" in "".join(lines)
    # a changed campaign cannot be resumed into the same directory
    changed = campaign(tmp_path, seeds=1, axes={"planner.options.mode": ["fly", "raise"]},
                       set={"simulation.duration_s": 20, "planner.name": "tests.campaigns.test_sweep:Exploding"})
    with pytest.raises(CampaignError, match="flown with other settings"):
        sweep(changed, out, resume=True, quiet=True, trusted_planners=TRUST)
    with pytest.raises(CampaignError, match="not empty; pass --resume"):
        sweep(camp, out, quiet=True, trusted_planners=TRUST)


def test_dying_worker_is_told_apart_from_its_neighbour(tmp_path):
    # Two workers: the dying run takes the pool down with its neighbour in flight; flown again alone,
    # the neighbour finishes and only the run that kills its process is recorded as failed.
    camp = campaign(tmp_path, seeds=1, axes={"planner.options.mode": ["die", "fly"]},
                    set={"simulation.duration_s": 30, "planner.name": "tests.campaigns.test_sweep:Exploding"})
    out = tmp_path / "out"
    assert sweep(camp, out, workers=2, quiet=True, trusted_planners=TRUST) == 1
    recs = records(out)
    assert sorted(r["key"] for r in recs) == ["mode=die,rep=0", "mode=fly,rep=0"]
    by = {r["key"]: r for r in recs}
    assert by["mode=fly,rep=0"]["failure"] is None and by["mode=fly,rep=0"]["worlds"]["linear"]["verdict"]
    assert by["mode=die,rep=0"]["failure"].startswith("the worker process died while flying this run")
    assert (out / "runs" / "mode=die,rep=0" / "record.json").is_file()
    assert sorted(os.listdir(out / "runs")) == ["mode=die,rep=0", "mode=fly,rep=0"]


@pytest.mark.slow
def test_both_worlds_fly_on_dask_workers(tmp_path):
    # Dask workers are daemonic processes: a run must fly its two worlds in the worker itself, not in
    # a child process (and gives the same records as on the local pool)
    distributed = pytest.importorskip("distributed")
    camp = campaign(tmp_path, seeds=1, axes={"simulation.turbulence.severity": [0, 3]},
                    set={"simulation.duration_s": 20}, worlds="both")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl:
        assert sweep(camp, tmp_path / "dask", dask=cl.scheduler_address, quiet=True) == 0
    assert sweep(camp, tmp_path / "local", workers=2, quiet=True) == 0
    got, ref = records(tmp_path / "dask"), records(tmp_path / "local")
    assert all(set(r["worlds"]) == {"linear", "jsbsim"} for r in got)
    assert comparable(got) == comparable(ref)


def test_a_report_that_fails_keeps_the_runs_and_resume_writes_it(tmp_path, monkeypatch):
    """An error while writing the campaign's report (after all its runs) is an internal error with the way
    back, not a bad-input line: the runs are stored, and --resume writes the report from them."""
    import harness.campaigns.summary_report as report

    camp = campaign(tmp_path, seeds=1, axes={"simulation.linear_disturbance.mode": ["random"]},
                    set={"simulation.duration_s": 20})
    out, err = tmp_path / "out", io.StringIO()
    real = report.write_report

    def broken(*args, **kwargs):
        raise ValueError("a figure could not be drawn")

    monkeypatch.setattr(report, "write_report", broken)
    assert sweep(camp, out, workers=1, stream=err, quiet=True) == 1
    line = err.getvalue().strip().splitlines()[-1]
    assert "internal error writing the report (ValueError: a figure could not be drawn)" in line and "--resume" in line
    assert len(records(out)) == 1 and not (out / "report.md").exists()
    monkeypatch.setattr(report, "write_report", real)
    assert sweep(camp, out, workers=1, resume=True, quiet=True) == 0
    assert (out / "report.md").exists()


@pytest.mark.slow  # the client retries for its whole connect timeout (20 s) before it gives up
def test_a_dask_address_where_no_scheduler_answers_is_one_line_and_leaves_nothing(tmp_path):
    import socket

    with socket.socket() as s:  # a port nobody listens on: bound, then closed
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    camp = campaign(tmp_path, seeds=1, set={"simulation.duration_s": 20})
    out, err = tmp_path / "out", io.StringIO()
    with pytest.raises(CampaignError, match=rf"--dask tcp://127.0.0.1:{port}: cannot reach a Dask scheduler there"):
        sweep(camp, out, dask=f"tcp://127.0.0.1:{port}", stream=err, quiet=True)
    assert not out.exists()
