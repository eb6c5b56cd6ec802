"""The trajectory MILP shared by DMPC and centralized MPC: vehicle models, reach boxes, one vehicle's
variables and own constraints. Avoidance rows: planners/dmpc/avoidance.py; MIP starts and solution
extraction: planners/milp/mip_start.py; the candidate and the numeric checks: planners/dmpc/candidate.py.

Per vehicle p over a horizon of H steps (variables x_0..x_H, u_0..u_{H-1}; x_0 is the measured state):

* dynamics  x_{j+1} = A x_j + B u_j (ZOH double integrator, planners/model/linear_model.py);
* speed     G v_j <= V - c(j), j = 1..H;  force  G u_j <= F - d(j), j = 0..H-1 (polygons, unit rows);
* optional minimum speed: for every j >= 1 at least one face of an inner polygon with
  g_i . v_j >= V_min + c(j) (binaries, one per face and step, only where the face is reachable);
* variable arrival: binaries b_j (sum = 1), cost sum j b_j = T_p, terminal box
  ||r_{T_p} - g||_inf <= G - a(T_p) (big-M);
* avoidance against another vehicle for every step (interval) j -> j+1 that both are still in the
  problem: one face of the box ||r_p - r_q||_inf >= L' + b_pq must hold at BOTH ends of the interval
  (the same face, so the straight-ish path between samples cannot cut a corner of the box; see
  planners/model/margins.py:sampled_separation). One binary per face and interval, only for faces that are
  reachable; no binaries at all where reachability proves one face holds (the pair cannot come within
  L' there). big-M values are the tight ones from the reach boxes.
* a small secondary cost on sum |u| (scaled so that it can never buy a later arrival step).

Plans are truncated at their arrival step: after arrival the vehicle leaves the problem.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from planners.contract import VehicleLimits
from planners.milp.container import INF, Milp
from planners.model.linear_model import deadbeat_gain, double_integrator, polygon, polygon_axis_extent, polygon_vertices
from planners.model.margins import Margins, robust_margins

# Sign/axis of the four faces of the inf-norm exclusion box: s * (r_p - r_q)[axis] >= L' + b.
FACES = ((0, 1.0), (0, -1.0), (1, 1.0), (1, -1.0))


@dataclass(frozen=True)
class VehicleModel:
    """Everything about one vehicle that is fixed for a run (built once).

    G: outer polygon normals (n, 2); G_in: inner polygon normals for the minimum speed (or None).
    v_axis_mps / f_axis_mps2: per-axis extents of the speed / force polygons. wind: steady wind w (2,)
    (m/s, ENU); the speed polygons bound the air-relative velocity v - w, states stay ground-relative.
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
    wind: np.ndarray = field(default_factory=lambda: np.zeros(2))

    @property
    def LK(self) -> np.ndarray:
        return self.A + self.B @ self.K


