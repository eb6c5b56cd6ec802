"""A long-route crossing in the JSBSim world, plans exchanged over the MAVLink link: coordinates 25 km
from the origin, where a float32 plan exchange put the candidates 0.6-2.8 mm off the plans the others had
planned against (16 candidates failed their checks with the disturbance at 0.23 of its bound)."""
from __future__ import annotations

from pathlib import Path

import pytest

from harness.scenario import model as sc
from harness.sim.run_worlds import load_profiles, run_one_world

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.slow
def test_candidates_stay_feasible_over_the_link_far_from_the_origin(tmp_path):
    from tools import gen_crossings

    path = tmp_path / "crossing.yaml"
    gen_crossings.main(["--aircraft", "5", "--length-km", "50-50", "--seed", "2", "--out", str(path)])
    scn = sc.load(path, ["simulation.duration_s=120", "outputs.tlog=false"])
    assert scn.link.enabled and max(abs(a.start.x_m) for a in scn.aircraft) > 20_000
    w = run_one_world(scn, "jsbsim", load_profiles(scn))
    stats = [st for s in w.steps for st in s.stats]
    assert len(stats) > 100
    bad = [(st.step, st.vehicle, st.extra.get("candidate_violations")) for st in stats
           if st.candidate_feasible is False or st.infeasible]
    assert bad == []
