"""A small MILP container solved by HiGHS through highspy directly.

Why highspy and not cvxpy + HiGHS, by measurement (this 2-core machine, ``python tools/bench_planner.py
--solver-compare``: the seven sub-problems of one DMPC step at 7 vehicles, the same matrices handed to
both paths): highspy 0.010 / 0.030 / 0.034 / 0.028 / 0.051 / 0.83 / 0.30 s against cvxpy + HiGHS
0.070 / 0.094 / 0.215 / 0.132 / 0.228 / 2.17 / 0.65 s, the same optima. The gap has three causes:
(1) the avoidance structure changes every step (binaries exist only for pairs and steps that can come
within L', planners/dmpc/problem.py), so cvxpy's parameterised (DPP) re-solve does not apply and every step
pays its canonicalisation (~30-60 ms here, more than most of the solves); (2) cvxpy does not hand our
candidate to HiGHS as a MIP start, and with the start plus primal heuristics off a hard sub-problem went
from 1.4 s to 0.27 s; (3) on a time-out without an incumbent cvxpy fills the variables with zeros, while
highspy gives the primal solution status directly (checked below: no feasible status, no solution).

Rows are accumulated as COO triplets and passed once, row by row, per solve (HiGHS takes a row-wise
matrix and makes it column-wise itself; scipy.sparse, whose import alone costs a run ~0.13 s here, is
imported only by the checks and tools that want a matrix object).

Every solve runs on one thread with a fixed random seed and is bounded by a :class:`Budget` of
deterministic work (branch-and-bound nodes and leaves, simplex iterations), so that the same model gives
the same answer on a loaded machine as on a quiet one; a wall-clock limit is set only when the budget
carries one (runs paced to the wall clock).
"""
from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading
import time
from dataclasses import dataclass, field
from typing import Any

import highspy
import numpy as np

INF = highspy.kHighsInf
NO_HEURISTICS = ("mip_heuristic_run_rins", "mip_heuristic_run_rens", "mip_heuristic_run_feasibility_jump",
                 "mip_heuristic_run_root_reduced_cost")
# Set on every MILP solve (the caller's highs_options override them). Measured on the step-1 DMPC
# sub-problems of ten 7-vehicle paper instances (python tools/bench_planner.py --levers): a restart after
# the root re-runs presolve and the root cuts, and symmetry detection finds nothing in these models;
# without both the sub-problems that branch take 0.57x the time, with the same optima.
MILP_DEFAULTS = {"mip_allow_restart": False, "mip_detect_symmetry": False}


@dataclass(frozen=True)
class Budget:
    """Limits of one solve; None = no limit. max_nodes, max_leaves: HiGHS mip_max_nodes and
    mip_max_leaves (MILPs); lp_iterations: simplex_iteration_limit (pure LPs: HiGHS does not apply it to
    a MILP's total); time_limit_s: wall-clock limit (s), only for runs paced to the wall clock."""

    max_nodes: int | None = None
    max_leaves: int | None = None
    lp_iterations: int | None = None
    time_limit_s: float | None = None

    def with_time(self, time_limit_s: float | None) -> Budget:
        return Budget(self.max_nodes, self.max_leaves, self.lp_iterations, time_limit_s)


# statuses of a solve stopped by its budget rather than finished (node and leaf limits report
# kSolutionLimit)
_BUDGET_STATUSES = (highspy.HighsModelStatus.kTimeLimit, highspy.HighsModelStatus.kIterationLimit,
                    highspy.HighsModelStatus.kSolutionLimit)


@dataclass
class MilpResult:
    """Result of one solve. x is None unless HiGHS holds a primal-feasible solution.

    start_accepted: None without a start; True only when HiGHS assessed the start as feasible and took it
    as its incumbent (an infeasible start is merely a hint HiGHS may repair, and is False here)."""

    status: str
    x: np.ndarray | None
    objective: float
    mip_gap: float
    time_s: float
    timed_out: bool
    start_accepted: bool | None = None
    nodes: int = 0
    lp_iterations: int = 0

    @property
    def work(self) -> int:
        """Deterministic work of the solve: branch-and-bound nodes + simplex iterations."""
        return self.nodes + self.lp_iterations


