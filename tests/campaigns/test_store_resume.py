"""The sweep store's resume on a hand-made directory (no run flown): half-written ``.partial-*``
directories are cleared, a finished but unlogged directory is adopted, one of other settings cleared."""
import json
from pathlib import Path

import pytest
import yaml

from harness.campaigns.spec import CampaignError, load
from harness.campaigns.store import LOG, META, RunLog, open_out_dir
from harness.campaigns.worker import RECORD

ROOT = Path(__file__).resolve().parents[2]


def _plan(tmp_path):
    data = {"name": "store", "base": str(ROOT / "scenarios" / "headon2.yaml"), "seeds": 1,
            "axes": {"simulation.linear_disturbance.fraction": [0.5, 1.0, 1.5]}, "worlds": "linear", "keep": "report"}
    p = tmp_path / "store.yaml"
    p.write_text(yaml.safe_dump(data, sort_keys=False))
    return load(p)


def test_resume_clears_partial_directories_and_adopts_finished_ones(tmp_path):
    plan = _plan(tmp_path)
    out = tmp_path / "out"
    log, done, _ = open_out_dir(out, plan, resume=False)
    assert done == {}
    k0, k1, k2 = (r.key for r in plan.runs)
    rec0 = {"key": k0, "task": plan.task_hash(plan.runs[0]), "ok": True}
    log.append(rec0)
    runs = out / "runs"
    (runs / k0).mkdir()
    (runs / k0 / RECORD).write_text(json.dumps(rec0))
    # a kill -9 mid-campaign: two runs in flight, one finished but not logged, one of other settings
    for name in (f".partial-{k1}-123", f".partial-{k2}-456"):
        (runs / name / "worlds").mkdir(parents=True)
        (runs / name / "worlds" / "half.json").write_text("{")
    rec1 = {"key": k1, "task": plan.task_hash(plan.runs[1]), "ok": True}
    (runs / k1).mkdir()
    (runs / k1 / RECORD).write_text(json.dumps(rec1))
    (runs / k2).mkdir()
    (runs / k2 / RECORD).write_text(json.dumps({"key": k2, "task": "0" * 12}))
    (runs / "notes").mkdir()  # not a run of this sweep's: never touched
    _, done, warnings = open_out_dir(out, plan, resume=True)
    assert sorted(p.name for p in runs.iterdir()) == sorted([k0, k1, "notes"])
    assert set(done) == {k0, k1} and done[k1] == rec1 and warnings == []
    assert [json.loads(x)["key"] for x in (out / LOG).read_text().splitlines()] == [k0, k1]


def test_the_log_drops_a_torn_last_line_and_refuses_a_damaged_one(tmp_path):
    p = tmp_path / LOG
    p.write_bytes(b'{"key": "a"}\n\n{"key": "b"}\n{"key": "c", "ta')
    assert RunLog(p).read() == [{"key": "a"}, {"key": "b"}]
    assert p.read_bytes() == b'{"key": "a"}\n\n{"key": "b"}\n'  # cut off on disk too
    RunLog(p).append({"key": "d"})
    assert [r["key"] for r in RunLog(p).read()] == ["a", "b", "d"]
    p.write_bytes(b'{"key": "a"}\nnot json\n')
    with pytest.raises(CampaignError, match="line 2 is not a JSON record"):
        RunLog(p).read()
    assert RunLog(tmp_path / "none.jsonl").read() == []


def test_directories_that_are_not_this_sweeps_are_refused(tmp_path):
    plan = _plan(tmp_path)
    busy = tmp_path / "busy"
    busy.mkdir()
    (busy / "x").write_text("")
    with pytest.raises(CampaignError, match="not empty; pass --resume"):
        open_out_dir(busy, plan, resume=False)
    with pytest.raises(CampaignError, match="not a sweep directory"):
        open_out_dir(busy, plan, resume=True)
    with pytest.raises(CampaignError, match="exists and is not a directory"):
        open_out_dir(busy / "x", plan, resume=True)
    out = tmp_path / "out"
    open_out_dir(out, plan, resume=False)
    meta = json.loads((out / META).read_text())
    assert meta["name"] == "store" and meta["keys"] == [r.key for r in plan.runs]
    (out / META).write_text(json.dumps({**meta, "name": "other"}))
    with pytest.raises(CampaignError, match="holds campaign 'other'"):
        open_out_dir(out, plan, resume=True)


def test_resume_refuses_other_settings_and_warns_of_runs_left_out(tmp_path):
    plan = _plan(tmp_path)
    out = tmp_path / "out"
    log, _, _ = open_out_dir(out, plan, resume=False)
    k0 = plan.runs[0].key
    log.append({"key": "gone=1", "task": "x"})
    _, done, warnings = open_out_dir(out, plan, resume=True)
    assert done == {} and warnings == [f"run gone=1 in {LOG} is not in the campaign any more: left out of the summary"]
    log.append({"key": k0, "task": "0" * 12})
    with pytest.raises(CampaignError, match=f"run {k0} was flown with other settings"):
        open_out_dir(out, plan, resume=True)
