"""The scenario schema refuses bad input with a message that names the key."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, get_args

import pytest
from pydantic import BaseModel

from tether_ros.core.constants import MU_EARTH_PAPERS_M3PS2
from tether_ros.core.run.build import build_run
from tether_ros.core.scenario.keys import tagged_members
from tether_ros.core.scenario.schema import (
    Scenario,
    ScenarioError,
    load_scenario,
    load_scenario_text,
    parse_scenario,
    read_yaml,
    scenario_to_yaml,
)
from tether_ros.core.scenario.sections import CORE_KEYS, InitialState, scenario_key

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


def _validated(document: dict[str, object]) -> None:
    """Validate ``document`` completely: load it, then build its run (the rules that need the model)."""
    build_run(parse_scenario(document, "case.yaml"), "case.yaml")


BAD_VALUES = [
    ("facility", {"mass": -1.0}, "facility.mass: Input should be greater than or equal to 0.001"),
    ("facility", {"mass": "5000"}, "facility.mass: Input should be a valid number"),
    ("facility", {"mass": math.nan}, "facility.mass: Input should be a finite number"),
    ("facility", {"colour": "red"}, "facility.colour: unknown key"),
    ("facility", {"radius": -0.5}, "facility.radius: facility.radius = -0.5: must be >= 0"),
    ("ends", {"end2": {"payload_mass": -1.0}}, "ends.end2.payload_mass: end_body.payload_mass = -1.0: must be >= 0"),
    ("ends", {"end1": {"radius": -2.0}}, "ends.end1.radius: end_body.radius = -2.0: must be >= 0"),
    ("tether", {"material_density": 0.0}, "tether.material_density: tether.material_density = 0.0: must be > 0"),
    ("tether", {"cross_section_area": -1e-6}, "tether.cross_section_area: tether.cross_section_area = -1e-06"),
    ("actuators", {"motor_reaction": "sideways"}, "actuators.motor_reaction: Input should be"),
    ("actuators", {"z_max": 60000.0}, "actuators.z_max: limits.z_max = 60000.0: must be < tether.half_length"),
    ("actuators", {"tau_max": math.nan}, "actuators.tau_max: limits.tau_max = nan: must be > 0 (inf for unlimited)"),
    ("actuators", {"force_max": 0.0}, "actuators.force_max: limits.force_max = 0.0: must be > 0 (inf for"),
    ("actuators", {"power_max": -1.0}, "actuators.power_max: limits.power_max = -1.0: must be > 0"),
    ("actuators", {"motor_reaction": "outrigger"}, "actuators.motor_reaction: motor_reaction = 'outrigger'"),
    ("gravity_elements", 0, "gravity_elements: gravity_elements = 0: must be >= 1"),
    ("gravity_elements", 1001, "gravity_elements: Input should be less than or equal to 1000"),
    ("control_step", 1000.0, "control_step: must not exceed duration"),
    ("integrator", {"rtol": 1.0}, "integrator.rtol: integrator.rtol = 1.0: must be < 1"),
    ("integrator", {"method": "Euler"}, "integrator.method: Input should be 'DOP853', 'RK45', 'RK23', 'Radau', 'BDF'"),
    ("controller", {"modes": ["spin_rate"]}, "controller.spin_rate: controller.spin_rate = None: mode spin_rate needs"),
    ("controller", {"modes": ["warp"]}, "controller.modes.0: Input should be 'constant', 'spin_rate' or 'axial_reset'"),
    (
        "initial_state",
        {"coordinates": {"r": 6.87e6, "theta_dot": 1.1e-3, "z_dot": 1.0}},
        "initial_state.coordinates.z_dot: state.z_dot = 1.0: must be 0 while the axial drive is disabled",
    ),
    (
        "initial_state",
        {"coordinates": {"r": 6.87e6, "theta_dot": 1.1e-3, "beta": 0.1}},
        "initial_state.coordinates.beta: state.beta = 0.1: beta and beta_dot must be 0 without an outrigger",
    ),
]
"""(section, change, the line that names it): the schema's rules, and the core's, which the schema reports
for a section that is one core object and build_run for what needs the model."""


@pytest.mark.parametrize(("section", "change", "expected"), BAD_VALUES, ids=lambda item: str(item)[:48])
def test_a_bad_value_is_refused_naming_its_key(section: str, change: object, expected: str) -> None:
    document = _minimal()
    if isinstance(change, dict):
        current = document.get(section, {})
        assert isinstance(current, dict)
        document[section] = {**current, **change}
    else:
        document[section] = change
    with pytest.raises(ScenarioError) as caught:
        _validated(document)
    assert f"case.yaml: {expected}" in str(caught.value)


@pytest.mark.parametrize(
    ("section", "change", "expected"),
    [
        ("ends", {"end2": {"payload_mass": -1.0}}, "ends.end2.payload_mass: end_body.payload_mass = -1.0"),
        ("tether", {"material_density": 0.0}, "tether.material_density: tether.material_density = 0.0"),
        ("actuators", {"tau_max": 0.0}, "actuators.tau_max: limits.tau_max = 0.0: must be > 0"),
    ],
)
def test_a_core_rule_of_one_section_is_reported_by_loading_alone_with_the_schema_s_other_problems(
    section: str, change: dict[str, object], expected: str
) -> None:
    document = _minimal()
    current = document.get(section, {})
    assert isinstance(current, dict)
    document[section] = {**current, **change}
    document["duration"] = -1.0
    with pytest.raises(ScenarioError) as caught:
        parse_scenario(document, "case.yaml")
    assert f"case.yaml: {expected}" in str(caught.value)
    assert "case.yaml: duration: Input should be greater than 0" in str(caught.value)


def test_a_core_parameter_name_is_translated_to_its_scenario_key_by_the_one_table() -> None:
    assert scenario_key("limits.z_max") == "actuators.z_max"
    assert scenario_key("motor_reaction") == "actuators.motor_reaction"
    assert scenario_key("tether.strength") == "tether.taper.strength"
    assert scenario_key("initial_state.z") == "initial_state.coordinates.z"
    assert scenario_key("state.z_dot") == "initial_state.coordinates.z_dot"
    assert scenario_key("initial_state.z", "com_orbit") == "initial_state.com_orbit.z"
    assert scenario_key("state.z_dot", "com_orbit") == "initial_state.com_orbit.z_dot"
    assert scenario_key("facility.radius") == "facility.radius"
    assert scenario_key("tether.half_length") == "tether.half_length"
    assert scenario_key("limits") == "limits"


def _sections_of(annotation: Any) -> list[type[BaseModel]]:
    """The sections a field holds: each model's of the tether union, else the one (inside ``X | None``)."""
    members = tagged_members(annotation)
    if members:
        return list(members.values())
    return [next(arg for arg in (annotation, *get_args(annotation)) if isinstance(arg, type))]


