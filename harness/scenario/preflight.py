"""Everything about a run's input that can be checked before anything runs or is written: the
profiles, each aircraft's start against its airframe, the link, signing and mirror settings (whatever
the worlds flown: a scenario is valid or not, not valid for one world only) and the --mavlink mirror.
Errors are ScenarioError, one line naming the file and the key path."""
from __future__ import annotations

from harness.link import validate_link_settings
from harness.link.settings import resolve_udpout
from harness.scenario.consistency import consistency_problems
from harness.scenario.model import Scenario, ScenarioError
from harness.sim.run_worlds import load_profiles


def preflight(scn: Scenario, source: str, mirror: str | None = None) -> dict:
    """Check the scenario against its profiles and link settings; returns the profiles by aircraft id."""

    try:
        profiles = load_profiles(scn)
    except ValueError as exc:
        if type(exc) is not ValueError:  # a ProfileError names its file already
            raise
        raise ScenarioError(f"{source}: {exc}") from None
    for i, a in enumerate(scn.aircraft):
        p = profiles[a.id]
        v = a.speed_mps if a.speed_mps is not None else p.cruise_mps
        if not p.stall_mps <= v <= 1.5 * p.v_max_mps:
            raise ScenarioError(f"{source}: aircraft.{i}.speed_mps={v:g}: outside what profile {p.name} can fly "
                                f"({p.stall_mps:g} m/s stall .. {1.5 * p.v_max_mps:g} m/s)")

    problems = consistency_problems(scn, profiles)
    if problems:
        more = f" (and {len(problems) - 1} more)" if len(problems) > 1 else ""
        raise ScenarioError(f"{source}: {problems[0]}{more}")

    if mirror:
        try:
            resolve_udpout(mirror, "--mavlink")
        except ValueError as exc:
            raise ScenarioError(" ".join(str(exc).split())) from None

    try:
        validate_link_settings(scn.link, len(scn.aircraft), scn.simulation.autopilot_hz)
    except ValueError as exc:
        raise ScenarioError(f"{source}: {' '.join(str(exc).split())}") from None
    return profiles
