"""The trajectory MILP shared by DMPC and centralized MPC, the candidate solution and the checks.

Per vehicle p over a horizon of H steps (variables x_0..x_H, u_0..u_{H-1}; x_0 is the measured state):

* dynamics  x_{j+1} = A x_j + B u_j (ZOH double integrator, planners/linear_model.py);
* speed     G v_j <= V - c(j), j = 1..H;  force  G u_j <= F - d(j), j = 0..H-1 (polygons, unit rows);
* optional minimum speed: for every j >= 1 at least one face of an inner polygon with
  g_i . v_j >= V_min + c(j) (binaries, one per face and step, only where the face is reachable);
* variable arrival: binaries b_j (sum = 1), cost sum j b_j = T_p, terminal box
  ||r_{T_p} - g||_inf <= G - a(T_p) (big-M);
* avoidance against another vehicle for every step (interval) j -> j+1 that both are still in the
  problem: one face of the box ||r_p - r_q||_inf >= L' + b_pq must hold at BOTH ends of the interval
  (the same face, so the straight-ish path between samples cannot cut a corner of the box; see
  planners/margins.py:sampled_separation). One binary per face and interval, only for faces that are
  reachable; no binaries at all where reachability proves one face holds (the pair cannot come within
  L' there). big-M values are the tight ones from the reach boxes.
* a small secondary cost on sum |u| (scaled so that it can never buy a later arrival step).

Plans are truncated at their arrival step: after arrival the vehicle leaves the problem.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from planners.base import VehicleLimits
from planners.linear_model import (deadbeat_gain, double_integrator, polygon, polygon_axis_extent,
                                   polygon_vertices, simulate)
from planners.margins import Margins, robust_margins
from planners.milp import INF, Milp

# Sign/axis of the four faces of the inf-norm exclusion box: s * (r_p - r_q)[axis] >= L' + b.
FACES = ((0, 1.0), (0, -1.0), (1, 1.0), (1, -1.0))


@dataclass(frozen=True)
class VehicleModel:
    """Everything about one vehicle that is fixed for a run (built once).

    G: outer polygon normals (n, 2); G_in: inner polygon normals for the minimum speed (or None).
    v_axis_mps / f_axis_mps2: per-axis extents of the speed / force polygons.
    """

    name: str
    limits: VehicleLimits
    T_s: float
    N: int
    G: np.ndarray
    G_in: np.ndarray | None
    margins: Margins
    v_axis_mps: float
    f_axis_mps2: float
    v_radius_mps: float
    A: np.ndarray
    B: np.ndarray
    K: np.ndarray

    @property
    def LK(self) -> np.ndarray:
        return self.A + self.B @ self.K


def make_vehicle_model(name: str, limits: VehicleLimits, T_s: float, N: int, n_sides: int = 8,
                       n_inner: int = 8) -> VehicleModel:
    if limits.v_max_mps <= 0 or limits.f_max_mps2 <= 0:
        raise ValueError(f"vehicle {name}: v_max_mps and f_max_mps2 must be > 0")
    if limits.v_min_mps < 0 or limits.v_min_mps >= limits.v_max_mps:
        raise ValueError(f"vehicle {name}: need 0 <= v_min_mps < v_max_mps, got {limits.v_min_mps}")
    G = polygon(n_sides)
    A, B = double_integrator(T_s)
    K = deadbeat_gain(T_s)
    m = robust_margins(T_s, limits.f_w_mps2, N)
    if limits.f_max_mps2 - m.d[-1] <= 0:
        raise ValueError(
            f"vehicle {name}: force bound F={limits.f_max_mps2} m/s^2 leaves no room for the disturbance "
            f"margin d={m.d[-1]:.3g} m/s^2 (F_w={limits.f_w_mps2}); lower f_w_mps2")
    if limits.v_max_mps - m.c[-1] <= limits.v_min_mps + (m.c[-1] if limits.v_min_mps > 0 else 0.0):
        raise ValueError(f"vehicle {name}: speed band too narrow for the disturbance margin c={m.c[-1]:.3g} m/s")
    G_in = polygon(n_inner) if limits.v_min_mps > 0 else None
    return VehicleModel(
        name=name, limits=limits, T_s=T_s, N=N, G=G, G_in=G_in, margins=m,
        v_axis_mps=polygon_axis_extent(G, limits.v_max_mps),
        f_axis_mps2=polygon_axis_extent(G, limits.f_max_mps2),
        v_radius_mps=float(np.max(np.linalg.norm(polygon_vertices(G, limits.v_max_mps), axis=1))),
        A=A, B=B, K=K,
    )


@dataclass
class Traj:
    """A trajectory on the current grid: states xs (n+1, 4), inputs us (n, 2), arrival step (= n)."""

    xs: np.ndarray
    us: np.ndarray

    @property
    def arrival(self) -> int:
        return int(self.us.shape[0])


def reach_boxes(vm: VehicleModel, x0: np.ndarray, H: int, loose: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Per-axis position bounds lo, hi (H+1, 2) (m) that every plan satisfying the envelope respects.

    From the force bound: r_j - r_0 - v_0 j T in +-F_axis (jT)^2 / 2; from the speed bound:
    r_j - r_0 = T (v_0/2 + v_1 + .. + v_{j-1} + v_j/2) with |v_i| <= V_axis. ``loose`` inflates both
    (used by the softened re-solve, where the envelope rows may be violated).
    """
    j = np.arange(H + 1, dtype=float)[:, None]
    T = vm.T_s
    r0, v0 = x0[:2][None, :], x0[2:][None, :]
    fa = vm.f_axis_mps2 * (3.0 if loose else 1.0)
    va = max(vm.v_axis_mps, float(np.max(np.abs(x0[2:])))) * (2.0 if loose else 1.0)
    c = r0 + v0 * j * T
    half = fa * (j * T) ** 2 / 2.0
    lo_a, hi_a = c - half, c + half
    jj = np.maximum(j - 0.5, 0.0)
    lo_v = r0 + T * (v0 / 2.0 * (j > 0) - jj * va)
    hi_v = r0 + T * (v0 / 2.0 * (j > 0) + jj * va)
    lo, hi = np.maximum(lo_a, lo_v), np.minimum(hi_a, hi_v)
    lo[0] = hi[0] = x0[:2]
    hi = np.maximum(hi, lo)
    return lo, hi


