"""The reference pages of the docs are what tools/gen_reference.py writes from the code today."""
from __future__ import annotations

import difflib

import pytest

from tools import gen_reference


@pytest.fixture(scope="module")
def pages():
    return gen_reference.render()


def test_reference_pages_equal_what_the_code_generates(pages):
    stale = []
    for path, text in pages.items():
        have = path.read_text() if path.is_file() else ""
        if have != text:
            diff = "".join(list(difflib.unified_diff(have.splitlines(True), text.splitlines(True), str(path), "generated"))[:20])
            stale.append(diff)
    assert not stale, "docs/reference is stale: run `python -m tools.gen_reference`\n" + "\n".join(stale)


def test_every_scenario_key_is_in_the_reference(pages):
    """Each leaf key of a resolved shipped scenario appears in the scenario page (a model field the
    generator skipped would be missing)."""
    from harness.scenario.model import load

    text = pages[gen_reference.OUT_DIR / "scenario.md"]
    data = load("scenarios/cross5.yaml").model_dump(mode="json")
    missing = []

    def walk(node):
        for k, v in node.items():
            if k == "options":
                continue
            if f"`{k}`" not in text:
                missing.append(k)
            if isinstance(v, dict):
                walk(v)
            elif isinstance(v, list) and v and isinstance(v[0], dict):
                walk(v[0])

    walk(data)
    assert not missing


def test_units_come_from_the_names():
    assert gen_reference.unit_of("separation_L_m") == "m"
    assert gen_reference.unit_of("f_w_mps2") == "m/s²"
    assert gen_reference.unit_of("speed_mps") == "m/s"
    assert gen_reference.unit_of("fdm_hz") == "Hz"
    assert gen_reference.unit_of("loss") == ""
