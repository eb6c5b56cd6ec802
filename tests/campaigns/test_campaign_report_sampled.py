"""A campaign over a sampled (continuous) axis: every run has its own value, so its report bins the rates and
draws separation per run, with values to 4 digits, instead of one unreadable bar or box per run."""
from __future__ import annotations

import warnings

import numpy as np

from harness.campaigns.summary import wilson
from harness.campaigns.summary_report import BINS, _binned, _label, rates_figure, scatter_figure, separation_figure

AXIS = "simulation.wind.east_mps"


def _sampled(n: int = 40):
    rng = np.random.default_rng(3)
    values = rng.uniform(-8.0, 8.0, n).tolist()
    verdicts = ["held" if v < 3.0 else "held_although_assumption_broke" for v in values]
    records, rows = [], []
    for k, (v, verdict) in enumerate(zip(values, verdicts)):
        w = {"verdict": verdict, "min_separation_m": 500.0 + 10.0 * k / n}
        records.append({"key": f"s{k}", "axes": {AXIS: v}, "failure": None, "separation_L_m": 500.0,
                        "worlds": {"linear": dict(w), "jsbsim": dict(w)}})
        held = int(verdict == "held")
        st = {"n": 1, "verdicts": {verdict: 1}, "held": held, "held_rate": float(held),
              "held_wilson95": list(wilson(held, 1))}
        rows.append({"value": v, "axes": {AXIS: v}, "n": 1, "failed": 0, "worlds": {"linear": st, "jsbsim": st}})
    summary = {"worlds": ["linear", "jsbsim"], "axes": [AXIS], "marginals": {AXIS: rows},
               "groups": [dict(r) for r in rows]}
    return summary, records, values, verdicts


def test_a_sampled_axis_is_binned_with_the_counts_it_had():
    summary, _, values, verdicts = _sampled()
    bins = _binned(summary["marginals"][AXIS], summary["worlds"])
    assert 1 < len(bins) <= BINS and all(b["binned"] for b in bins)
    assert sum(b["worlds"]["jsbsim"]["n"] for b in bins) == len(values)
    assert sum(b["worlds"]["jsbsim"]["held"] for b in bins) == verdicts.count("held")
    first = bins[0]["worlds"]["jsbsim"]
    assert first["held_wilson95"] == list(wilson(first["held"], first["n"]))
    assert bins[0]["value"].startswith(f"[{min(values):.3g}, ") and bins[-1]["value"].endswith(f"{max(values):.3g}]")


def test_the_figures_of_a_sampled_campaign_draw_without_a_warning():
    summary, records, _, _ = _sampled()
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # e.g. "constrained_layout not applied because axes sizes collapsed"
        for png in (rates_figure(summary), separation_figure(summary, records), scatter_figure(summary, records)):
            assert png is not None and png[:4] == b"\x89PNG"


def test_values_are_labelled_to_four_digits():
    assert _label(7.752040805590973) == "7.752" and _label(-0.8487) == "-0.8487"
    assert _label(3) == "3" and _label("worst_case") == "worst_case" and _label(True) == "true"


def test_an_axis_of_list_values_still_draws():
    """Grid values can be lists (planner.options.wind_mps: [[3, 0], [0, 3]]): neither sorted nor hashed."""
    axis = "planner.options.wind_mps"
    records, rows = [], []
    for k, v in enumerate([[3.0, 0.0], [0.0, 3.0]]):
        w = {"verdict": "held", "min_separation_m": 510.0 + k}
        records.append({"key": f"k{k}", "axes": {axis: v}, "failure": None, "separation_L_m": 500.0,
                        "worlds": {"linear": dict(w), "jsbsim": dict(w)}})
        st = {"n": 1, "verdicts": {"held": 1}, "held": 1, "held_rate": 1.0, "held_wilson95": list(wilson(1, 1))}
        rows.append({"value": v, "axes": {axis: v}, "n": 1, "failed": 0, "worlds": {"linear": st, "jsbsim": st}})
    summary = {"worlds": ["linear", "jsbsim"], "axes": [axis], "marginals": {axis: rows}, "groups": [dict(r) for r in rows]}
    for png in (rates_figure(summary), separation_figure(summary, records), scatter_figure(summary, records)):
        assert png is not None and png[:4] == b"\x89PNG"