@dataclass
class Milp:
    """Minimise c x subject to row_lo <= A x <= row_hi, col bounds, some columns integer."""

    lb: list = field(default_factory=list)
    ub: list = field(default_factory=list)
    cost: list = field(default_factory=list)
    integer: list = field(default_factory=list)
    _rows: list = field(default_factory=list)  # (row_idx array, col array, val array)
    _rlo: list = field(default_factory=list)
    _rhi: list = field(default_factory=list)
    n_rows: int = 0
    _csc: Any = field(default=None, repr=False)  # matrix() until the next row/column
    _csr: tuple | None = field(default=None, repr=False)  # _rowwise() until the next row/column

    @property
    def n_cols(self) -> int:
        return len(self.lb)

    def add_vars(self, n: int, lb=-INF, ub=INF, cost=0.0, integer: bool = False) -> np.ndarray:
        """Add n columns; returns their indices."""
        start = len(self.lb)
        self._csc = self._csr = None
        for dst, v in ((self.lb, lb), (self.ub, ub), (self.cost, cost)):
            if np.ndim(v) == 0:  # (the common case, many times per model: no array round trip)
                dst.extend([float(v)] * n)
            else:
                dst.extend(np.broadcast_to(np.asarray(v, float), (n,)).tolist())
        self.integer.extend([integer] * n)
        return np.arange(start, start + n)

    def add_binaries(self, n: int, cost=0.0) -> np.ndarray:
        return self.add_vars(n, 0.0, 1.0, cost, integer=True)

    def add_row(self, cols, vals, lo: float = -INF, hi: float = INF) -> None:
        """One row lo <= sum vals * x[cols] <= hi."""
        cols = np.asarray(cols, dtype=np.int64).ravel()
        vals = np.asarray(vals, dtype=float).ravel()
        self._csc = self._csr = None
        self._rows.append((np.full(cols.size, self.n_rows, dtype=np.int64), cols, vals))
        self._rlo.append(float(lo))
        self._rhi.append(float(hi))
        self.n_rows += 1

    def add_rows(self, rows_local, cols, vals, lo, hi) -> None:
        """Several rows at once: COO with row indices local to this block (0 .. n-1)."""
        rows_local = np.asarray(rows_local, dtype=np.int64).ravel()
        lo = np.atleast_1d(np.asarray(lo, float))
        hi = np.atleast_1d(np.asarray(hi, float))
        n = max(lo.size, hi.size, int(rows_local.max()) + 1 if rows_local.size else 0)
        self._csc = self._csr = None
        self._rows.append((rows_local + self.n_rows, np.asarray(cols, np.int64).ravel(),
                           np.asarray(vals, float).ravel()))
        self._rlo.extend(np.broadcast_to(lo, (n,)).tolist())
        self._rhi.extend(np.broadcast_to(hi, (n,)).tolist())
        self.n_rows += n

    def _coo(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        if not self._rows:
            return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0)
        return (np.concatenate([t[0] for t in self._rows]), np.concatenate([t[1] for t in self._rows]),
                np.concatenate([t[2] for t in self._rows]))

    def matrix(self):
        """The constraint matrix as a scipy.sparse.csc_matrix (built once per model state; do not modify
        it): for checks and tools, not used by the solves."""
        from scipy import sparse

        if self._csc is not None and self._csc.shape == (self.n_rows, self.n_cols):
            return self._csc
        r, c, v = self._coo()
        self._csc = sparse.csc_matrix((v, (r, c)), shape=(self.n_rows, self.n_cols))
        return self._csc

    def _rowwise(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None:
        """(row starts, column indices, values, row indices) with the entries ordered by row, then column
        (int32, int32, float, int64), or None when an entry repeats a (row, column): those are summed the
        way scipy sums them, through :meth:`matrix`. Built once per model state."""
        if self._csr is not None:
            return self._csr or None
        r, c, v = self._coo()
        order = np.lexsort((c, r))
        r, c, v = r[order], c[order], v[order]
        if r.size > 1 and np.any((r[1:] == r[:-1]) & (c[1:] == c[:-1])):
            self._csr = ()
            return None
        starts = np.zeros(self.n_rows + 1, np.int64)
        np.cumsum(np.bincount(r, minlength=self.n_rows), out=starts[1:])
        self._csr = (starts.astype(np.int32), c.astype(np.int32), v, r)
        return self._csr

    def product(self, x: np.ndarray) -> np.ndarray:
        """A @ x (the row activities of the column values x). Summed per row in increasing column order,
        the order of scipy's column-wise product, so the two give the same floats."""
        csr = self._rowwise()
        if csr is None:
            return self.matrix() @ x
        _, c, v, r = csr
        return np.bincount(r, weights=v * np.asarray(x, float)[c], minlength=self.n_rows)

    def _pass(self, h: highspy.Highs, cost: np.ndarray, lb: np.ndarray, ub: np.ndarray,
              integrality: np.ndarray) -> None:
        """Hand the model to HiGHS: row by row, or column-wise through scipy when entries repeat."""
        lo, hi = self.row_bounds()
        csr = self._rowwise()
        if csr is not None:
            starts, index, value, _ = csr
            fmt = highspy.MatrixFormat.kRowwise
        else:
            A = self.matrix()
            starts, index, value = A.indptr.astype(np.int32), A.indices.astype(np.int32), A.data.astype(float)
            fmt = highspy.MatrixFormat.kColwise
        h.passModel(self.n_cols, self.n_rows, int(value.size), int(fmt), int(highspy.ObjSense.kMinimize), 0.0,
                    cost, lb, ub, lo, hi, starts, index, value, integrality)

    def row_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return np.array(self._rlo, float), np.array(self._rhi, float)

    def violation(self, x: np.ndarray) -> float:
        """Largest violation of rows, column bounds and integrality by x (for checks and tests)."""
        ax = self.product(x)
        lo, hi = self.row_bounds()
        v = max(float(np.max(lo - ax, initial=0.0)), float(np.max(ax - hi, initial=0.0)))
        lb, ub = np.array(self.lb), np.array(self.ub)
        v = max(v, float(np.max(lb - x, initial=0.0)), float(np.max(x - ub, initial=0.0)))
        integ = np.array(self.integer, bool)
        if integ.any():
            v = max(v, float(np.max(np.abs(x[integ] - np.round(x[integ])))))
        return v

    def solve(self, budget: Budget, mip_rel_gap: float, start: np.ndarray | None = None,
              seed: int = 0, mip_abs_gap: float | None = None,
              highs_options: dict | None = None) -> MilpResult:
        """Solve with HiGHS (one thread, silent) within ``budget``. ``start``: a full MIP start (column
        values)."""
        t0 = time.perf_counter()
        h = _quiet_highs()
        h.setOptionValue("threads", 1)
        if budget.time_limit_s is not None:
            h.setOptionValue("time_limit", float(max(budget.time_limit_s, 1e-3)))
        if budget.max_nodes is not None:
            h.setOptionValue("mip_max_nodes", int(budget.max_nodes))
        if budget.max_leaves is not None:
            h.setOptionValue("mip_max_leaves", int(budget.max_leaves))
        if budget.lp_iterations is not None:
            h.setOptionValue("simplex_iteration_limit", int(budget.lp_iterations))
        h.setOptionValue("mip_rel_gap", float(mip_rel_gap))
        if mip_abs_gap is not None:
            h.setOptionValue("mip_abs_gap", float(mip_abs_gap))
        h.setOptionValue("random_seed", int(seed) % 2147483647)
        if start is not None:
            # With the candidate as incumbent the primal heuristics (sub-MIPs above all) cost far more
            # than they find on these sub-problems (the measurement: docs/decisions.md).
            for k in NO_HEURISTICS:
                h.setOptionValue(k, False)
            h.setOptionValue("mip_heuristic_effort", 0.0)
        if any(self.integer):
            for k, v in MILP_DEFAULTS.items():
                h.setOptionValue(k, v)
        for k, v in (highs_options or {}).items():
            if h.setOptionValue(k, v) != highspy.HighsStatus.kOk:
                raise ValueError(f"HiGHS rejected option {k}={v!r}")
        integ = np.array(self.integer, bool)
        self._pass(h, np.array(self.cost, float), np.array(self.lb, float), np.array(self.ub, float),
                   integ.astype(np.int32))
        accepted = None
        verdicts: list[str] = []
        if start is not None:
            st = np.asarray(start, float).copy()
            st[integ] = np.round(st[integ])
            status = h.setSolution(self.n_cols, np.arange(self.n_cols, dtype=np.int32), st)
            accepted = False
            if status == highspy.HighsStatus.kOk:
                _listen_for_start_verdict(h, verdicts)
        with _ctrl_c_held():
            h.run()
        if verdicts:
            accepted = verdicts[0] == "feasible"
        ms = h.getModelStatus()
        info = h.getInfo()
        feasible = info.primal_solution_status == int(highspy.SolutionStatus.kSolutionStatusFeasible)
        x = np.array(h.getSolution().col_value, float) if feasible else None
        gap = float(info.mip_gap) if feasible and integ.any() else (0.0 if feasible else float("nan"))
        obj = float(info.objective_function_value) if feasible else float("nan")
        return MilpResult(
            status=h.modelStatusToString(ms), x=x, objective=obj, mip_gap=gap,
            time_s=time.perf_counter() - t0, timed_out=ms in _BUDGET_STATUSES,
            start_accepted=accepted, nodes=max(int(info.mip_node_count), 0),
            lp_iterations=max(int(info.simplex_iteration_count), 0),
        )


class LpSession:
    """The model with every column continuous in one HiGHS instance, re-solved under changing column
    bounds (each solve warm-starts from the previous basis): the cheap LPs of the candidate-anchored path
    (planners/dmpc/anchored.py). ``zero_cost``: a feasibility LP (any feasible point will do)."""

    def __init__(self, milp: Milp, budget: Budget, seed: int = 0, zero_cost: bool = False) -> None:
        self._lb = np.array(milp.lb, float)
        self._ub = np.array(milp.ub, float)
        self._changed = np.zeros(0, np.int32)
        self.work = 0
        self.n_solves = 0
        self.stopped = 0  # solves stopped by the budget (no answer, no proof)
        h = _quiet_highs()
        h.setOptionValue("threads", 1)
        h.setOptionValue("random_seed", int(seed) % 2147483647)
        if budget.lp_iterations is not None:
            h.setOptionValue("simplex_iteration_limit", int(budget.lp_iterations))
        if budget.time_limit_s is not None:
            h.setOptionValue("time_limit", float(max(budget.time_limit_s, 1e-3)))
        cost = np.zeros(milp.n_cols) if zero_cost else np.array(milp.cost, float)
        milp._pass(h, cost, self._lb, self._ub, np.zeros(milp.n_cols, np.int32))
        self._h = h

    def solve(self, lb: dict[int, float], ub: dict[int, float]) -> tuple[np.ndarray | None, bool]:
        """Solve with the given column bounds changed (the others back at the model's): (primal solution
        or None, proven infeasible). A solve stopped by its budget gives (None, False): no proof."""
        h = self._h
        cols = np.array(sorted(set(lb) | set(ub)), np.int32)
        reset = np.setdiff1d(self._changed, cols).astype(np.int32)
        if reset.size:
            h.changeColsBounds(int(reset.size), reset, self._lb[reset], self._ub[reset])
        if cols.size:
            h.changeColsBounds(int(cols.size), cols, np.array([lb.get(int(c), self._lb[c]) for c in cols]),
                               np.array([ub.get(int(c), self._ub[c]) for c in cols]))
        self._changed = cols
        h.run()
        info = h.getInfo()
        self.work += max(int(info.simplex_iteration_count), 0)
        self.n_solves += 1
        ms = h.getModelStatus()
        if ms in _BUDGET_STATUSES:
            self.stopped += 1
        if ms != highspy.HighsModelStatus.kOptimal:
            return None, ms == highspy.HighsModelStatus.kInfeasible
        return np.array(h.getSolution().col_value, float), False


# HiGHS says whether it takes a MIP start only in its log ("Assessing feasibility of MIP solution ...:
# feasible", or WARNING lines listing the infeasibilities); setSolution itself returns kOk either way.
_START_ASSESSMENT = "Assessing feasibility of MIP solution"


def _listen_for_start_verdict(h: highspy.Highs, verdicts: list[str]) -> None:
    """Route HiGHS's log to a callback (never to the console) and record its verdict on the MIP start:
    'feasible' or 'infeasible' appended to ``verdicts``."""
    h.setOptionValue("log_to_console", False)
    h.setOptionValue("output_flag", True)

    def on_log(event) -> None:
        msg = event.message
        if _START_ASSESSMENT in msg and not verdicts:
            verdicts.append("feasible" if msg.rstrip().endswith(": feasible") else "infeasible")

    h.cbLogging.subscribe(on_log)


@contextlib.contextmanager
def _ctrl_c_held():
    """Hold a Ctrl-C (SIGINT) until the solve returns, then deliver it as it would have been.

    HiGHS calls back into Python during a solve with a MIP start (the log callback above), and a
    KeyboardInterrupt raised inside a callback is dropped on the C++ side: the run would go on as if
    Ctrl-C had never been pressed (measured: about one Ctrl-C in eight lost in a run of cross5). The
    solve is bounded by its work budget, so holding it costs at most one solve's time. Main thread
    only: Python runs signal handlers there alone; and never over a handler set outside Python, which
    could not be put back."""
    if threading.current_thread() is not threading.main_thread() or signal.getsignal(signal.SIGINT) is None:
        yield
        return
    held: list[int] = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: held.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        if held:
            signal.raise_signal(signal.SIGINT)  # now under the previous handler (KeyboardInterrupt by default)


def _quiet_highs() -> highspy.Highs:
    """A silent Highs instance. HiGHS prints its copyright banner from C++ to fd 1 when the first
    instance of a process is built, before output_flag can be set: keep it out of the user's terminal
    (and out of piped reports) by pointing fd 1 at /dev/null for the construction only."""
    sys.stdout.flush()
    saved = os.dup(1)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        h = highspy.Highs()
        h.setOptionValue("output_flag", False)
    finally:
        os.dup2(saved, 1)
        os.close(saved)
        os.close(devnull)
    return h