def test_every_key_of_the_table_is_a_key_of_the_schema() -> None:
    forms = list(InitialState.model_fields)
    for _, template in CORE_KEYS:
        for key in {template.format(form=form) for form in forms}:
            _assert_a_schema_key(key)


def _assert_a_schema_key(key: str) -> None:
    sections: list[type[BaseModel]] = [Scenario]
    *parents, last = key.rstrip(".").split(".")
    for part in parents:
        sections = [found for section in sections for found in _sections_of(section.model_fields[part].annotation)]
    assert any(last in section.model_fields for section in sections), key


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
    with pytest.raises(ScenarioError, match=r"events.1.id: duplicate id 'drop' \(events.0 has it too\)"):
        parse_scenario(document, "case.yaml")


def test_a_capture_needs_a_velocity() -> None:
    document = _minimal()
    document["events"] = [{"id": "catch", "kind": "capture", "end": 1, "mass": 500.0}]
    with pytest.raises(ScenarioError, match=r"events\[catch\]: a capture needs mass and velocity"):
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
    with pytest.raises(ScenarioError, match=r"events\[b\].time: differs from 'a' in the same group 'g'"):
        parse_scenario(document, "case.yaml")


@pytest.mark.parametrize(
    ("typed", "meant", "section"),
    [("control_stpe", "control_step", ()), ("half_lenght", "half_length", ("tether",)),
     ("equipmnt_mass", "equipment_mass", ("ends", "end1"))],
)  # fmt: skip
def test_an_unknown_key_near_a_known_one_is_told_which_it_may_mean(
    typed: str, meant: str, section: tuple[str, ...]
) -> None:
    """Issue 22: ``control_stpe: unknown key`` beside ``control_step: missing`` and nothing to join them."""
    document = read_yaml((SCENARIOS_DIR / "s7_capture_ideal.yaml").read_text(encoding="utf-8"))
    node = document
    for part in section:
        node = node[part]
    node[typed] = node.pop(meant)
    with pytest.raises(ScenarioError) as refusal:
        parse_scenario(document, "case.yaml")
    where = ".".join([*section, typed])
    assert f"case.yaml: {where}: unknown key (did you mean {meant}?)" in str(refusal.value).splitlines()


def test_an_unknown_key_near_no_known_one_is_told_nothing_more() -> None:
    document = _minimal()
    document["colour"] = "blue"
    with pytest.raises(ScenarioError) as refusal:
        parse_scenario(document, "case.yaml")
    assert "case.yaml: colour: unknown key" in str(refusal.value).splitlines()


def test_an_event_s_problem_is_named_by_the_event_s_id_and_by_its_place_without_a_usable_one() -> None:
    document = _minimal()
    document["events"] = [{"id": "drop", "kind": "loss", "end": 2, "fraction": 0.5, "tyme": 3.0},
                          {"kind": "loss", "end": 2, "fraction": 0.5}]  # fmt: skip
    with pytest.raises(ScenarioError) as refusal:
        parse_scenario(document, "case.yaml")
    lines = str(refusal.value).splitlines()
    assert "case.yaml: events[drop].tyme: unknown key (did you mean time?)" in lines
    assert "case.yaml: events.1.id: missing required key" in lines
