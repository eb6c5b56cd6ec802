"""Requirements and their quantitative robustness (negative = falsified), from a finished run directory.

Built-ins, from report.json's world entry:

* ``separation``: the minimum separation minus L (m): the exact continuous-time minimum in the linear
  twin, the lower bound between truth samples in JSBSim (``min_separation_lower_bound_m``);
* ``assumption``: 1 - max ||w||_inf / F_w over the audited planner steps (the planner's assumption: the
  disturbance stayed inside the bound it was designed for); -inf when the planner assumed F_w = 0 and
  any disturbance flew;
* ``arrival_spread``: max_spread_s - (latest - earliest arrival) (s); when aircraft never arrived,
  -max_spread_s for each of them.

STL (signal temporal logic, discrete time at the truth rate, evaluated by rtamt): a formula over the
signals of the world's truth.csv, its robustness at t = 0. Signals (m, m/s): ``sep`` (the smallest
horizontal inf-norm separation of any two aircraft in the problem, 1e6 when fewer than two are),
``vsep`` (the smallest vertical separation), per pair ``hsep_<a>_<b>`` and ``vsep_<a>_<b>``, per
aircraft ``speed_<id>`` (horizontal ground speed); constants ``L``, ``H`` (the scenario's separations)
and per aircraft ``vmin_<id>``, ``vmax_<id>`` (its speed band). Time bounds are seconds, e.g.
``always (sep >= L)``, ``always[0:60] (speed_a1 <= vmax_a1)``, ``eventually (sep >= 2 * L)``.
Aircraft ids with characters other than letters, digits and _ appear with those replaced by _.
"""
from __future__ import annotations

import csv
import math
import re
from itertools import combinations
from pathlib import Path
from typing import Any

import numpy as np

from harness.falsify.search_spec import FalsifyError, Requirement

ABSENT = 1.0e6  # a separation signal's value when fewer than two aircraft are in the problem (m)
FLOOR = -1.0e9  # the optimizer's loss for a robustness of -inf (a planner assuming F_w = 0 disturbed)


def ident(vid: str) -> str:
    return re.sub(r"[^A-Za-z0-9_]", "_", vid)


def signal_names(ids: tuple[str, ...]) -> tuple[list[str], list[str]]:
    """(the signals, the constants) an STL formula of a scenario with these aircraft may use."""
    sig = ["sep", "vsep"]
    for a, b in combinations(ids, 2):
        sig += [f"hsep_{ident(a)}_{ident(b)}", f"vsep_{ident(a)}_{ident(b)}"]
    sig += [f"speed_{ident(v)}" for v in ids]
    const = ["L", "H"] + [f"{k}_{ident(v)}" for v in ids for k in ("vmin", "vmax")]
    return sig, const


def _spec(formula: str, ids: tuple[str, ...], consts: dict[str, float], period_s: float):
    import rtamt

    spec = rtamt.StlDiscreteTimeOfflineSpecification()
    sig, const = signal_names(ids)
    for s in sig:
        spec.declare_var(s, "float")
    for c in const:
        spec.declare_const(c, "float", repr(float(consts.get(c, 0.0))))
    spec.set_sampling_period(int(round(period_s * 1000)), "ms", 0.1)
    spec.spec = formula
    try:
        spec.parse()
    except Exception as exc:  # noqa: BLE001 - rtamt's parse errors are of its own classes
        raise FalsifyError(" ".join(str(exc).split()).removeprefix("RTAMT Exception: ")) from None
    return spec


def _constants(scn) -> dict[str, float]:
    from aircraft.profile import load_profile

    out = {"L": scn.planner.separation_L_m, "H": scn.analysis.vertical_separation_m}
    for a in scn.aircraft:
        p = load_profile(a.profile)
        out[f"vmin_{ident(a.id)}"], out[f"vmax_{ident(a.id)}"] = p.v_min_mps, p.v_max_mps
    return out


def check_requirement(req: Requirement, scn, source: str) -> None:
    """A one-line FalsifyError when an STL formula does not parse or names an unknown signal."""
    if req.stl is None:
        return
    used = set(re.findall(r"[A-Za-z_][A-Za-z0-9_]*", req.stl))
    sig, const = signal_names(scn.ordered_ids())
    keywords = {"always", "eventually", "until", "since", "once", "historically", "and", "or", "not", "implies",
                "iff", "xor", "abs", "rise", "fall", "prev", "next", "true", "false", "unless", "precedes", "e"}
    unknown = sorted(used - set(sig) - set(const) - keywords)
    if unknown:
        raise FalsifyError(f"{source}: stl: unknown signal {unknown[0]!r}; allowed: {', '.join(sig + const)}")
    try:
        _spec(req.stl, scn.ordered_ids(), _constants(scn), 1.0 / scn.simulation.truth_hz)
    except FalsifyError as exc:
        raise FalsifyError(f"{source}: stl: {exc}") from None