@dataclass
class VehVars:
    vm: VehicleModel
    H: int
    x0: np.ndarray
    goal: np.ndarray
    xcols: np.ndarray  # (H+1, 4)
    ucols: np.ndarray  # (H, 2)
    tcols: np.ndarray | None  # (H, 2) |u| bounds
    bcols: dict  # arrival step j -> column
    lo: np.ndarray
    hi: np.ndarray
    plo: np.ndarray | None = None  # pruning boxes: forward reach ∩ backward reach from the goal box
    phi: np.ndarray | None = None

    def act(self, j: int) -> list[int]:
        """Arrival columns with index >= j+1 (their sum is 1 iff interval j -> j+1 is flown)."""
        return [c for i, c in self.bcols.items() if i >= j + 1]


@dataclass
class Build:
    """A MILP under construction plus the bookkeeping needed for MIP starts and extraction."""

    milp: Milp = field(default_factory=Milp)
    vehicles: list = field(default_factory=list)
    row_bin: dict = field(default_factory=dict)  # big-M row -> its binary column
    groups: list = field(default_factory=list)  # lists of binary columns, one of which is set
    fixed_bins: list = field(default_factory=list)  # avoidance/min-speed binary columns
    soft: bool = False
    slacks: dict = field(default_factory=dict)  # family -> slack column (softened re-solve only)
    infeasible_reason: str | None = None
    n_bin_avoid: int = 0
    n_bin_speed: int = 0
    n_pairs_pruned: int = 0
    n_intervals: int = 0
    # Pruning tolerance (m, m/s), the numeric check's: a face, arrival step or minimum-speed face is
    # dropped as impossible only when it misses its bound by more than tol, and reach boxes are widened
    # by tol. Worst-case disturbances put the realised separation exactly on the tightened bound; without
    # it one rounding error prunes every face and the MILP is infeasible although the check passes.
    tol: float = 0.0

    # cost per unit of slack (a fraction of the row's own scale: V, F, V_min, G or L' + b); all far above
    # the arrival cost, ordered so that physics (force) is given up last and the goal box first
    SLACK_COST = {"force": 1e5, "avoid": 1e4, "speed": 1e3, "min_speed": 1e3, "terminal": 1e2}

    def slack(self, family: str) -> int | None:
        if not self.soft:
            return None
        if family not in self.slacks:
            self.slacks[family] = int(self.milp.add_vars(1, 0.0, INF, cost=self.SLACK_COST[family])[0])
        return self.slacks[family]

    def add_bigm_rows(self, cols_list, vals_list, lo_list, bin_cols) -> None:
        m = self.milp
        for cols, vals, lo, bc in zip(cols_list, vals_list, lo_list, bin_cols):
            self.row_bin[m.n_rows] = bc
            m.add_row(cols, vals, lo=lo)


