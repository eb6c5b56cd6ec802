"""A fuzzer over every scenario file: one leaf of the file replaced by a mutated value, run through the
real CLI (``harness run --dry-run``, in process). Every outcome must be a valid scenario (exit 0) or one
line naming the problem (exit 2): never a traceback, never a run directory left behind. Where the
right outcome is known from what the key means, it is the only one accepted (:func:`_expected`): a
leaf set to its own value is valid; values that mean nothing (non-finite numbers, absurd magnitudes,
booleans for numbers, paths or control characters in labels, lists, mappings or text for numbers) and
zero or negative values of quantities that must be positive (negative of those that must not be) are
refused, and the one line names the key."""
from __future__ import annotations

import math
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from harness.cli import main
from harness.scenario import model as sc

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
SAME = "<its own value>"
NOT_NUMBERS = ["[]", "{}", "'text'", "[1, 2]", "{a: 1}"]
# What the keys mean, written here (not read from the schema): a duration, rate, length or count that
# must be > 0, and quantities that must be >= 0.
POSITIVE = {"T_s", "goal_tolerance_m", "horizon", "separation_L_m", "time_limit_s", "speed_mps", "altitude_m",
            "duration_s", "fdm_hz", "truth_hz", "autopilot_hz", "radius_m", "accel_max_mps2", "gain",
            "lateral_accel_mps2", "replan_deviation_m", "speed_max_mps", "speed_min_mps"}
NON_NEGATIVE = {"mip_rel_gap", "delay_s", "threat_margin_m", "fraction", "windspeed_20ft_mps", "severity",
                "drop_out_s", "seed"}
NUMBER_OR_MAPPING = {"delay_s"}  # one delay for every edge, or a mapping edge -> delay


def _expected(key: str, old, value: str) -> int | None:
    """The exit code setting ``key`` (holding ``old``) to ``value`` must give; None when either is right
    (a coordinate or a speed within the envelope may be valid or clash with another key)."""
    leaf = key.rsplit(".", 1)[-1]
    if value == SAME:
        return 0
    is_number = isinstance(old, (int, float)) and not isinstance(old, bool)
    if is_number and value in NONSENSE_NUMBERS:
        return 2
    if is_number and value in NOT_NUMBERS and leaf not in NUMBER_OR_MAPPING:
        return 2
    if isinstance(old, bool) and value in NOT_NUMBERS + NONSENSE_LABELS:
        return 2
    if leaf in LABEL_KEYS and value in NONSENSE_LABELS:
        return 2
    if is_number and leaf in POSITIVE and value in ("0", "-1", "-5000"):
        return 2
    if is_number and leaf in NON_NEGATIVE and value in ("-1", "-5000"):
        return 2
    return None


def _run(capsys, tmp_path, path, override):
    out = tmp_path / "out"
    rc = main(["run", str(path), "--dry-run", "--out", str(out), "--set", override])
    err = capsys.readouterr().err
    return rc, err, out


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(leaf=st.sampled_from(LEAVES), value=st.sampled_from([SAME] + NONSENSE_NUMBERS + NONSENSE_LABELS + OTHER))
def test_mutated_scenarios_fail_cleanly_or_are_valid(capsys, tmp_path, leaf, value):
    path, key, old = leaf
    text = yaml.safe_dump(old, default_flow_style=True).strip().removesuffix("...").strip() if value == SAME else value
    rc, err, out = _run(capsys, tmp_path, path, f"{key}={text}")
    want = _expected(key, old, value)
    assert rc == want if want is not None else rc in (0, 2), f"{path.name}: {key}={text}: exit {rc}, {err}"
    assert "Traceback" not in err
    assert not out.exists(), "a run directory was left behind"
    if rc == 2:
        assert len(err.strip().splitlines()) == 1, err
        if want == 2:
            assert key.rsplit(".", 1)[-1] in err, f"the error does not name {key}: {err}"


def _first_leaf(name):
    return next((f, k, v) for f, k, v in LEAVES if k.rsplit(".", 1)[-1] == name
                and isinstance(v, (int, float)) and not isinstance(v, bool))


@pytest.mark.parametrize("name", sorted(POSITIVE | NON_NEGATIVE))
def test_the_edge_of_each_range_is_refused(capsys, tmp_path, name):
    """Every key's boundary, once (the fuzzer draws them only now and then): 0 for a quantity that must
    be positive, -1 for one that must not be negative."""
    path, key, _ = _first_leaf(name)
    value = "0" if name in POSITIVE else "-1"
    rc, err, out = _run(capsys, tmp_path, path, f"{key}={value}")
    assert rc == 2 and name in err and len(err.strip().splitlines()) == 1, f"{path.name}: {key}={value}: {err}"
    assert not out.exists()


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
