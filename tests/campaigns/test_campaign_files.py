"""Every shipped campaign file loads, validates and preflights every axis point (as `harness sweep` does
before anything runs), with the run count its grid and seeds give."""
from __future__ import annotations

from pathlib import Path

import pytest

from harness.campaigns import spec as campaign

ROOT = Path(__file__).resolve().parents[2]
EXPECTED_RUNS = {"cross5_turbulence": 200, "cross5_guarantee": 80, "cross5_wind": 60, "headon2_link": 80,
                 "paper_crossing": 120, "paper4_light": 40, "cross5_light": 80, "paper4_guarantee": 60,
                 "long5_backoff": 12}


@pytest.mark.parametrize("path", sorted((ROOT / "campaigns").glob("*.yaml")), ids=lambda p: p.stem)
def test_shipped_campaign_loads_with_its_run_count(path):
    plan = campaign.load(path)
    assert plan.campaign.name == path.stem
    assert len(plan.runs) == EXPECTED_RUNS[path.stem]
    assert len({r.key for r in plan.runs}) == len(plan.runs)
