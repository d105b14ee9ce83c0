"""The scenario schema refuses bad input with a message that names the key."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from tether_ros.core.constants import MU_EARTH_PAPERS_M3PS2
from tether_ros.core.scenario import (
    ScenarioError,
    load_scenario,
    load_scenario_text,
    parse_scenario,
    read_yaml,
    scenario_to_yaml,
)

SCENARIOS_DIR = Path(__file__).resolve().parents[2] / "scenarios"

MINIMAL = """
name: minimal
duration: 100
control_step: 1
facility: {mass: 5000, radius: 0.5}
tether: {half_length: 50000, material_density: 970, cross_section_area: 62.83e-6}
ends:
  end1: {payload_mass: 1000}
  end2: {payload_mass: 1000}
initial_state:
  coordinates: {r: 6.87e6, theta_dot: 1.1e-3}
"""


def _minimal() -> dict[str, object]:
    document = read_yaml(MINIMAL)
    assert isinstance(document, dict)
    return document


def test_a_minimal_scenario_takes_the_papers_defaults() -> None:
    scenario = load_scenario_text(MINIMAL)
    assert scenario.earth.mu == MU_EARTH_PAPERS_M3PS2
    assert scenario.gravity_elements == 3
    assert scenario.controller.modes == ["constant"]
    assert scenario.integrator.method == "DOP853"
    assert scenario.time.mode == "lockstep"


def test_exponents_without_a_dot_are_read_as_numbers() -> None:
    scenario = load_scenario_text(MINIMAL)
    assert scenario.tether.cross_section_area == pytest.approx(62.83e-6, rel=1e-15)
    assert scenario.initial_state.coordinates is not None
    assert scenario.initial_state.coordinates.r == pytest.approx(6.87e6, rel=1e-15)


@pytest.mark.parametrize(
    ("section", "change", "expected"),
    [
        ("facility", {"mass": -1.0}, "facility.mass: Input should be greater than or equal to 0.001"),
        ("facility", {"mass": "5000"}, "facility.mass: Input should be a valid number"),
        ("facility", {"mass": math.nan}, "facility.mass: Input should be a finite number"),
        ("facility", {"colour": "red"}, "facility.colour: unknown key"),
        ("actuators", {"motor_reaction": "sideways"}, "actuators.motor_reaction: Input should be"),
        ("actuators", {"z_max": 60000.0}, "actuators.z_max: 60000.0 m must be below tether.half_length"),
        ("actuators", {"tau_max": math.nan}, "actuators.tau_max: must be a positive number or .inf, not nan"),
        ("gravity_elements", 0, "gravity_elements: Input should be greater than or equal to 1"),
        ("control_step", 1000.0, "control_step: must not exceed duration"),
    ],
)
def test_a_bad_value_is_refused_naming_its_key(section: str, change: object, expected: str) -> None:
    document = _minimal()
    if isinstance(change, dict):
        current = document.get(section, {})
        assert isinstance(current, dict)
        document[section] = {**current, **change}
    else:
        document[section] = change
    with pytest.raises(ScenarioError) as caught:
        parse_scenario(document, "case.yaml")
    assert f"case.yaml: {expected}" in str(caught.value)


def test_a_missing_physical_quantity_is_named() -> None:
    document = _minimal()
    del document["duration"]
    with pytest.raises(ScenarioError, match=r"case.yaml: duration: missing required key"):
        parse_scenario(document, "case.yaml")


def test_an_orbit_given_by_elements_must_be_elliptic() -> None:
    document = _minimal()
    document["initial_state"] = {"com_orbit": {"perigee_radius": 6.728e6, "eccentricity": 1.0}}
    with pytest.raises(ScenarioError, match=r"initial_state.com_orbit.eccentricity: Input should be less than 1"):
        parse_scenario(document, "case.yaml")


def test_axial_reset_without_the_axial_drive_is_refused() -> None:
    document = _minimal()
    document["controller"] = {"modes": ["constant"], "on_event": {"loss": ["axial_reset"]}}
    with pytest.raises(ScenarioError, match=r"axial_drive: controller mode axial_reset needs axial_drive: true"):
        parse_scenario(document, "case.yaml")


def test_duplicate_event_ids_are_refused_at_the_second_one() -> None:
    document = _minimal()
    loss = {"id": "drop", "kind": "loss", "end": 2, "fraction": 0.5}
    document["events"] = [loss, dict(loss)]
    with pytest.raises(ScenarioError, match=r"events.1.id: duplicate id 'drop'"):
        parse_scenario(document, "case.yaml")


def test_a_capture_needs_a_velocity() -> None:
    document = _minimal()
    document["events"] = [{"id": "catch", "kind": "capture", "end": 1, "mass": 500.0}]
    with pytest.raises(ScenarioError, match=r"events.0: a capture needs mass and velocity"):
        parse_scenario(document, "case.yaml")


def test_an_unreadable_file_is_named(tmp_path: Path) -> None:
    missing = tmp_path / "nope.yaml"
    with pytest.raises(ScenarioError, match=r"nope.yaml: cannot read scenario"):
        load_scenario(missing)


def test_invalid_yaml_is_reported_as_such() -> None:
    with pytest.raises(ScenarioError, match=r"not valid YAML"):
        load_scenario_text("name: [unclosed", "broken.yaml")


def test_the_canonical_yaml_reads_back_to_the_same_scenario() -> None:
    scenario = load_scenario_text(MINIMAL)
    assert load_scenario_text(scenario_to_yaml(scenario)) == scenario


@pytest.mark.parametrize("path", sorted(SCENARIOS_DIR.glob("*.yaml")), ids=lambda path: path.name)
def test_every_shipped_scenario_is_valid(path: Path) -> None:
    scenario = load_scenario(path)
    assert scenario.name == path.stem


def test_events_of_one_group_must_share_their_trigger() -> None:
    document = _minimal()
    document["events"] = [
        {"id": "a", "kind": "loss", "end": 1, "fraction": 0.5, "group": "g", "time": 10.0},
        {"id": "b", "kind": "loss", "end": 2, "fraction": 0.5, "group": "g", "time": 20.0},
    ]
    with pytest.raises(ScenarioError, match=r"events.1.time: differs from 'a' in the same group 'g'"):
        parse_scenario(document, "case.yaml")