def add_vehicle(bd: Build, vm: VehicleModel, x0: np.ndarray, goal: np.ndarray, G_tol: float, H: int,
                jmax: int | None = None, input_weight: float = 0.5, soft: bool = False) -> VehVars | None:
    """Add one vehicle's variables and own constraints; returns None (and sets the reason) when the
    goal box cannot be reached within H steps."""
    m = bd.milp
    T = vm.T_s
    lim = vm.limits
    mg = vm.margins
    x0 = np.asarray(x0, float)
    goal = np.asarray(goal, float)
    tol = bd.tol
    lo, hi = reach_boxes(vm, x0, H, loose=soft)
    lo[1:] -= tol
    hi[1:] += tol
    jmax = H if jmax is None else min(H, jmax)
    # arrival steps that the reach boxes allow
    js = []
    for j in range(1, jmax + 1):
        gt = G_tol - mg.a_at(j)
        if gt <= 0:
            continue
        if np.all(lo[j] <= goal + gt + tol) and np.all(hi[j] >= goal - gt - tol):
            js.append(j)
    if not js and soft:
        js = list(range(1, jmax + 1))  # the terminal box is softened: any arrival step, at a price
    if not js:
        bd.infeasible_reason = f"{vm.name}: goal box not reachable within {jmax} steps"
        return None
    xlb = np.full((H + 1, 4), -INF)
    xub = np.full((H + 1, 4), INF)
    xlb[0] = xub[0] = x0
    if not soft:  # (soft: a MIP start off the envelope must not clash with column bounds)
        xlb[1:, :2], xub[1:, :2] = lo[1:], hi[1:]
    xcols = m.add_vars(4 * (H + 1), xlb.ravel(), xub.ravel()).reshape(H + 1, 4)
    ucols = m.add_vars(2 * H).reshape(H, 2)
    if soft:
        bd.soft = True

    # dynamics: x_{j+1} - A x_j - B u_j = 0, written per axis
    J = np.arange(H)
    for ax in range(2):
        rows = np.repeat(np.arange(H), 4)
        cols = np.column_stack([xcols[J + 1, ax], xcols[J, ax], xcols[J, 2 + ax], ucols[J, ax]]).ravel()
        vals = np.tile([1.0, -1.0, -T, -0.5 * T * T], H)
        m.add_rows(rows, cols, vals, 0.0, 0.0)
        rows = np.repeat(np.arange(H), 3)
        cols = np.column_stack([xcols[J + 1, 2 + ax], xcols[J, 2 + ax], ucols[J, ax]]).ravel()
        vals = np.tile([1.0, -1.0, -T], H)
        m.add_rows(rows, cols, vals, 0.0, 0.0)

    G = vm.G
    n = G.shape[0]
    # speed polygon at j = 1..H, force polygon at j = 0..H-1
    for kind, cols_of, rng, bound, marg in (
        ("v", lambda j: xcols[j, 2:], range(1, H + 1), lim.v_max_mps, mg.c_at),
        ("u", lambda j: ucols[j], range(0, H), lim.f_max_mps2, mg.d_at),
    ):
        jl = list(rng)
        if not jl:
            continue
        nr = len(jl) * n
        rows = np.repeat(np.arange(nr), 2)
        cols = np.concatenate([np.tile(cols_of(j), n) for j in jl])
        vals = np.tile(G.ravel(), len(jl))
        hi_r = np.concatenate([np.full(n, bound - marg(j)) for j in jl])
        s = bd.slack("speed" if kind == "v" else "force")
        if s is not None:
            rows = np.concatenate([rows, np.arange(nr)])
            cols = np.concatenate([cols, np.full(nr, s)])
            vals = np.concatenate([vals, np.full(nr, -bound)])
        m.add_rows(rows, cols, vals, -INF, hi_r)

    # secondary cost: sum |u|, total weight < 1 step so it never trades against arrival
    tcols = None
    if input_weight > 0:
        w = input_weight / (2.0 * H * max(lim.f_max_mps2, 1e-9))
        tcols = m.add_vars(2 * H, 0.0, INF, cost=w).reshape(H, 2)
        for sign in (1.0, -1.0):
            rows = np.repeat(np.arange(2 * H), 2)
            cols = np.column_stack([ucols.ravel(), tcols.ravel()]).ravel()
            vals = np.tile([sign, -1.0], 2 * H)
            m.add_rows(rows, cols, vals, -INF, 0.0)

    # minimum speed: outside the inner polygon at every step, only reachable faces get binaries
    s = bd.slack("min_speed")
    if vm.G_in is not None:
        vmin = lim.v_min_mps
        v0 = x0[2:]
        for j in range(1, H + 1):
            thr = vmin + mg.c_at(j)
            half = vm.f_axis_mps2 * j * T * (3.0 if soft else 1.0)
            vlo = np.maximum(v0 - half, -vm.v_axis_mps * (2.0 if soft else 1.0))
            vhi = np.minimum(v0 + half, vm.v_axis_mps * (2.0 if soft else 1.0))
            vlo = np.minimum(vlo, vhi)
            ctr, hw = (vlo + vhi) / 2, (vhi - vlo) / 2
            gmin = vm.G_in @ ctr - np.abs(vm.G_in) @ hw
            gmax = vm.G_in @ ctr + np.abs(vm.G_in) @ hw
            # tighter: |v_j - v_0|_2 <= T sum_i F_rad(i), F_rad the vertex radius of the force polygon
            f_rad = (lim.f_max_mps2 - np.array([mg.d_at(i) for i in range(j)])) / np.cos(np.pi / n)
            rj = T * float(np.sum(f_rad)) * (3.0 if soft else 1.0)
            gmin = np.maximum(gmin, vm.G_in @ v0 - rj)
            gmax = np.minimum(gmax, vm.G_in @ v0 + rj)
            if np.any(gmin >= thr):
                continue  # some face holds for every reachable velocity: no binary needed
            faces = [i for i in range(vm.G_in.shape[0]) if gmax[i] >= thr - tol]
            if not faces and s is None:
                bd.infeasible_reason = f"{vm.name}: minimum speed unreachable at step {j}"
                return None
            if not faces:
                faces = list(range(vm.G_in.shape[0]))
            ycols = m.add_binaries(len(faces))
            bd.n_bin_speed += len(faces)
            for yc, i in zip(ycols, faces):
                M = thr - gmin[i] + (2.0 * vmin if s is not None else 0.0)
                cols = [xcols[j, 2], xcols[j, 3], yc] + ([s] if s is not None else [])
                vals = [vm.G_in[i, 0], vm.G_in[i, 1], -M] + ([vmin] if s is not None else [])
                bd.add_bigm_rows([cols], [vals], [thr - M], [int(yc)])
            m.add_row(ycols, np.ones(len(faces)), lo=1.0)
            bd.groups.append([int(c) for c in ycols])
            bd.fixed_bins.extend(int(c) for c in ycols)

    # arrival binaries and the tightened terminal box
    s = bd.slack("terminal")
    bcols = {}
    bc = m.add_vars(len(js), 0.0, 1.0, cost=np.array(js, float), integer=True)
    for j, c in zip(js, bc):
        bcols[j] = int(c)
    m.add_row(bc, np.ones(len(js)), lo=1.0, hi=1.0)
    for j, c in bcols.items():
        gt = G_tol - mg.a_at(j)
        for ax in range(2):
            for sign in (1.0, -1.0):
                # sign (r - g) <= gt + M (1 - b)  ->  sign r + M b <= sign g + gt + M
                worst = (hi[j, ax] - goal[ax]) if sign > 0 else (goal[ax] - lo[j, ax])
                M = max(worst - gt, 0.0)
                if M == 0.0:
                    continue
                cols = [xcols[j, ax], c] + ([s] if s is not None else [])
                vals = [sign, M] + ([-G_tol] if s is not None else [])
                m.add_row(cols, vals, hi=sign * goal[ax] + gt + M)
    # While an interval j -> j+1 is flown the vehicle has not arrived, so it can still reach the goal box
    # by step H: ||r_t - g||_inf <= G + (H - t) V_axis T. Valid for pruning decisions (skipping an interval,
    # dropping a face), not for big-M values (those must hold for post-arrival tails too).
    back = G_tol + (H - np.arange(H + 1))[:, None] * T * (vm.v_axis_mps * (2.0 if soft else 1.0))
    plo = np.maximum(lo, goal[None, :] - back)
    phi = np.minimum(hi, goal[None, :] + back)
    phi = np.maximum(phi, plo)
    vv = VehVars(vm=vm, H=H, x0=x0, goal=goal, xcols=xcols, ucols=ucols, tcols=tcols, bcols=bcols,
                 lo=lo, hi=hi, plo=plo, phi=phi)
    bd.vehicles.append(vv)
    return vv


