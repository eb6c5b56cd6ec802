"""The sweep store's resume on a hand-made directory (no run flown): half-written ``.partial-*``
directories are cleared, a finished but unlogged directory is adopted, one of other settings cleared."""
import json
from pathlib import Path

import yaml

from harness.campaigns.spec import load
from harness.campaigns.store import LOG, open_out_dir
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
    _, done, warnings = open_out_dir(out, plan, resume=True)
    assert sorted(p.name for p in runs.iterdir()) == sorted([k0, k1])
    assert set(done) == {k0, k1} and done[k1] == rec1 and warnings == []
    assert [json.loads(x)["key"] for x in (out / LOG).read_text().splitlines()] == [k0, k1]
