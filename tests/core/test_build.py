"""Every shipped scenario builds into core objects that match what the scenario says."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from tether_ros.core.errors import ModelParameterError
from tether_ros.core.physics.tether import TaperedTether
from tether_ros.core.records.controls import Controls
from tether_ros.core.rigid.outputs import derived_outputs
from tether_ros.core.rigid.start import motion_state
from tether_ros.core.run import build
from tether_ros.core.run.build import build_run
from tether_ros.core.run.feedback import ControlError
from tether_ros.core.scenario.schema import ScenarioError, load_scenario, parse_scenario

SCENARIOS = sorted((Path(__file__).resolve().parents[2] / "scenarios").glob("*.yaml"))


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda path: path.name)
def test_every_shipped_scenario_builds_a_run(path: Path) -> None:
    scenario = load_scenario(path)
    setup = build_run(scenario)
    assert setup.step_count * setup.settings.control_step >= scenario.duration - 1e-9
    assert setup.settings.control_step == scenario.control_step
    assert setup.configuration.model.gravity_elements == scenario.gravity_elements


def test_the_cartmell_hanging_case_has_the_published_energies() -> None:
    """S1 (002): T ~ 380 GJ, U ~ -760 GJ."""
    setup = build_run(load_scenario(Path("scenarios/s1_hanging.yaml")))
    outputs = derived_outputs(setup.configuration, motion_state(setup.start), Controls())
    assert outputs.kinetic_energy == pytest.approx(380e9, rel=0.01)
    assert outputs.potential_energy == pytest.approx(-760e9, rel=0.01)


def test_the_sun_case_starts_at_perigee_of_the_published_orbit_with_the_published_spin() -> None:
    """S7 (000 Table 1): r_p0 = 6,728 km, r_a0 = 10,360 km, spin 0.2307959 rad/s before capture."""
    setup = build_run(load_scenario(Path("scenarios/s7_capture_ideal.yaml")))
    assert isinstance(setup.configuration.model.tether, TaperedTether)
    outputs = derived_outputs(setup.configuration, motion_state(setup.start), Controls())
    assert outputs.com_orbit.perigee_radius == pytest.approx(6.728e6, rel=1e-12)
    assert outputs.com_orbit.apogee_radius == pytest.approx(1.036e7, rel=1e-12)
    assert outputs.spin_rate == pytest.approx(0.2307959, abs=1e-7)
    assert outputs.end1_mass == pytest.approx(200.0, rel=1e-15)


def test_a_start_given_by_its_orbit_with_the_facility_off_the_middle_keeps_the_centre_of_mass_on_that_orbit() -> None:
    """V6 starts this way: the satellite 19,695 m above the Shuttle at the apogee of a 291 x 299 km orbit."""
    setup = build_run(load_scenario(Path("scenarios/v6_tss1r_cut.yaml")))
    assert setup.start.z == pytest.approx(-9841.5, rel=1e-15)
    outputs = derived_outputs(setup.configuration, motion_state(setup.start), Controls())
    assert outputs.com_orbit.perigee_radius == pytest.approx(6_669_137.0, rel=1e-12)
    assert outputs.com_orbit.apogee_radius == pytest.approx(6_677_137.0, rel=1e-12)
    # At the apogee: the centre of mass at the apogee radius, the facility below it by the centre's offset.
    assert outputs.com_orbit.true_anomaly == pytest.approx(math.pi, abs=1e-9)


@pytest.mark.parametrize(
    ("raised", "named"),
    [
        (np.linalg.LinAlgError("Singular matrix"), "facility, tether, ends: Singular matrix"),
        (OverflowError("(34, 'Numerical result out of range')"), "facility, tether, ends: (34"),
        (ZeroDivisionError("float division by zero"), "facility, tether, ends: float division by zero"),
        (ModelParameterError("limits.z_max", 3.0, "must be < 2"), "actuators.z_max: limits.z_max = 3.0: must be < 2"),
        (ModelParameterError("tether.strength", -1.0, "must be > 0"), "tether.taper.strength: tether.strength = -1.0"),
        (ControlError("controller.spin_rate", None, "needs its gains"), "controller.spin_rate: controller.spin_rate"),
    ],
    ids=lambda item: type(item).__name__ if isinstance(item, Exception) else "",
)
def test_what_the_core_raises_while_building_is_a_scenario_error_naming_the_key(
    monkeypatch: pytest.MonkeyPatch, raised: Exception, named: str
) -> None:
    """The edge: whatever slips past the schema is reported as a validation error, never a traceback."""

    def failing(scenario: object) -> None:
        raise raised

    monkeypatch.setattr(build, "build_configuration", failing)
    with pytest.raises(ScenarioError) as caught:
        build.build_run(load_scenario(SCENARIOS[0]), "case.yaml")
    assert str(caught.value).startswith(f"case.yaml: {named}")


def test_a_rigid_scenario_s_run_starts_the_rigid_plant_from_the_scenario_s_state() -> None:
    from tether_ros.core.rigid.plant import RigidPlant

    setup = build_run(load_scenario(Path("scenarios/s7_capture_ideal.yaml")))
    assert isinstance(setup.plant, RigidPlant)
    assert setup.plant.configuration == setup.configuration
    assert setup.plant_state == motion_state(setup.start)


def test_a_lumped_scenario_s_run_starts_the_lumped_plant_from_the_rigid_state_with_its_settings() -> None:
    from tether_ros.core.lumped.plant import LumpedPlant
    from tether_ros.core.lumped.settings import LumpedSettings
    from tether_ros.core.rigid.plant import RigidPlant

    from tests.lumped_scenario import SEGMENTS, small_lumped_scenario

    setup = build_run(small_lumped_scenario())
    assert isinstance(setup.plant, LumpedPlant)
    assert setup.plant.settings == LumpedSettings(
        segments=SEGMENTS, youngs_modulus=1.2e11, damping_ratio=0.05, root_stiffness=1e5, root_damping=1e3
    )
    layout = setup.plant.layout
    assert np.array_equal(layout.pack(setup.plant_state), layout.pack(setup.plant.initial_state(setup.start)))
    # The tip node starts on the rigid model's line to end 1, beyond its end by the spin's pre-stretch.
    rigid_facility, _ = RigidPlant(setup.configuration).facility(motion_state(setup.start))
    rigid_tip, _ = RigidPlant(setup.configuration).end(motion_state(setup.start), 1)
    lumped_tip, _ = setup.plant.end(setup.plant_state, 1)
    along = (rigid_tip - rigid_facility) / np.linalg.norm(rigid_tip - rigid_facility)
    offset = lumped_tip - rigid_tip
    assert abs(offset[0] * along[1] - offset[1] * along[0]) < 1e-6 * setup.configuration.half_length
    assert 0.0 < float(offset @ along) < 0.1 * setup.configuration.half_length


def test_a_lumped_tether_that_leaves_its_segments_out_takes_the_model_s_default() -> None:
    from tether_ros.core.lumped.plant import LumpedPlant
    from tether_ros.core.lumped.settings import DEFAULT_SEGMENTS

    from tests.lumped_scenario import small_lumped_scenario

    scenario = small_lumped_scenario()
    tether = scenario.tether.model_copy(update={"segments": None, "damping_ratio": None})
    setup = build_run(scenario.model_copy(update={"tether": tether}))
    assert isinstance(setup.plant, LumpedPlant)
    assert setup.plant.settings.segments == DEFAULT_SEGMENTS == 10
    assert setup.plant.settings.damping_ratio == 0.0
    assert setup.plant.shape(setup.plant_state).positions.shape == (2 * DEFAULT_SEGMENTS + 1, 2)


def test_what_the_lumped_model_refuses_is_a_scenario_error_naming_the_key() -> None:
    from tests.lumped_scenario import small_lumped_scenario

    scenario = small_lumped_scenario()
    point_facility = scenario.model_copy(update={"facility": scenario.facility.model_copy(update={"radius": 0.0})})
    with pytest.raises(ScenarioError) as caught:
        build_run(point_facility, "case.yaml")
    assert str(caught.value).startswith(
        "case.yaml: facility.radius: facility.radius = 0.0: must be > 0 with the lumped"
    )


def test_a_lumped_tether_whose_facility_starts_off_its_middle_is_refused_naming_the_scenario_key() -> None:
    from tests.lumped_scenario import small_lumped_scenario

    scenario = small_lumped_scenario()
    document = scenario.model_dump(mode="json")
    document["initial_state"] = {"coordinates": {"r": 6.9e6, "theta_dot": 1.1e-3, "z": 100.0}}
    with pytest.raises(ScenarioError) as caught:
        build_run(parse_scenario(document), "case.yaml")
    assert str(caught.value).startswith("case.yaml: initial_state.coordinates.z: initial_state.z = 100.0: must be 0")


def test_a_lumped_tether_given_its_orbit_with_the_facility_off_its_middle_is_refused_naming_that_form_s_key() -> None:
    from tests.lumped_scenario import small_lumped_scenario

    scenario = small_lumped_scenario()
    document = scenario.model_dump(mode="json")
    document["initial_state"] = {"com_orbit": {"perigee_radius": 6.9e6, "eccentricity": 0.01, "z": 100.0}}
    with pytest.raises(ScenarioError) as caught:
        build_run(parse_scenario(document), "case.yaml")
    assert str(caught.value).startswith("case.yaml: initial_state.com_orbit.z: initial_state.z = 100.0: must be 0")
