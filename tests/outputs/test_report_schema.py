"""report.json's typed models: a real run's report passes them, a broken one does not, and the committed
JSON Schema is the one the models give."""
from __future__ import annotations

import copy
import json
from pathlib import Path

import pydantic
import pytest

import harness
from harness.outputs.report import json_ready
from harness.outputs.report_schema import check_report, report_json_schema

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def report() -> dict:
    res = harness.run(ROOT / "scenarios" / "headon2.yaml", worlds="linear", overrides=["simulation.duration_s=60"])
    return json_ready(res.report)


def test_a_run_report_passes_its_models(report):
    check_report(report)


@pytest.mark.parametrize("path, value", [
    (("worlds", "linear", "verdict"), "probably fine"),
    (("worlds", "linear", "min_separation_m"), "far"),
    (("worlds", "linear", "events"), [{"t_s": 1.0, "kind": "explosion", "vehicle": None, "text": ""}]),
    (("planner", "T_s"), -5.0),
])
def test_a_report_that_breaks_them_is_refused(report, path, value):
    bad = copy.deepcopy(report)
    node = bad
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    with pytest.raises(pydantic.ValidationError):
        check_report(bad)


def test_the_committed_schema_is_the_models():
    committed = (ROOT / "docs" / "reference" / "report.schema.json").read_text()
    assert committed == report_json_schema(), "regenerate: python -c 'from harness.outputs.report_schema import " \
                                              "report_json_schema as s; print(s(), end=\"\")' > docs/reference/report.schema.json"
    assert json.loads(committed)["properties"]["worlds"]["additionalProperties"]["$ref"].endswith("WorldReport")