def signals(truth_csv: Path, ids: tuple[str, ...]) -> dict[str, np.ndarray]:
    """The STL signals of a truth.csv (see the module doc), with 'time' (s)."""
    rows: dict[str, dict[float, tuple[float, ...]]] = {v: {} for v in ids}
    with open(truth_csv, newline="") as f:
        for r in csv.DictReader(f):
            t = round(float(r["t_s"]), 6)
            rows.setdefault(r["aircraft"], {})[t] = (float(r["x_m"]), float(r["y_m"]), float(r["z_m"]),
                                                     float(r["vx_mps"]), float(r["vy_mps"]))
    times = np.array(sorted({t for d in rows.values() for t in d}))
    nan5 = (math.nan,) * 5
    x = {v: np.array([rows.get(v, {}).get(t, nan5) for t in times]).reshape(-1, 5) for v in ids}
    out: dict[str, np.ndarray] = {"time": times}
    hs, vs = [], []
    for a, b in combinations(ids, 2):
        d = x[a] - x[b]
        h = np.where(np.isnan(d[:, 0]), ABSENT, np.max(np.abs(d[:, :2]), axis=1))
        vv = np.where(np.isnan(d[:, 2]), ABSENT, np.abs(d[:, 2]))
        out[f"hsep_{ident(a)}_{ident(b)}"], out[f"vsep_{ident(a)}_{ident(b)}"] = h, vv
        hs.append(h)
        vs.append(vv)
    out["sep"] = np.min(hs, axis=0) if hs else np.full(times.size, ABSENT)
    out["vsep"] = np.min(vs, axis=0) if vs else np.full(times.size, ABSENT)
    for v in ids:
        sp = np.hypot(x[v][:, 3], x[v][:, 4])
        out[f"speed_{ident(v)}"] = np.where(np.isnan(sp), 0.0, sp)
    return out


def stl_robustness(formula: str, run_dir: Path, world: str, scn) -> float:
    """The formula's robustness at t = 0 over the world's truth.csv."""
    sig = signals(run_dir / world / "truth.csv", scn.ordered_ids())
    spec = _spec(formula, scn.ordered_ids(), _constants(scn), 1.0 / scn.simulation.truth_hz)
    data = {k: v.tolist() for k, v in sig.items()}
    rob = spec.evaluate(data)
    return float(rob[0][1]) if rob else math.inf


def builtin_margins(rep: dict[str, Any], world: str, max_spread_s: float) -> dict[str, float | None]:
    """separation (m), assumption (1), arrival_spread (s) margins of one world of report.json (None: -inf)."""
    w = rep["worlds"][world]
    L = float(rep["separation_L_m"])
    ms = w.get("min_separation_m") if world == "linear" else w.get("min_separation_lower_bound_m")
    sep = ABSENT if ms is None else float(ms) - L
    mr = w.get("disturbance_audit", {}).get("max_ratio", 0.0)
    assumption = None if mr is None else 1.0 - float(mr)  # None: the ratio was infinite (F_w = 0)
    arr = w.get("arrivals", {})
    ts = [a["t_s"] for a in arr.values() if a.get("reached") and a.get("t_s") is not None]
    missing = sum(1 for a in arr.values() if not a.get("reached"))
    spread = (max(ts) - min(ts)) if ts else 0.0
    arrival = -max_spread_s * missing if missing else max_spread_s - spread
    return {"separation": sep, "assumption": assumption, "arrival_spread": arrival}


def robustness(req: Requirement, run_dir: Path, world: str, scn) -> tuple[float, dict[str, float | None]]:
    """(the requirement's robustness, every built-in margin) of a finished run; -inf is returned as -inf."""
    import json

    rep = json.loads((run_dir / "report.json").read_text())
    margins = builtin_margins(rep, world, req.max_spread_s)
    if req.stl is not None:
        return stl_robustness(req.stl, run_dir, world, scn), margins
    val = margins[req.builtin]
    return (-math.inf if val is None else float(val)), margins


def loss(rob: float) -> float:
    """What the optimizer minimises: the robustness, finite."""
    return FLOOR if not math.isfinite(rob) and rob < 0 else float(min(rob, -FLOOR))
