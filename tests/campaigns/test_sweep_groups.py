"""Runs that share a linear twin: which runs a campaign groups, and that a group's runs get the reports
they get when flown alone (real runs: headon2, both worlds, DMPC on HiGHS, JSBSim)."""
from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
import yaml

from harness.campaigns import spec as cmp
from harness.campaigns.groups import MAX_GROUP, group_tasks
from harness.campaigns.store import LOG
from harness.campaigns.sweep import sweep, tasks_for
from harness.campaigns.worker import TaskGroup, run_group, run_task
from tests.user_planners import GoStraight

ROOT = Path(__file__).resolve().parents[2]


class DiesInWind(GoStraight):
    """GoStraight that ends its process at its first step in a world with wind: the JSBSim world of a
    windy run dies, its linear twin (in still air) flies."""

    def step(self, inp):
        if any(self.setup.wind_mps):
            os._exit(3)
        return super().step(inp)


def plan_of(tmp_path: Path, **kw) -> cmp.CampaignPlan:
    data = {"name": "groups", "base": str(ROOT / "scenarios" / "headon2.yaml"), "seeds": 2,
            "axes": {"simulation.turbulence.severity": [0, 2, 3], "planner.T_s": [4.0, 5.0]},
            "set": {"simulation.duration_s": 30}, "worlds": "both", "keep": "report", **kw}
    p = tmp_path / "groups.yaml"
    p.write_text(yaml.safe_dump(data, sort_keys=False))
    return cmp.load(p)


def keys(unit) -> list[str]:
    return [t.run.key for t in unit.tasks] if isinstance(unit, TaskGroup) else [unit.run.key]


def test_runs_differing_only_in_what_the_twin_never_reads_are_grouped(tmp_path):
    plan = plan_of(tmp_path)
    units = group_tasks(tasks_for(plan, tmp_path / "runs"))
    # the twin reads the planner step and the seed, not the turbulence: one group per (T_s, rep)
    assert [keys(u) for u in units] == [
        [f"severity={s},T_s={T},rep={r}" for s in (0, 2, 3)] for T in ("4", "5") for r in (0, 1)]
    # a wind, a link setting or a lead-in does not split a group either; a truth rate does
    plan = plan_of(tmp_path, axes={"simulation.wind.east_mps": [0.0, 3.0], "link.enabled": [True, False],
                                   "simulation.settle_s": [0.0, 5.0], "simulation.truth_hz": [10.0, 20.0]}, seeds=1)
    units = group_tasks(tasks_for(plan, tmp_path / "runs"))
    assert len(units) == 2 and all(len(keys(u)) == 8 for u in units)
    assert {k.rsplit(",truth_hz=", 1)[1] for k in keys(units[0])} == {"10,rep=0"}


def test_the_jsbsim_world_alone_is_grouped_by_what_its_start_reads(tmp_path):
    # its start does not read the turbulence: one group per (T_s, rep), as with a twin
    plan = plan_of(tmp_path, worlds="jsbsim")
    units = group_tasks(tasks_for(plan, tmp_path / "runs"))
    assert [keys(u) for u in units] == [
        [f"severity={s},T_s={T},rep={r}" for s in (0, 2, 3)] for T in ("4", "5") for r in (0, 1)]
    # but a wind, a link setting or a lead-in changes its start: no groups
    plan = plan_of(tmp_path, worlds="jsbsim", seeds=1, axes={"simulation.wind.east_mps": [0.0, 3.0],
                                                             "link.enabled": [True, False], "simulation.settle_s": [0.0, 5.0]})
    units = group_tasks(tasks_for(plan, tmp_path / "runs"))
    assert len(units) == 8 and not any(isinstance(u, TaskGroup) for u in units)


def test_no_group_is_larger_than_max_group(tmp_path):
    # 10 runs of one twin: a group of MAX_GROUP and one of the rest
    plan = plan_of(tmp_path, axes={"simulation.turbulence.severity": [0, 1, 2, 3, 4],
                                   "simulation.turbulence.windspeed_20ft_mps": [1.0, 5.0]}, seeds=1)
    units = group_tasks(tasks_for(plan, tmp_path / "runs"))
    assert [len(keys(u)) for u in units] == [MAX_GROUP, 10 - MAX_GROUP]


def _report(run_dir: Path) -> dict:
    rep = json.loads((run_dir / "report.json").read_text())
    rep.pop("timing")
    return rep


@pytest.mark.slow
@pytest.mark.parametrize("worlds", ["both", "jsbsim"])
def test_a_group_gives_each_run_the_report_it_gets_alone(tmp_path, worlds):
    plan = plan_of(tmp_path, axes={"simulation.turbulence.severity": [0, 3]}, seeds=1, worlds=worlds)
    alone_dir, group_dir = tmp_path / "alone", tmp_path / "group"
    (unit,) = group_tasks(tasks_for(plan, group_dir))
    assert isinstance(unit, TaskGroup) and len(unit.tasks) == 2
    grouped = run_group(unit)
    alone = [run_task(t) for t in tasks_for(plan, alone_dir)]
    twin = worlds == "both"
    assert [r["twin_shared"] for r in grouped] == [twin, twin] and [r["twin_shared"] for r in alone] == [False, False]
    # the JSBSim world starts alike at both severities: the second run's first planner step is the first's
    assert [r["start_shared"] for r in grouped] == [False, True] and [r["start_shared"] for r in alone] == [False, False]
    names = ("linear", "jsbsim") if twin else ("jsbsim",)
    for g, a in zip(grouped, alone):
        assert g["failure"] is None and a["failure"] is None
        for w in names:
            for k in ("wall_s", "step_time_mean_s", "step_time_max_s"):
                g["worlds"][w].pop(k), a["worlds"][w].pop(k)
        for r in (g, a):
            r.pop("wall_s"), r.pop("twin_shared"), r.pop("start_shared")
        assert g == a
        assert _report(group_dir / g["key"]) == _report(alone_dir / a["key"])
    # the test can tell runs apart: the two severities fly different JSBSim worlds from one start
    r0, r3 = (_report(group_dir / r["key"]) for r in grouped)
    assert r0["worlds"]["jsbsim"]["min_separation_m"] != r3["worlds"]["jsbsim"]["min_separation_m"]
    if twin:
        assert r0["worlds"]["linear"] == r3["worlds"]["linear"]


