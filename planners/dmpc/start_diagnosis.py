"""Why the first planning problem has no robust feasible plan, and what would give it one.

The guarantee is recursive: it begins only when the first problem is feasible. When the initialisation
(planners/dmpc/initialisation.py, planners/dmpc/routes/route_planner.py) leaves vehicles without a feasible
plan at the first step, :func:`diagnose_start` looks for the constraint that binds, in this order:

1. **The vehicle's own envelope**: its start speed against the speed band after the robust margins
   (v_min + c(1) .. V - c(1), reachable in one step with the force left, F - d(0) = F).
2. **A pair that cannot be kept apart**: the two vehicles alone, both free, every terminal set relaxed to
   "ends anywhere or arrives" (:func:`escape_status`). That problem keeps only constraints every start of
   theirs must meet (dynamics, tightened speed, minimum speed and force polygons, the centralized pair
   margins L' + a_p(j) + a_q(j) of the initial solution, the widest avoidance of the planner: eight faces,
   planners/dmpc/routes/route_avoidance.py), so its infeasibility *proves* that no start exists. The
   suggested fix is the least distance (in steps of ``_STEP_M``) by which starting one of the two further
   back along its heading makes the pair feasible.
3. **The whole team** (up to ``_JOINT_MAX`` vehicles) in the same relaxation: infeasible proves it.
4. Otherwise: not proven; the vehicles nearest on their start courses are named.

Everything here is deterministic (work-bounded HiGHS solves, fixed seeds): the same start gives the same
diagnosis.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from planners.dmpc.plumbing import pair_bounds, pair_separation, plan_tolerance
from planners.dmpc.problem import Build, VehicleModel, add_vehicle
from planners.dmpc.routes.route_avoidance import FACES8, NORM1
from planners.milp.container import Budget

# Node budget of one escape MILP (a pair over the whole horizon): proofs of the cases measured took
# under 200 nodes.
_NODES = 2000
# The start offsets tried for a fix (m): _STEP_M, 2 _STEP_M, ... up to _MAX_OFFSET_M.
_STEP_M = 250.0
_MAX_OFFSET_M = 4000.0
# The whole team's relaxed problem is tried only up to this many vehicles (its MILP grows with the pairs).
_JOINT_MAX = 8


@dataclass(frozen=True)
class StartDiagnosis:
    """The outcome: vehicles (those without a plan), binding (the constraint: 'speed band',
    'separation', 'not proven'), blocked_by (per vehicle, the vehicles that block it), proven (no start
    exists, by a certificate), fix (what would make it feasible), message (one paragraph for people)."""

    vehicles: tuple[str, ...]
    binding: str
    proven: bool
    fix: str
    message: str
    blocked_by: dict[str, list[str]] = field(default_factory=dict)

    def as_info(self) -> dict:
        return {"feasible": False, "vehicles": list(self.vehicles), "binding": self.binding,
                "blocked_by": {k: list(v) for k, v in self.blocked_by.items()}, "proven": self.proven,
                "fix": self.fix, "message": self.message}


def speed_band(vm: VehicleModel) -> tuple[float, float]:
    """(lo, hi) m/s: the start speeds from which step 1 can be inside the tightened band
    [v_min + c(1), V - c(1)] with the whole force F for one step."""
    c1, reach = vm.margins.c_at(1), vm.limits.f_max_mps2 * vm.T_s
    lo = vm.limits.v_min_mps + c1 - reach if vm.limits.v_min_mps > 0 else 0.0
    return max(lo, 0.0), vm.limits.v_max_mps - c1 + reach


def pair_rows8(bd: Build, vp, vq, Lb: np.ndarray) -> None:
    """Eight-face sampled avoidance between two vehicles' variables over every interval both fly."""
    m = bd.milp
    n = min(vp.H, vq.H) + 1
    thr = Lb[:n, None] * NORM1[None, :]
    lo, hi = vp.lo[:n] - vq.hi[:n], vp.hi[:n] - vq.lo[:n]
    a, b = lo[:, None, :] * FACES8[None], hi[:, None, :] * FACES8[None]
    mins, maxs = np.sum(np.minimum(a, b), axis=2), np.sum(np.maximum(a, b), axis=2)
    for j in range(n - 1):
        if np.any((mins[j] >= thr[j]) & (mins[j + 1] >= thr[j + 1])):
            continue  # some face holds whatever they do
        act = vp.act(j) + vq.act(j)
        faces = [f for f in range(8) if maxs[j, f] >= thr[j, f] - bd.tol and maxs[j + 1, f] >= thr[j + 1, f] - bd.tol]
        zc = [int(c) for c in m.add_binaries(len(faces))]
        for z, f in zip(zc, faces):
            nf = FACES8[f]
            for t in (j, j + 1):
                M = thr[t, f] - mins[t, f]
                if M > 0:
                    m.add_row([vp.xcols[t, 0], vp.xcols[t, 1], vq.xcols[t, 0], vq.xcols[t, 1], z],
                              [nf[0], nf[1], -nf[0], -nf[1], -M], lo=float(thr[t, f] - M))
        # sum z >= act_p + act_q - 1: a face while both still fly the interval
        m.add_row(zc + act, [1.0] * len(zc) + [-1.0] * len(act), lo=-1.0)