def add_avoidance(bd: Build, vp: VehVars, Lb: np.ndarray, *, rq: np.ndarray | None = None,
                  T_q: int | None = None, vq: VehVars | None = None) -> bool:
    """Avoidance of vehicle p against a fixed trajectory rq (grid positions, arrival T_q) or against
    another vehicle's variables vq. Lb[j] = L' + b_pq(j) (m). Returns False if provably infeasible."""
    m = bd.milp
    s = bd.slack("avoid")
    if vq is None:
        n_int = min(vp.H, T_q)
    else:
        n_int = min(vp.H, vq.H)
    any_bin = False
    for j in range(n_int):
        bd.n_intervals += 1
        pts = (j, j + 1)
        # min / max of s*(r_p - r_q)[ax] at each point, from the reach boxes
        guaranteed = None
        possible = []
        mins = {}
        for f, (ax, sg) in enumerate(FACES):
            ok_all, poss_all = True, True
            for t in pts:
                if vq is None:
                    dlo, dhi = vp.lo[t, ax] - rq[t, ax], vp.hi[t, ax] - rq[t, ax]
                    plo, phi = vp.plo[t, ax] - rq[t, ax], vp.phi[t, ax] - rq[t, ax]
                else:
                    dlo, dhi = vp.lo[t, ax] - vq.hi[t, ax], vp.hi[t, ax] - vq.lo[t, ax]
                    plo, phi = vp.plo[t, ax] - vq.phi[t, ax], vp.phi[t, ax] - vq.plo[t, ax]
                mn = dlo if sg > 0 else -dhi  # for big-M: every value the variables can take
                pmn, pmx = (plo, phi) if sg > 0 else (-phi, -plo)  # while the interval is flown
                mins[(f, t)] = mn
                if pmn < Lb[t]:  # (no tolerance: a face is taken as certain only when it is)
                    ok_all = False
                if pmx < Lb[t] - bd.tol:
                    poss_all = False
            if ok_all:
                guaranteed = f
                break
            if poss_all:
                possible.append(f)
        if guaranteed is not None:
            bd.n_pairs_pruned += 1
            continue
        act_p = vp.act(j)
        act_q = vq.act(j) if vq is not None else []
        if vq is not None and not act_q:
            continue
        if not act_p:
            continue
        if not possible and s is None:
            # no face can hold: p (or q) must have arrived before this interval
            cols = act_p + act_q
            m.add_row(cols, np.ones(len(cols)), hi=1.0 if vq is not None else 0.0)
            continue
        if not possible:
            possible = list(range(4))
        zc = m.add_binaries(len(possible))
        bd.n_bin_avoid += len(possible)
        any_bin = True
        for z, f in zip(zc, possible):
            ax, sg = FACES[f]
            for t in pts:
                M = Lb[t] - mins[(f, t)] + (2.0 * Lb[t] if s is not None else 0.0)
                if M <= 0:
                    continue
                if vq is None:
                    cols = [vp.xcols[t, ax], z]
                    vals = [sg, -M]
                    lo = Lb[t] + sg * rq[t, ax] - M
                else:
                    cols = [vp.xcols[t, ax], vq.xcols[t, ax], z]
                    vals = [sg, -sg, -M]
                    lo = Lb[t] - M
                if s is not None:
                    cols = cols + [s]
                    vals = vals + [Lb[t]]
                bd.add_bigm_rows([cols], [vals], [lo], [int(z)])
        # cover row: sum z >= act_p (+ act_q - 1)
        cols = list(zc) + act_p + act_q
        vals = [1.0] * len(zc) + [-1.0] * len(act_p) + [-1.0] * len(act_q)
        m.add_row(cols, vals, lo=-1.0 if vq is not None else 0.0)
        bd.groups.append([int(c) for c in zc])
        bd.fixed_bins.extend(int(c) for c in zc)
    return True


