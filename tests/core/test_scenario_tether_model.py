"""The scenario's tether model (``tether.model: rigid | lumped``) and the keys only the lumped model reads."""

from __future__ import annotations

import math

import pytest

from tether_ros.core.lumped.spec import LUMPED_INTEGRATOR_DEFAULT, LumpedTether
from tether_ros.core.rigid.spec import RigidTether
from tether_ros.core.run.build import build_run
from tether_ros.core.scenario.bounds import MAX_SEGMENTS
from tether_ros.core.scenario.schema import (
    Scenario,
    ScenarioError,
    load_scenario_text,
    parse_scenario,
    read_yaml,
    scenario_to_yaml,
)
from tether_ros.core.scenario.sections import Integrator, Tether

RIGID = """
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
DYNEEMA_PA = 1.2e11


def _document(**tether: object) -> dict[str, object]:
    document = read_yaml(RIGID)
    assert isinstance(document, dict)
    document["tether"] = {**document["tether"], **tether}
    return document


def _refusal(document: dict[str, object]) -> str:
    """What validating ``document`` completely (loading it and building its run) refuses."""
    with pytest.raises(ScenarioError) as caught:
        build_run(parse_scenario(document, "case.yaml"), "case.yaml")
    return str(caught.value)


def test_a_tether_is_rigid_unless_the_scenario_says_otherwise() -> None:
    tether = load_scenario_text(RIGID).tether
    assert tether.model == "rigid"
    assert type(tether) is RigidTether
    assert set(RigidTether.model_fields) == set(Tether.model_fields)  # the shared keys, nothing of its own


def test_a_lumped_tether_leaves_what_it_does_not_give_to_the_model() -> None:
    tether = parse_scenario(_document(model="lumped", youngs_modulus=DYNEEMA_PA)).tether
    assert tether.model == "lumped"
    assert isinstance(tether, LumpedTether)
    assert tether.youngs_modulus == pytest.approx(DYNEEMA_PA, rel=1e-15)
    own = set(LumpedTether.model_fields) - set(Tether.model_fields) - {"youngs_modulus"}
    assert own == {"segments", "damping_ratio", "root_stiffness", "root_damping", "strength", "break_at_strength"}
    assert all(getattr(tether, key) is None for key in own)
    assert tether.breaking_stress is None  # a line breaks at its strength only when asked


def test_a_rigid_scenario_s_dump_made_lumped_is_a_lumped_scenario() -> None:
    # what a sweep or the benchmark does: the rigid tether's dump (the other models' keys None) with a model's keys
    document = parse_scenario(_document()).model_dump()
    document["tether"] = {**document["tether"], "model": "lumped", "youngs_modulus": DYNEEMA_PA}
    tether = Scenario.model_validate(document).tether
    assert isinstance(tether, LumpedTether)
    assert tether.breaking_stress is None


def test_a_lumped_tether_keeps_the_values_it_gives() -> None:
    tether = parse_scenario(
        _document(
            model="lumped",
            youngs_modulus=DYNEEMA_PA,
            segments=4,
            damping_ratio=0.05,
            root_stiffness=2.0e9,
            root_damping=1.0e6,
        )  # fmt: skip
    ).tether
    assert isinstance(tether, LumpedTether)
    assert tether.segments == 4
    assert tether.damping_ratio == pytest.approx(0.05, rel=1e-15)
    assert tether.root_stiffness == pytest.approx(2.0e9, rel=1e-15)
    assert tether.root_damping == pytest.approx(1.0e6, rel=1e-15)


def test_a_lumped_tether_without_an_integrator_section_gets_the_implicit_default_and_a_rigid_one_dop853() -> None:
    lumped = parse_scenario(_document(model="lumped", youngs_modulus=DYNEEMA_PA)).integrator
    assert lumped == Integrator(**LUMPED_INTEGRATOR_DEFAULT)  # the other keys at their defaults
    assert (lumped.method, lumped.rtol, lumped.atol) == ("CVODE_BDF", 1e-9, 1e-7)
    rigid = load_scenario_text(RIGID).integrator
    assert (rigid.method, rigid.rtol, rigid.atol) == ("DOP853", 1e-10, 1e-12)


def test_a_lumped_tether_keeps_the_integrator_its_scenario_gives() -> None:
    document = _document(model="lumped", youngs_modulus=DYNEEMA_PA)
    document["integrator"] = {"method": "DOP853", "rtol": 1e-9}
    integrator = parse_scenario(document).integrator
    assert (integrator.method, integrator.rtol, integrator.atol) == ("DOP853", 1e-9, 1e-12)


def test_a_lumped_scenario_s_canonical_yaml_reads_back_the_same() -> None:
    scenario = parse_scenario(_document(model="lumped", youngs_modulus=DYNEEMA_PA, segments=7))
    text = scenario_to_yaml(scenario)
    assert "model: lumped" in text
    assert "segments: 7" in text
    assert load_scenario_text(text) == scenario


def test_a_rigid_scenario_s_canonical_yaml_reads_back_the_same() -> None:
    scenario = load_scenario_text(RIGID)
    assert load_scenario_text(scenario_to_yaml(scenario)) == scenario


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("segments", 10),
        ("youngs_modulus", DYNEEMA_PA),
        ("damping_ratio", 0.0),
        ("root_stiffness", 1e9),
        ("root_damping", 1e5),
    ],  # fmt: skip
)
def test_a_lumped_only_key_on_a_rigid_tether_is_refused_naming_the_key(key: str, value: object) -> None:
    message = _refusal(_document(**{key: value}))
    assert f"case.yaml: tether.{key}: applies to the lumped model only, and this tether is rigid" in message
    assert "(set model: lumped)" in message


def test_a_lumped_only_key_on_an_explicitly_rigid_tether_is_refused_too() -> None:
    message = _refusal(_document(model="rigid", segments=20))
    assert "case.yaml: tether.segments: applies to the lumped model only" in message


def test_a_lumped_tether_without_a_modulus_is_refused_naming_the_key() -> None:
    message = _refusal(_document(model="lumped"))
    assert "case.yaml: tether.youngs_modulus: missing required key: a lumped tether (model: lumped)" in message


def test_an_unknown_tether_model_is_refused_naming_the_models() -> None:
    message = _refusal(_document(model="flexible"))
    assert "case.yaml: tether.model: Input should be 'rigid' or 'lumped'" in message


@pytest.mark.parametrize(
    ("key", "value", "expected"),
    [
        ("segments", 0, "tether.segments: tether.segments = 0: must be >= 1"),
        ("segments", MAX_SEGMENTS + 1, f"tether.segments: Input should be less than or equal to {MAX_SEGMENTS}"),
        ("segments", 2.5, "tether.segments: Input should be a valid integer"),
        ("youngs_modulus", -1.0, "tether.youngs_modulus: Input should be greater than or equal to 1000000"),
        ("youngs_modulus", math.inf, "tether.youngs_modulus: Input should be a finite number"),
        ("youngs_modulus", 1e19, "tether.youngs_modulus: Input should be less than or equal to 1000000000000000000"),
        ("damping_ratio", -0.1, "tether.damping_ratio: tether.damping_ratio = -0.1: must be >= 0"),
        ("damping_ratio", 101.0, "tether.damping_ratio: Input should be less than or equal to 100"),
        ("root_stiffness", 0.0, "tether.root_stiffness: tether.root_stiffness = 0.0: must be > 0"),
        ("root_damping", -1.0, "tether.root_damping: tether.root_damping = -1.0: must be >= 0"),
        ("root_damping", math.nan, "tether.root_damping: Input should be a finite number"),
    ],
)
def test_a_lumped_value_out_of_its_bounds_is_refused_naming_the_key(key: str, value: object, expected: str) -> None:
    document = _document(model="lumped", youngs_modulus=DYNEEMA_PA)
    document["tether"] = {**document["tether"], key: value}  # type: ignore[dict-item]
    assert f"case.yaml: {expected}" in _refusal(document)


def test_a_lumped_tether_with_the_axial_drive_is_refused_naming_the_key() -> None:
    document = _document(model="lumped", youngs_modulus=DYNEEMA_PA)
    document["axial_drive"] = True
    message = _refusal(document)
    assert "case.yaml: axial_drive: axial_drive = True: the lumped model has no axial drive (docs/flexible" in message


def test_shapes_go_out_every_ten_control_steps_by_default() -> None:
    assert load_scenario_text(RIGID).publish.shape_every == 10
    document = _document()
    document["publish"] = {"shape_every": 0}
    assert "case.yaml: publish.shape_every: Input should be greater than or equal to 1" in _refusal(document)
