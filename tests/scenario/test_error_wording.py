"""A bad scenario's one line says what to write instead: the route alternative to a missing goal, the key
path of an unknown profile, and the second error rather than '(and 1 more)'."""
from __future__ import annotations

import pytest

from harness.scenario.model import ScenarioError, parse

BASE = {"name": "s", "origin": {"lat_deg": 47.0, "lon_deg": 8.0}}


def _error(data: dict) -> str:
    with pytest.raises(ScenarioError) as exc:
        parse({**BASE, **data}, "s.yaml")
    text = str(exc.value)
    assert "\n" not in text
    return text


def test_a_missing_goal_names_the_route_alternative():
    text = _error({"aircraft": [{"id": "a", "start": {"x_m": 0, "y_m": 0}}]})
    assert text.startswith("s.yaml: aircraft.0.goal: missing") and "route" in text


def test_an_unknown_profile_names_the_file_and_key_path():
    text = _error({"aircraft": [{"id": "a", "profile": "c185", "start": {"x_m": 0, "y_m": 0},
                                 "goal": {"x_m": 5000, "y_m": 0}}]})
    assert text.startswith("s.yaml: aircraft.0.profile: unknown profile 'c185'; allowed: c172p")


def test_a_second_error_is_shown_not_counted():
    text = _error({"origin": {"lat_deg": 47.0}, "aircraft": [{"id": "a", "start": {"x_m": 0}, "goal": {"x_m": 1, "y_m": 2}}]})
    assert "origin.lon_deg: missing" in text and "aircraft.0.start.y_m: missing" in text
    assert "more)" not in text


def test_beyond_three_errors_the_rest_are_counted():
    text = _error({"origin": {}, "aircraft": [{"id": "a", "start": {}, "goal": {"x_m": 1, "y_m": 2}}]})
    assert text.count("missing") == 3 and text.endswith("(and 1 more)")


def test_a_profile_path_is_left_to_the_profile_loader():
    scn = parse({**BASE, "aircraft": [{"id": "a", "profile": "aircraft/profiles/c182.yaml", "start": {"x_m": 0, "y_m": 0},
                                       "goal": {"x_m": 5000, "y_m": 0}}]})
    assert scn.aircraft[0].profile.endswith("c182.yaml")