def start_vector(bd: Build, trajs: list[Traj]) -> np.ndarray | None:
    """A full MIP start from one trajectory per vehicle in bd.vehicles (None if it does not fit)."""
    m = bd.milp
    x = np.zeros(m.n_cols)
    for vv, tr in zip(bd.vehicles, trajs):
        n = tr.arrival
        if n > vv.H or n not in vv.bcols:
            return None
        xs = np.vstack([tr.xs, np.repeat(tr.xs[-1:], vv.H - n, axis=0)])
        us = np.vstack([tr.us, np.zeros((vv.H - n, 2))])
        # past arrival: coast at constant velocity (positions follow the dynamics)
        for j in range(n, vv.H):
            xs[j + 1, :2] = xs[j, :2] + vv.vm.T_s * xs[j, 2:]
        x[vv.xcols.ravel()] = xs.ravel()
        x[vv.ucols.ravel()] = us.ravel()
        if vv.tcols is not None:
            x[vv.tcols.ravel()] = np.abs(us).ravel()
        for j, c in vv.bcols.items():
            x[c] = 1.0 if j == n else 0.0
    for c in bd.slacks.values():
        x[c] = 0.0
    # set every avoidance / min-speed binary to 1, find the big-M rows that then fail
    fb = np.array(bd.fixed_bins, dtype=np.int64)
    if fb.size:
        x[fb] = 1.0
        A = m.matrix()
        lo, _ = m.row_bounds()
        ax = A @ x
        bad = np.nonzero(ax < lo - 1e-9)[0]
        for r in bad:
            c = bd.row_bin.get(int(r))
            if c is not None:
                x[c] = 0.0
        viol = {}
        if bd.soft:
            for r in bad:
                c = bd.row_bin.get(int(r))
                if c is not None:
                    viol[c] = max(viol.get(c, 0.0), float(lo[r] - ax[r]))
        for g in bd.groups:
            on = [c for c in g if x[c] > 0.5]
            for c in g:
                x[c] = 0.0
            if on:
                x[on[0]] = 1.0
            elif bd.soft and g:
                x[min(g, key=lambda c: viol.get(c, 0.0))] = 1.0
    if bd.soft and bd.slacks:
        # the smallest slack per family that makes every row hold
        A = m.matrix().tocsr()
        lo, hi = m.row_bounds()
        ax = A @ x
        need = {c: 0.0 for c in bd.slacks.values()}
        for r in np.nonzero((ax < lo - 1e-9) | (ax > hi + 1e-9))[0]:
            row = A.getrow(int(r))
            for c, a in zip(row.indices, row.data):
                if c in need and a != 0.0:
                    v = (lo[r] - ax[r]) / a if ax[r] < lo[r] else (ax[r] - hi[r]) / -a
                    if v > 0:
                        need[c] = max(need[c], v * (1.0 + 1e-9) + 1e-12)
        for c, v in need.items():
            x[c] = v
    return x