def escape_status(planner, names: list[str], x: dict, goals: dict) -> str:
    """'feasible', 'infeasible' (proven) or 'unknown' (budget) for the vehicles ``names`` alone at states
    ``x``, each free to end anywhere or to arrive: a relaxation of every start they can have."""
    setup, opts, models = planner.setup, planner.opts, planner.models
    bd = Build(tol=planner.tol)
    G_plan = plan_tolerance(setup, opts)
    vvs = []
    for p in names:
        vv = add_vehicle(bd, models[p], x[p], goals[p], G_plan, setup.horizon, input_weight=0.0, open_terminal=True)
        if vv is None:
            return "infeasible"
        oc = int(bd.milp.add_binaries(1)[0])
        vv.open_cols.append(oc)
        ends = list(vv.bcols.values()) + [oc]
        bd.milp.add_row(ends, np.ones(len(ends)), lo=1.0, hi=1.0)
        vvs.append(vv)
    for i in range(len(vvs)):
        for k in range(i + 1, len(vvs)):
            Lb = pair_bounds(setup, models[names[i]], models[names[k]], 0, setup.horizon + 1)
            pair_rows8(bd, vvs[i], vvs[k], Lb)
    bd.milp.cost = [0.0] * len(bd.milp.cost)  # feasibility only: the first incumbent answers
    res = bd.milp.solve(Budget(max_nodes=_NODES), 1.0, seed=setup.seed, highs_options=opts.highs_options)
    if res.x is not None:
        return "feasible"
    return "infeasible" if res.status == "Infeasible" else "unknown"


def _closest(x: dict, p: str, q: str) -> tuple[float, float, float, float]:
    """(inf-norm distance now m, closing speed m/s, time s and inf-norm distance m of the closest
    approach on their start courses) of p and q."""
    d, dv = x[p][:2] - x[q][:2], x[p][2:] - x[q][2:]
    t = max(0.0, -float(d @ dv) / max(float(dv @ dv), 1e-12))
    closing = -float(d @ dv) / max(float(np.linalg.norm(d)), 1e-12)
    return float(np.max(np.abs(d))), closing, t, float(np.max(np.abs(d + t * dv)))


def _moved_back(x: dict, p: str, dist: float) -> dict:
    y = dict(x)
    v = x[p][2:]
    y[p] = np.concatenate([x[p][:2] - dist * v / max(float(np.linalg.norm(v)), 1e-12), v])
    return y


def _offset_fix(planner, p: str, q: str, x: dict, goals: dict) -> tuple[str, float] | None:
    """(vehicle, distance m): the least start offset back along its heading, of p or q, that makes the
    pair feasible (p tried first at each distance); None up to _MAX_OFFSET_M."""
    for dist in np.arange(_STEP_M, _MAX_OFFSET_M + 1e-9, _STEP_M):
        for v in (p, q):
            if escape_status(planner, [p, q], _moved_back(x, v, float(dist)), goals) == "feasible":
                return v, float(dist)
    return None


