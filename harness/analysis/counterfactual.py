"""The counterfactual of a 6-DOF run: the disturbance bound that would have covered it, and what the
planner would have made of that bound.

From the JSBSim world's audit, per aircraft, the smallest F_w that covers every step (the maximum of
||w_k||_inf) and the one that covers 99 % of them. The linear twin is then flown again with the
maximum as its bound (margins and disturbance alike): if the planner still finds plans at every step,
the run "would have been guaranteed with F_w = x", at the cost in arrival time of the larger margins.
The twin's planner bounds airspeed in the scenario's steady wind, as the JSBSim world's does, so the
problem judged is the one the 6-DOF run planned (the twin's aircraft themselves fly in still air);
if the robust margins leave no room (3 sqrt2 F_w >= F, or a speed band narrower than its margins), or
the tightened problem is infeasible, no bound covers this airframe at this L.
Units: m/s^2, s.
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import replace
from typing import Any

from harness.analysis.world_analysis import analyse, context_for
from harness.sim.run_worlds import run_one_world
from planners.contract import VehicleLimits


def covering_bounds(audit: Mapping[str, Any]) -> tuple[dict[str, float], dict[str, float]]:
    """Per aircraft the max and the p99 of ||w||_inf over its audited steps (m/s^2)."""
    pv = audit.get("per_vehicle", {})
    return ({v: float(d["max_w_inf_mps2"]) for v, d in pv.items() if d["steps"]},
            {v: float(d["p99_w_inf_mps2"]) for v, d in pv.items() if d["steps"]})


def _mean_arrival(arrivals: Mapping[str, Any]) -> float | None:
    ts = [a["t_s"] for a in arrivals.values() if a.get("t_s") is not None]
    return sum(ts) / len(ts) if ts else None


def counterfactual(scn: Any, profiles: Mapping[str, Any], limits: Mapping[str, VehicleLimits], jsbsim: Mapping[str, Any],
                   linear: Mapping[str, Any] | None) -> dict[str, Any]:
    """The counterfactual section of the JSBSim world (jsbsim, linear: the worlds' report dicts)."""

    f_max, f_p99 = covering_bounds(jsbsim["disturbance_audit"])
    out: dict[str, Any] = {"f_w_max_mps2": f_max, "f_w_p99_mps2": f_p99,
                           "assumed_f_w_mps2": {v: limits[v].f_w_mps2 for v in f_max}}
    if not f_max:
        out["statement"] = "No planner step was audited: there is no bound to infer."
        return out
    if all(f_max[v] <= limits[v].f_w_mps2 * (1 + 1e-6) for v in f_max):
        out["statement"] = "The assumed bound covered every step: the run was flown under its guarantee."
        out["needed"] = False
        return out
    bound = {v: replace(lim, f_w_mps2=max(f_max.get(v, lim.f_w_mps2), lim.f_w_mps2)) for v, lim in limits.items()}
    margins = {v: 3 * math.sqrt(2) * b.f_w_mps2 for v, b in bound.items()}
    out["force_margin_mps2"] = margins
    out["needed"] = True
    out["planner_wind_mps"] = [scn.simulation.wind.east_mps, scn.simulation.wind.north_mps]
    try:
        # the JSBSim world's planning problem (its speed band in the steady wind), flown on the linear model
        lin = run_one_world(scn, "linear", dict(profiles), limits=bound, planner_wind=True)
    except ValueError as exc:
        out.update(feasible=False, reason=" ".join(str(exc).split()),
                   statement=f"No feasible bound exists for this airframe at L = {scn.planner.separation_L_m:g} m: "
                             f"with F_w up to {max(f_max.values()):.3g} m/s^2 the robust margins leave no room "
                             f"({' '.join(str(exc).split())}).")
        return out
    an = analyse(lin, context_for(scn, bound))
    h = an.health
    feasible = h["infeasible"] == 0 and h["candidate_infeasible"] == 0
    base_t = _mean_arrival(linear["arrivals"]) if linear else None
    cf_t = _mean_arrival(an.to_dict()["arrivals"])
    cost = (cf_t - base_t) if (cf_t is not None and base_t is not None) else None
    out.update(feasible=feasible, verdict=an.verdict.verdict, infeasible=h["infeasible"],
               arrived=sum(1 for a in an.arrivals.values() if a["reached"]), of=len(an.arrivals),
               min_separation_m=an.min_separation_m, mean_arrival_s=cf_t, arrival_cost_s=cost)
    fw = ", ".join(f"{v} {x:.3g}" for v, x in f_max.items())
    if feasible and out["arrived"] == out["of"]:
        cost_text = (f"at a cost of {cost:+.1f} s of mean arrival time in the linear twin" if cost is not None else
                     f"with a mean arrival time of {cf_t:.1f} s in the linear twin (this run flew no linear twin "
                     f"with the assumed bound to compare with)")
        out["statement"] = (f"This run would have been guaranteed with F_w = {fw} m/s^2 (max over its steps; p99 "
                            f"{', '.join(f'{v} {x:.3g}' for v, x in f_p99.items())}), {cost_text}.")
    else:
        out["statement"] = (f"With F_w = {fw} m/s^2 (the bound that covers this run) the planner is not feasible at "
                            f"L = {scn.planner.separation_L_m:g} m: {h['infeasible']} infeasible sub-problems, "
                            f"{out['arrived']}/{out['of']} arrived in the linear twin.")
    return out