@pytest.mark.slow
def test_a_run_the_twin_can_tell_apart_flies_its_own(tmp_path):
    """A group formed by hand across a planner setting: the worker's check of the whole scenario keeps
    the second run off the first's twin, and it gets its own report."""
    plan = plan_of(tmp_path, axes={"planner.T_s": [4.0, 5.0]}, seeds=1, worlds="linear")
    tasks = tasks_for(plan, tmp_path / "group")
    grouped = run_group(TaskGroup(tuple(tasks)))
    assert [r["twin_shared"] for r in grouped] == [True, False]
    (alone,) = [run_task(t) for t in tasks_for(plan, tmp_path / "alone")][1:]
    assert _report(tmp_path / "group" / alone["key"]) == _report(tmp_path / "alone" / alone["key"])


@pytest.mark.slow
def test_a_run_that_starts_otherwise_solves_its_own_first_step(tmp_path):
    """A JSBSim-alone group formed by hand across a wind (which changes the start): the planner's setup and
    first input differ, so the second run solves its own first step, and gets its own report."""
    plan = plan_of(tmp_path, axes={"simulation.wind.east_mps": [0.0, 3.0]}, seeds=1, worlds="jsbsim",
                   set={"simulation.duration_s": 20})
    grouped = run_group(TaskGroup(tuple(tasks_for(plan, tmp_path / "group"))))
    assert [(r["twin_shared"], r["start_shared"]) for r in grouped] == [(False, False), (False, False)]
    alone = [run_task(t) for t in tasks_for(plan, tmp_path / "alone")]
    for r in alone:
        assert _report(tmp_path / "group" / r["key"]) == _report(tmp_path / "alone" / r["key"])


def _flight(scn) -> tuple:
    """The linear twin's flight, without its wall-clock figures: tracks, ZOH segments, arrivals and the
    plans of every planner step."""
    from harness.sim.run_worlds import load_profiles, run_one_world

    w = run_one_world(scn, "linear", load_profiles(scn))
    tracks = {v: (t.t_s.tobytes(), t.pos_m.tobytes(), t.vel_mps.tobytes()) for v, t in w.tracks.items()}
    plans = [(s.t_s, {v: (p.t0_s, p.positions_m.tobytes(), p.accels_mps2.tobytes(), p.arrival_step)
                      for v, p in s.plans.items()}) for s in w.steps]
    return tracks, {v: s.tobytes() for v, s in w.segments.items()}, w.arrivals_s, plans


@pytest.mark.parametrize("override", ["simulation.turbulence.severity=5", "simulation.wind.north_mps=6",
                                      "simulation.settle_s=10", "link.enabled=false", "outputs.plots=false",
                                      "analysis.counterfactual=false", "name=renamed"])
def test_the_twin_never_reads_what_groups_ignore(override):
    from harness.scenario import model as sc

    base = ["simulation.duration_s=30"]
    assert _flight(sc.load(ROOT / "scenarios/headon2.yaml", base + [override])) == \
        _flight(sc.load(ROOT / "scenarios/headon2.yaml", base))


def test_the_twin_reads_its_own_model():
    from harness.scenario import model as sc

    base = ["simulation.duration_s=30"]
    assert _flight(sc.load(ROOT / "scenarios/headon2.yaml", base + ["simulation.linear_disturbance.mode=worst_case"])) != \
        _flight(sc.load(ROOT / "scenarios/headon2.yaml", base))


@pytest.mark.slow
def test_a_group_under_a_dying_worker_is_flown_again_run_by_run(tmp_path):
    """The windy run kills its worker after its group's twin and calm run have flown: the group is
    split, the calm run flies again alone and is recorded, the windy one is recorded as the death."""
    p = tmp_path / "die.yaml"
    p.write_text(yaml.safe_dump({
        "name": "die", "base": str(ROOT / "scenarios" / "headon2.yaml"), "seeds": 1,
        "axes": {"simulation.wind.east_mps": [0.0, 3.0]}, "worlds": "both", "keep": "report",
        "set": {"simulation.duration_s": 20, "planner.name": "tests.campaigns.test_sweep_groups:DiesInWind"}}))
    out = tmp_path / "out"
    assert sweep(p, out, workers=2, quiet=True, trusted_planners=("tests.campaigns.test_sweep_groups",)) == 1
    recs = {r["key"]: r for r in map(json.loads, (out / LOG).read_text().splitlines())}
    assert sorted(recs) == ["east_mps=0,rep=0", "east_mps=3,rep=0"]
    calm, windy = recs["east_mps=0,rep=0"], recs["east_mps=3,rep=0"]
    assert calm["failure"] is None and set(calm["worlds"]) == {"linear", "jsbsim"} and calm["twin_shared"] is False
    assert windy["failure"].startswith("the worker process died while flying this run")
    assert sorted(os.listdir(out / "runs")) == sorted(recs)