def make_vehicle_model(name: str, limits: VehicleLimits, T_s: float, N: int, n_sides: int = 8,
                       n_inner: int = 8, wind=(0.0, 0.0)) -> VehicleModel:
    """The vehicle's fixed model. ``wind`` (east, north) m/s: with a steady wind the speed band V_min..V_max
    is an airspeed band, the polygons centred on the wind."""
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
    w = np.asarray(wind, float).reshape(2)
    return VehicleModel(
        name=name, limits=limits, T_s=T_s, N=N, G=G, G_in=G_in, margins=m,
        v_axis_mps=polygon_axis_extent(G, limits.v_max_mps),
        f_axis_mps2=polygon_axis_extent(G, limits.f_max_mps2),
        # the largest ground speed: the polygon's vertex radius plus the wind
        v_radius_mps=float(np.max(np.linalg.norm(polygon_vertices(G, limits.v_max_mps), axis=1)) + np.linalg.norm(w)),
        A=A, B=B, K=K, wind=w,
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
    r_j - r_0 = T (v_0/2 + v_1 + .. + v_{j-1} + v_j/2) with |v_i - w| <= V_axis per axis (w the wind).
    ``loose`` inflates both (used by the softened re-solve, where the envelope rows may be violated).
    """
    j = np.arange(H + 1, dtype=float)[:, None]
    T = vm.T_s
    w = vm.wind[None, :]
    r0, v0 = x0[:2][None, :], x0[2:][None, :]
    fa = vm.f_axis_mps2 * (3.0 if loose else 1.0)
    va = max(vm.v_axis_mps, float(np.max(np.abs(x0[2:] - vm.wind)))) * (2.0 if loose else 1.0)
    c = r0 + v0 * j * T
    half = fa * (j * T) ** 2 / 2.0
    lo_a, hi_a = c - half, c + half
    jj = np.maximum(j - 0.5, 0.0)
    lo_v = r0 + T * (v0 / 2.0 * (j > 0) + jj * (w - va))
    hi_v = r0 + T * (v0 / 2.0 * (j > 0) + jj * (w + va))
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
    # terminal options that do not arrive (a plan ending on a lane, planners/dmpc/terminal_sets.py): every interval
    # of such a plan is flown
    open_cols: list = field(default_factory=list)

    def act(self, j: int) -> list[int]:
        """Terminal columns whose plan flies interval j -> j+1 (arrival index >= j+1, or open): their sum
        is 1 iff the interval is flown."""
        return [c for i, c in self.bcols.items() if i >= j + 1] + self.open_cols


@dataclass
class Build:
    """A MILP under construction plus the bookkeeping needed for MIP starts and extraction."""

    milp: Milp = field(default_factory=Milp)
    vehicles: list = field(default_factory=list)
    row_bin: dict = field(default_factory=dict)  # big-M row -> its binary column
    groups: list = field(default_factory=list)  # lists of binary columns, one of which is set
    fixed_bins: list = field(default_factory=list)  # avoidance/min-speed binary columns
    avoid_interval: dict = field(default_factory=dict)  # avoidance binary column -> its interval j (j -> j+1)
    # avoidance against fixed trajectories, per interval: (rq, Lb, j, binary columns, their faces)
    avoid_groups: list = field(default_factory=list)
    speed_step: dict = field(default_factory=dict)  # minimum-speed binary column -> its step j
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


class RowBlock:
    """Rows of ``bd``'s MILP gathered one by one and added in one call (Milp.add_rows): the avoidance
    constraints make many small rows, and adding them one at a time costs more than building them. A row
    given ``z`` is that binary's big-M row (bd.row_bin). The MILP must gain no other rows before flush()."""

    def __init__(self, bd: Build) -> None:
        self.bd = bd
        self.k = 0  # rows so far
        self._r: list[int] = []
        self._c: list[int] = []
        self._v: list[float] = []
        self._lo: list[float] = []
        self._hi: list[float] = []

    def row(self, cols, vals, lo: float, hi: float, z=None) -> None:
        """One row lo <= sum vals * x[cols] <= hi."""
        self._r.extend([self.k] * len(cols))
        self._c.extend(int(c) for c in cols)
        self._v.extend(float(v) for v in vals)
        self._lo.append(lo)
        self._hi.append(hi)
        if z is not None:
            self.bd.row_bin[self.bd.milp.n_rows + self.k] = z
        self.k += 1

    def flush(self) -> None:
        if self.k:
            self.bd.milp.add_rows(np.array(self._r, np.int64), np.array(self._c, np.int64), np.array(self._v),
                                  np.array(self._lo), np.array(self._hi))


def add_vehicle(bd: Build, vm: VehicleModel, x0: np.ndarray, goal: np.ndarray, G_tol: float, H: int,
                jmax: int | None = None, input_weight: float = 0.5, soft: bool = False,
                jmin: int = 1, open_terminal: bool = False, goal_sectors: bool = False) -> VehVars | None:
    """Add one vehicle's variables and own constraints; returns None (and sets the reason) when the
    goal box cannot be reached within H steps. Arrival steps below ``jmin`` get no binary (a caller that
    proved them impossible, planners/dmpc/anchored.py). ``open_terminal``: the caller adds terminal options
    that do not arrive (planners/dmpc/routes/route_subproblem.py): no arrival step need be reachable, the caller writes
    the row that picks one terminal option, and there is no pruning by the backward reach from the goal.
    ``goal_sectors``: at every step whose minimum-speed sector facing the goal is reachable, that sector is
    the only one allowed (a restriction: planners/dmpc/initialisation.py tries it before the whole sub-problem)."""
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
    for j in range(max(1, jmin), jmax + 1):
        gt = G_tol - mg.a_at(j)
        if gt <= 0:
            continue
        if np.all(lo[j] <= goal + gt + tol) and np.all(hi[j] >= goal - gt - tol):
            js.append(j)
    if not js and soft and not open_terminal:
        js = list(range(1, jmax + 1))  # the terminal box is softened: any arrival step, at a price
    if not js and not open_terminal:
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
        # the speed polygon bounds the air-relative velocity: G (v - w) <= V - c
        shift = G @ vm.wind if kind == "v" else np.zeros(n)
        hi_r = np.concatenate([np.full(n, bound - marg(j)) + shift for j in jl])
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
        v0 = x0[2:] - vm.wind  # air-relative, as the inner polygon bounds it
        gw = vm.G_in @ vm.wind
        toward = None
        if goal_sectors and not soft:
            d = goal - x0[:2]
            toward = int(np.argmax(vm.G_in @ d)) if np.any(d) else None
        d_all = np.array([mg.d_at(i) for i in range(H)])
        # (what does not depend on the step, once: the same products as per step)
        G_abs, g_v0, cos_n = np.abs(vm.G_in), vm.G_in @ v0, np.cos(np.pi / n)
        block = RowBlock(bd)
        for j in range(1, H + 1):
            thr = vmin + mg.c_at(j)
            half = vm.f_axis_mps2 * j * T * (3.0 if soft else 1.0)
            vlo = np.maximum(v0 - half, -vm.v_axis_mps * (2.0 if soft else 1.0))
            vhi = np.minimum(v0 + half, vm.v_axis_mps * (2.0 if soft else 1.0))
            vlo = np.minimum(vlo, vhi)
            ctr, hw = (vlo + vhi) / 2, (vhi - vlo) / 2
            g_c, g_hw = vm.G_in @ ctr, G_abs @ hw
            gmin = g_c - g_hw
            gmax = g_c + g_hw
            # tighter: |v_j - v_0|_2 <= T sum_i F_rad(i), F_rad the vertex radius of the force polygon
            f_rad = (lim.f_max_mps2 - d_all[:j]) / cos_n
            rj = T * float(np.sum(f_rad)) * (3.0 if soft else 1.0)
            gmin = np.maximum(gmin, g_v0 - rj)
            gmax = np.minimum(gmax, g_v0 + rj)
            if np.any(gmin >= thr):
                continue  # some face holds for every reachable velocity: no binary needed
            faces = [i for i in range(vm.G_in.shape[0]) if gmax[i] >= thr - tol]
            if not faces and s is None:
                bd.infeasible_reason = f"{vm.name}: minimum speed unreachable at step {j}"
                return None
            if not faces:
                faces = list(range(vm.G_in.shape[0]))
            elif toward in faces:
                faces = [toward]
            ycols = m.add_binaries(len(faces))
            bd.n_bin_speed += len(faces)
            bd.speed_step.update((int(c), j) for c in ycols)
            for yc, i in zip(ycols, faces):
                M = thr - gmin[i] + (2.0 * vmin if s is not None else 0.0)
                cols = [xcols[j, 2], xcols[j, 3], yc] + ([s] if s is not None else [])
                vals = [vm.G_in[i, 0], vm.G_in[i, 1], -M] + ([vmin] if s is not None else [])
                block.row(cols, vals, thr - M + gw[i], INF, int(yc))
            block.row(ycols, np.ones(len(faces)), 1.0, INF)
            bd.groups.append([int(c) for c in ycols])
            bd.fixed_bins.extend(int(c) for c in ycols)
        block.flush()  # (the rows of every step in one call: the same rows, in the same order)

    # arrival binaries and the tightened terminal box
    s = bd.slack("terminal")
    bcols = {}
    bc = m.add_vars(len(js), 0.0, 1.0, cost=np.array(js, float), integer=True)
    for j, c in zip(js, bc):
        bcols[j] = int(c)
    if not open_terminal:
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
    v_ground = vm.v_axis_mps * (2.0 if soft else 1.0) + float(np.max(np.abs(vm.wind)))
    back = G_tol + (H - np.arange(H + 1))[:, None] * T * v_ground
    plo = np.maximum(lo, goal[None, :] - back)
    phi = np.minimum(hi, goal[None, :] + back)
    phi = np.maximum(phi, plo)
    if open_terminal:
        plo, phi = lo.copy(), hi.copy()  # a plan that ends on a lane need not come back to the goal
    vv = VehVars(vm=vm, H=H, x0=x0, goal=goal, xcols=xcols, ucols=ucols, tcols=tcols, bcols=bcols,
                 lo=lo, hi=hi, plo=plo, phi=phi)
    bd.vehicles.append(vv)
    return vv
