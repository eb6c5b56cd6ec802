"""Bad search files are one line naming the file and the key, exit 2, nothing written; the falsify extra
missing is one line too; the shipped search files load (base scenario built at every corner)."""
from __future__ import annotations

import sys
from pathlib import Path

import pytest
import yaml

from harness.cli import main
from harness.falsify import search_spec

ROOT = Path(__file__).resolve().parents[2]
GOOD = {"name": "t", "base": str(ROOT / "scenarios" / "headon2.yaml"), "world": "linear",
        "adversary": {"kind": "twin_disturbance"}, "budget": 2}


def _run(tmp_path: Path, data: dict, capsys) -> tuple[int, str, Path]:
    f = tmp_path / "s.yaml"
    f.write_text(yaml.safe_dump(data))
    out = tmp_path / "out"
    code = main(["falsify", str(f), "--out", str(out), "--quiet"])
    return code, capsys.readouterr().err.strip(), out


@pytest.mark.parametrize("change, expect", [
    ({"bogus": 1}, "unknown key; allowed: name"),
    ({"space": {"aircraft.0.heading_deg": {"uniform": [100, 80]}}}, "space.aircraft.0.heading_deg: uniform: [lo, hi] needs lo < hi"),
    ({"space": {"aircraft.0.heading_deg": [1, 2]}}, "expected a {uniform: [lo, hi]}"),
    ({"space": {"planner.horizon": {"integer": [1, 40]}}}, "space corner 0: planner.horizon"),
    ({"adversary": {"kind": "twin_disturbance", "aircraft": ["nope"]}}, "adversary.aircraft: 'nope'"),
    ({"adversary": {"kind": "gusts"}}, "adversary gusts flies in world: jsbsim"),
    ({"adversary": {"kind": "storm"}}, "adversary.kind: allowed: twin_disturbance, gusts"),
    ({"requirement": {"stl": "always (sep >= L"}}, "requirement: stl:"),
    ({"requirement": {"stl": "always (sepp >= L)"}}, "unknown signal 'sepp'"),
    ({"requirement": {"builtin": "separation", "stl": "always (sep >= L)"}}, "exactly one of builtin"),
    ({"optimizer": {"name": "NoSuchOptimizer"}}, "optimizer.name: unknown optimizer 'NoSuchOptimizer'"),
    ({"adversary": None}, "nothing to search"),
    ({"set": {"seed": 3}}, "seed is not searched"),
])
def test_bad_search_file_is_one_line_exit_2_nothing_written(tmp_path, capsys, change, expect):
    code, err, out = _run(tmp_path, {**GOOD, **change}, capsys)
    assert code == 2
    assert "\n" not in err and "Traceback" not in err
    assert expect in err, err
    assert not out.exists()


def test_missing_extra_is_one_line(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "nevergrad", None)  # import nevergrad now raises ImportError
    code, err, out = _run(tmp_path, GOOD, capsys)
    assert code == 2 and "pip install -e '.[falsify]'" in err and "\n" not in err
    assert not out.exists()


@pytest.mark.parametrize("path", sorted((ROOT / "searches").glob("*.yaml")), ids=lambda p: p.stem)
def test_shipped_search_loads(path):
    plan = search_spec.load(path)
    assert plan.search.name == path.stem


def test_the_docs_search_file_loads_and_its_commands_name_shipped_files(tmp_path):
    import re

    text = (ROOT / "docs" / "falsification.md").read_text()
    block = re.search(r"```yaml\n(.*?)```", text, re.S).group(1)
    data = yaml.safe_load(block)
    data["base"] = str(ROOT / "scenarios" / Path(data["base"]).name)
    f = tmp_path / f"{data['name']}.yaml"
    f.write_text(yaml.safe_dump(data))
    plan = search_spec.load(f)
    assert set(plan.search.space) == {"aircraft.0.heading_deg", "planner.horizon", "planner.order"}
    for cmd in re.findall(r"^harness falsify (\S+)", text, re.M):
        assert (ROOT / cmd).is_file(), cmd