def extract(bd: Build, x: np.ndarray) -> list[Traj]:
    """Trajectories from a solution vector: inputs up to the chosen arrival step, states re-simulated
    exactly from the measured state (so dynamics hold to machine precision)."""
    out = []
    for vv in bd.vehicles:
        js = sorted(vv.bcols)
        vals = np.array([x[vv.bcols[j]] for j in js])
        n = js[int(np.argmax(vals))]
        us = x[vv.ucols[:n].ravel()].reshape(n, 2)
        xs = simulate(vv.x0, us, vv.vm.T_s)
        out.append(Traj(xs=xs, us=us))
    return out


# ---------------------------------------------------------------- candidate and numeric checks


def candidate_from(vm: VehicleModel, prev_xs: np.ndarray, prev_us: np.ndarray, shift: int,
                   x_meas: np.ndarray) -> Traj | None:
    """Previous plan shifted by ``shift`` steps plus the deadbeat correction of e = x_meas - x_pred.

    x_pred is the previous plan's state at the current time; e may be any 4-vector (6-DOF tracking
    error, not only B w). Inputs: u_j = u_old(j + shift) + K L_K^j e (zero for j >= 2). None when the
    previous plan has no steps left.
    """
    n = prev_us.shape[0] - shift
    if n < 1:
        return None
    e = np.asarray(x_meas, float) - prev_xs[shift]
    us = prev_us[shift:].copy()
    LK = vm.LK
    ej = e.copy()
    for j in range(min(2, n)):
        us[j] = us[j] + vm.K @ ej
        ej = LK @ ej
    xs = simulate(np.asarray(x_meas, float), us, vm.T_s)
    return Traj(xs=xs, us=us)


