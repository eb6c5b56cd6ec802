"""The counterfactual: the bound that would have covered a 6-DOF run, and whether the planner is still
feasible with it (the linear twin flown again with that bound)."""
from pathlib import Path

from harness.analysis.counterfactual import counterfactual
from harness.scenario import model as sc
from harness.sim.run_worlds import load_profiles, vehicle_limits

ROOT = Path(__file__).resolve().parents[2]


def _jsbsim_report(fw_by_vehicle):
    return {"disturbance_audit": {"per_vehicle": {v: {"max_w_inf_mps2": x, "p99_w_inf_mps2": 0.9 * x, "steps": 10}
                                                  for v, x in fw_by_vehicle.items()}}}


def test_a_bound_the_planner_can_carry_gives_a_guarantee_and_its_cost():
    scn = sc.load(ROOT / "scenarios/headon2.yaml", ["simulation.duration_s=200"])
    prof = load_profiles(scn)
    lim = vehicle_limits(prof)
    cf = counterfactual(scn, prof, lim, _jsbsim_report({"west": 0.09, "east": 0.08}), None)
    assert cf["needed"] and cf["feasible"] and cf["arrived"] == cf["of"] == 2
    assert cf["f_w_max_mps2"] == {"west": 0.09, "east": 0.08}
    assert "would have been guaranteed with F_w = west 0.09, east 0.08" in cf["statement"]
    # no linear twin with the assumed bound was given: the arrival time is stated, not a cost against nothing
    assert cf["arrival_cost_s"] is None and "n/a" not in cf["statement"]
    assert f"mean arrival time of {cf['mean_arrival_s']:.1f} s in the linear twin" in cf["statement"]


def test_a_bound_beyond_the_force_margin_is_no_feasible_bound():
    scn = sc.load(ROOT / "scenarios/headon2.yaml")
    prof = load_profiles(scn)
    lim = vehicle_limits(prof)
    # 3 sqrt2 F_w >= F for the c172p's F = 0.78 m/s^2: no robust plan exists at all
    cf = counterfactual(scn, prof, lim, _jsbsim_report({"west": 0.5, "east": 0.05}), None)
    assert cf["needed"] and cf["feasible"] is False and "No feasible bound exists" in cf["statement"]


def test_a_run_inside_its_bound_needs_no_counterfactual():
    scn = sc.load(ROOT / "scenarios/headon2.yaml")
    prof = load_profiles(scn)
    cf = counterfactual(scn, prof, vehicle_limits(prof), _jsbsim_report({"west": 0.01, "east": 0.02}), None)
    assert cf["needed"] is False and "covered every step" in cf["statement"]


def test_the_counterfactual_plans_in_the_jsbsim_worlds_wind():
    # the JSBSim world's planner bounds airspeed in the steady wind: so does the twin flown with the
    # covering bound, and the report says in which wind it planned
    scn = sc.load(ROOT / "scenarios/headon2.yaml", ["simulation.duration_s=200", "simulation.wind.east_mps=3"])
    prof = load_profiles(scn)
    cf = counterfactual(scn, prof, vehicle_limits(prof), _jsbsim_report({"west": 0.09, "east": 0.08}), None)
    assert cf["needed"] and cf["planner_wind_mps"] == [3.0, 0.0]
    calm = counterfactual(sc.load(ROOT / "scenarios/headon2.yaml", ["simulation.duration_s=200"]), prof,
                          vehicle_limits(prof), _jsbsim_report({"west": 0.09, "east": 0.08}), None)
    # into a 3 m/s headwind the west-bound aircraft's ground speed band is lower: its arrival is later
    assert cf["mean_arrival_s"] > calm["mean_arrival_s"]

