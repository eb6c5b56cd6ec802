"""The one loop (harness/sim/loop.py) as both worlds go through it: every accepted rate honoured exactly,
membership, skipped steps and what the verdict makes of them."""
from pathlib import Path

import numpy as np
import pytest

from harness.analysis.world_analysis import analyse_run
from harness.scenario import model as sc
from harness.sim.run_worlds import load_profiles, run_scenario, vehicle_limits

ROOT = Path(__file__).resolve().parents[2]
STRAIGHT = "planner.name=tests.user_planners:GoStraight"
TRUST = ("tests.user_planners",)


def _scn(*overrides):
    return sc.load(ROOT / "scenarios/headon2.yaml", [STRAIGHT, *overrides], TRUST)


@pytest.mark.parametrize("truth_hz", [24.0, 30.0, 60.0])
def test_truth_rate_is_honoured_whatever_the_autopilot_rate(truth_hz):
    """fdm 120 / autopilot 40 Hz: a truth rate that divides the FDM rate but not the autopilot rate used
    to be sampled at the autopilot's common multiple (8, 10, 20 Hz)."""
    scn = _scn("simulation.duration_s=3", f"simulation.truth_hz={truth_hz}", "link.enabled=false")
    res = run_scenario(scn, worlds=("jsbsim", "linear"))
    for name, w in res.worlds.items():
        t = w.tracks["west"].t_s
        assert np.allclose(np.diff(t), 1.0 / truth_hz), name
        assert len(t) == int(round(3 * truth_hz)) + 1, name


def test_planner_fires_on_its_own_tick_not_the_autopilot_s():
    """T_s = 601 FDM ticks is not a whole number of 3-tick autopilot periods: steps at exactly k T_s."""
    T = 601 / 120
    scn = _scn("simulation.duration_s=16", f"planner.T_s={T!r}", "link.enabled=false")
    res = run_scenario(scn, worlds=("jsbsim",))
    t = np.array([s.t_s for s in res.worlds["jsbsim"].steps])
    assert np.allclose(t, np.arange(len(t)) * T) and len(t) == 4


def test_schema_rejects_truth_rates_below_ten_hz():
    with pytest.raises(sc.ScenarioError, match="simulation.truth_hz"):
        _scn("simulation.truth_hz=5")


def test_dropped_and_joined_aircraft_in_both_worlds():
    scn = _scn("simulation.duration_s=30", "aircraft.0.drop_out_s=10", "aircraft.1.join_s=5")
    res = run_scenario(scn)
    for name, w in res.worlds.items():
        kinds = {(e.kind, e.vehicle) for e in w.events}
        assert ("drop_out", "west") in kinds and ("join", "east") in kinds, name
        west, east = w.tracks["west"], w.tracks["east"]
        assert west.t_s[-1] == 10.0 and west.active.all(), name  # leaves the sector at its drop-out step
        assert not east.active[east.t_s < 4.9].any() and east.active[(east.t_s > 5.1) & (east.t_s < 25)].all(), name
        assert all("east" not in s.plans for s in w.steps if s.t_s < 5.0 - 1e-9), name
        assert w.arrivals_s["west"] is None


@pytest.mark.slow
def test_a_link_that_loses_everything_is_no_guarantee_at_all():
    """With 100 % loss the planner never hears an aircraft: every step is skipped. The verdict must say
    the guarantee was never in force, not 'held' or 'lost while every assumption held'."""
    scn = sc.load(ROOT / "scenarios/headon2.yaml", ["link.impairments.loss=1.0", "simulation.duration_s=60"])
    res = run_scenario(scn, worlds=("jsbsim",))
    an = analyse_run(res, vehicle_limits(load_profiles(scn)))["jsbsim"]
    assert an.health["steps_skipped"] == an.health["steps"] > 0
    assert an.verdict.verdict in ("held_although_assumption_broke", "lost_assumption_broke")
    names = {b.assumption for b in an.verdict.broken}
    assert {"every planner step runs", "the planner ran"} <= names


def test_worlds_in_parallel_processes_give_the_serial_result():
    from harness.outputs.report import truth_csv

    scn = _scn("simulation.duration_s=20", "simulation.turbulence.severity=2")
    par = run_scenario(scn, parallel=True)
    ser = run_scenario(scn, parallel=False)
    for w in ("linear", "jsbsim"):
        assert truth_csv(par.worlds[w]) == truth_csv(ser.worlds[w]), w
        assert [s.t_s for s in par.worlds[w].steps] == [s.t_s for s in ser.worlds[w].steps]
