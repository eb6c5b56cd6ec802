"""Vehicles dropping out of (and joining) the problem, the same way in both worlds."""
from pathlib import Path

import numpy as np

from harness import scenario as sc
from harness.run import run_scenario

ROOT = Path(__file__).resolve().parents[1]


def test_drop_out_and_join_in_both_worlds():
    scn = sc.load(ROOT / "scenarios/headon2.yaml", [
        "planner.name=tests.user_planners:GoStraight", "simulation.duration_s=30",
        "aircraft.0.drop_out_s=10", "aircraft.1.join_s=5"])
    res = run_scenario(scn)
    for name, w in res.worlds.items():
        kinds = {(e.kind, e.vehicle) for e in w.events}
        assert ("drop_out", "west") in kinds and ("join", "east") in kinds, name
        west, east = w.tracks["west"], w.tracks["east"]
        assert not west.active[west.t_s > 10.0 + 1e-6].any(), name
        assert west.active[west.t_s < 9.9].all(), name
        assert not east.active[east.t_s < 4.9].any() and east.active[(east.t_s > 5.1) & (east.t_s < 25)].all(), name
        # planner steps before the join do not plan for the waiting aircraft
        assert all("east" not in s.plans for s in w.steps if s.t_s < 5.0 - 1e-9), name
        assert w.arrivals_s["west"] is None