def _speed_message(vm: VehicleModel, p: str, s: float) -> StartDiagnosis | None:
    lo, hi = speed_band(vm)
    if lo - 1e-9 <= s <= hi + 1e-9:
        return None
    c1 = vm.margins.c_at(1)
    fix = f"start {p} at a speed within {lo:.1f}-{hi:.1f} m/s"
    return StartDiagnosis((p,), "speed band", True, fix,
                          f"{p} starts at {s:.1f} m/s, outside the speed band after the robust margins "
                          f"({vm.limits.v_min_mps:.1f} + {c1:.2f} to {vm.limits.v_max_mps:.1f} - {c1:.2f} m/s at step 1, "
                          f"reachable from {lo:.1f}-{hi:.1f} m/s with the force F = {vm.limits.f_max_mps2:g} m/s^2 "
                          f"in one step of {vm.T_s:g} s): {fix}.")


def diagnose_start(planner, stuck: list[str], active: list[str], x: dict, goals: dict) -> StartDiagnosis:
    """The diagnosis of a first step that left ``stuck`` without a feasible plan (see the module doc)."""
    setup, models = planner.setup, planner.models
    for p in stuck:
        got = _speed_message(models[p], p, float(np.linalg.norm(x[p][2:] - models[p].wind)))
        if got is not None:
            return got
    for p in stuck:
        if escape_status(planner, [p], x, goals) == "infeasible":
            return StartDiagnosis((p,), "own envelope", True, f"a start of {p} inside its envelope",
                                  f"{p} has no plan inside its own speed, minimum-speed and force polygons "
                                  f"(after the robust margins) from its start state, whatever the others do.")
    near = {p: sorted((q for q in active if q != p), key=lambda q: _closest(x, p, q)[3]) for p in stuck}
    for p in stuck:
        for q in near[p]:
            if escape_status(planner, [p, q], x, goals) != "infeasible":
                continue
            d0, closing, t, dmin = _closest(x, p, q)
            Lp = pair_separation(setup, models[p], models[q]) + models[p].margins.a[-1] + models[q].margins.a[-1]
            left = min(models[v].limits.f_max_mps2 - models[v].margins.d_at(2) for v in (p, q))
            fx = _offset_fix(planner, p, q, x, goals)
            fix = (f"starting {fx[0]} {fx[1] / 1000:.2f} km further back along its heading gives this pair a "
                   "plan (the others not checked)" if fx else
                   f"start {p} and {q} more than {_MAX_OFFSET_M / 1000:.0f} km further apart")
            msg = (f"{p} and {q} cannot be kept apart: they start {d0:.0f} m apart (inf-norm), closing at "
                   f"{closing:.1f} m/s, {dmin:.0f} m at {t:.0f} s on their start courses, and the force left after "
                   f"the robust margins ({left:.2f} m/s^2) cannot open the {Lp:.0f} m the planner needs "
                   f"(L' + margins) in time (proven: the pair alone, any terminal state, has no plan); {fix}.")
            return StartDiagnosis(tuple(stuck), "separation", True, fix, msg, {p: [q]})
    blocked = {p: near[p][:2] for p in stuck}
    names = ", ".join(stuck)
    by = "; ".join(f"{p} nearest {', '.join(v)}" for p, v in blocked.items() if v)
    if len(active) <= _JOINT_MAX and escape_status(planner, list(active), x, goals) == "infeasible":
        fix = f"the starts of {names} further from the others"
        return StartDiagnosis(tuple(stuck), "separation", True, fix,
                              f"the {len(active)} vehicles cannot all be kept apart ({by}; proven: all of them "
                              f"together, any terminal state, have no plan, though every pair has); try {fix}.", blocked)
    fix = f"a horizon longer than {setup.horizon}, or the starts of {names} further from the others"
    return StartDiagnosis(tuple(stuck), "not proven", False, fix,
                          f"no feasible start found for {names} ({by}): the initialisation found none, but no "
                          f"vehicle, pair or the whole team is provably infeasible (with any terminal state they "
                          f"have plans), so one may exist; try {fix}.", blocked)


def start_info(planner, stats, active: list[str], x: dict, goals: dict) -> dict | None:
    """PlannerOutput.info['start'] of a first step: None when every vehicle has a feasible plan, else
    the diagnosis (:class:`StartDiagnosis`.as_info)."""
    stuck = [st.vehicle for st in stats if st.infeasible]
    if not stuck:
        return None
    return diagnose_start(planner, list(dict.fromkeys(stuck)), list(active), x, goals).as_info()
