"""A fuzzer over every scenario file: one leaf of the file replaced by a mutated value, run through the
real CLI (``harness run --dry-run``, in process). Every outcome must be a valid scenario (exit 0) or one
line naming the problem (exit 2): never a traceback, never a run directory left behind, and values
that mean nothing (non-finite numbers, absurd magnitudes, booleans for numbers, paths or control
characters in labels) are always refused."""
from __future__ import annotations

import math
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from harness.scenario import model as sc
from harness.cli import main

ROOT = Path(__file__).resolve().parents[2]
FILES = sorted((ROOT / "scenarios").glob("*.yaml"))


def _leaves(node, prefix=()):
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _leaves(v, prefix + (str(k),))
    elif isinstance(node, list) and node:
        for i, v in enumerate(node):
            yield from _leaves(v, prefix + (str(i),))
    else:
        yield prefix, node


LEAVES = [(f, ".".join(p), v) for f in FILES for p, v in _leaves(sc.load_raw(f))]
NONSENSE_NUMBERS = [".nan", ".inf", "-.inf", "1e30", "-1e30", "true"]
NONSENSE_LABELS = ['""', "'" + "x" * 300 + "'", '"a\\nb"', '"a\\0b"', "../../escape", "/abs/path"]
OTHER = ["0", "-1", "1", "0.5", "[]", "{}", "null", "'text'", "[1, 2]", "{a: 1}", "1e6", "-5000", "7"]
LABEL_KEYS = ("name", "id")


def _run(capsys, tmp_path, path, override):
    out = tmp_path / "out"
    rc = main(["run", str(path), "--dry-run", "--out", str(out), "--set", override])
    err = capsys.readouterr().err
    return rc, err, out


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(leaf=st.sampled_from(LEAVES), value=st.sampled_from(NONSENSE_NUMBERS + NONSENSE_LABELS + OTHER))
def test_mutated_scenarios_fail_cleanly_or_are_valid(capsys, tmp_path, leaf, value):
    path, key, old = leaf
    rc, err, out = _run(capsys, tmp_path, path, f"{key}={value}")
    assert rc in (0, 2), (key, value, err)
    assert "Traceback" not in err
    assert not out.exists(), "a run directory was left behind"
    if rc == 2:
        assert len(err.strip().splitlines()) == 1, err
    is_number = isinstance(old, (int, float)) and not isinstance(old, bool)
    if is_number and value in NONSENSE_NUMBERS and key != "seed" or (key == "seed" and value != "0"
                                                                       and value in NONSENSE_NUMBERS):
        assert rc == 2, f"{path.name}: {key}={value} was accepted"
    if key.rsplit(".", 1)[-1] in LABEL_KEYS and value in NONSENSE_LABELS:
        assert rc == 2, f"{path.name}: {key}={value} was accepted"


@pytest.mark.parametrize("text, what", [
    ("name: a\nname: b\n", "duplicate key"),
    ("a: &x [1, 2]\nb: [" + ", ".join(["*x"] * 200) + "]\n", "aliases"),
    ("[" * 3000 + "]" * 3000, "nested deeper"),
    ("name: [1\n", "line 2, column 1"),
])
def test_hostile_yaml_is_one_line(capsys, tmp_path, text, what):
    f = tmp_path / "s.yaml"
    f.write_text(text)
    assert main(["run", str(f), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert what in err and len(err.strip().splitlines()) == 1 and not (tmp_path / "o").exists()


def test_non_utf8_file_is_one_line(capsys, tmp_path):
    f = tmp_path / "s.yaml"
    f.write_bytes(b"name: \xff\xfe\n")
    assert main(["run", str(f)]) == 2
    assert "UTF-8" in capsys.readouterr().err


def test_seed_must_be_an_integer_not_a_boolean():
    with pytest.raises(sc.ScenarioError, match="seed"):
        sc.load(FILES[0], ["seed=true"])
    assert not math.isnan(sc.load(FILES[0], ["seed=7"]).seed)