def check_vehicle(vm: VehicleModel, tr: Traj, goal: np.ndarray, G_tol: float, tol: float) -> list[str]:
    """Violations (text) of the vehicle's own constraints by trajectory tr (empty when feasible)."""
    out = []
    lim, mg = vm.limits, vm.margins
    n = tr.arrival
    for j in range(1, n + 1):
        lhs = vm.G @ tr.xs[j, 2:]
        if np.max(lhs) > lim.v_max_mps - mg.c_at(j) + tol:
            out.append(f"speed at step {j}: {np.max(lhs):.4g} > {lim.v_max_mps - mg.c_at(j):.4g}")
        if vm.G_in is not None:
            g = vm.G_in @ tr.xs[j, 2:]
            if np.max(g) < lim.v_min_mps + mg.c_at(j) - tol:
                out.append(f"min speed at step {j}: {np.max(g):.4g} < {lim.v_min_mps + mg.c_at(j):.4g}")
    for j in range(n):
        lhs = vm.G @ tr.us[j]
        if np.max(lhs) > lim.f_max_mps2 - mg.d_at(j) + tol:
            out.append(f"force at step {j}: {np.max(lhs):.4g} > {lim.f_max_mps2 - mg.d_at(j):.4g}")
    err = np.max(np.abs(tr.xs[n, :2] - goal))
    if err > G_tol - mg.a_at(n) + tol:
        out.append(f"terminal box at step {n}: {err:.4g} > {G_tol - mg.a_at(n):.4g}")
    return out


def check_pair(tr: Traj, rq: np.ndarray, T_q: int, Lb: np.ndarray, tol: float) -> list[str]:
    """Violations of the interval avoidance constraint of trajectory tr against positions rq."""
    out = []
    n = min(tr.arrival, T_q)
    for j in range(n):
        ok = False
        for ax, sg in FACES:
            if (sg * (tr.xs[j, ax] - rq[j, ax]) >= Lb[j] - tol
                    and sg * (tr.xs[j + 1, ax] - rq[j + 1, ax]) >= Lb[j + 1] - tol):
                ok = True
                break
        if not ok:
            d0 = np.max(np.abs(tr.xs[j, :2] - rq[j]))
            d1 = np.max(np.abs(tr.xs[j + 1, :2] - rq[j + 1]))
            out.append(f"separation on step {j}->{j + 1}: {d0:.4g}, {d1:.4g} vs {Lb[j]:.4g}, {Lb[j + 1]:.4g}")
    return out
