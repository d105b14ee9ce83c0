"""Every shipped scenario builds into core objects that match what the scenario says."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from tether_ros.core import build
from tether_ros.core.build import build_run
from tether_ros.core.errors import ModelParameterError
from tether_ros.core.outputs import derived_outputs
from tether_ros.core.scenario import ScenarioError, load_scenario
from tether_ros.core.state import Controls
from tether_ros.core.tether import TaperedTether

SCENARIOS = sorted((Path(__file__).resolve().parents[2] / "scenarios").glob("*.yaml"))


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda path: path.name)
def test_every_shipped_scenario_builds_a_run(path: Path) -> None:
    setup = build_run(load_scenario(path))
    assert setup.step_count * setup.scenario.control_step >= setup.scenario.duration - 1e-9
    assert setup.configuration.model.gravity_elements == setup.scenario.gravity_elements


def test_the_cartmell_hanging_case_has_the_published_energies() -> None:
    """S1 (002): T ~ 380 GJ, U ~ -760 GJ."""
    setup = build_run(load_scenario(Path("scenarios/s1_hanging.yaml")))
    outputs = derived_outputs(setup.configuration, setup.initial_state, Controls())
    assert outputs.kinetic_energy == pytest.approx(380e9, rel=0.01)
    assert outputs.potential_energy == pytest.approx(-760e9, rel=0.01)


def test_the_sun_case_starts_at_perigee_of_the_published_orbit_with_the_published_spin() -> None:
    """S7 (000 Table 1): r_p0 = 6,728 km, r_a0 = 10,360 km, spin 0.2307959 rad/s before capture."""
    setup = build_run(load_scenario(Path("scenarios/s7_capture_ideal.yaml")))
    assert isinstance(setup.configuration.model.tether, TaperedTether)
    outputs = derived_outputs(setup.configuration, setup.initial_state, Controls())
    assert outputs.com_orbit.perigee_radius == pytest.approx(6.728e6, rel=1e-12)
    assert outputs.com_orbit.apogee_radius == pytest.approx(1.036e7, rel=1e-12)
    assert outputs.spin_rate == pytest.approx(0.2307959, abs=1e-7)
    assert outputs.end1_mass == pytest.approx(200.0, rel=1e-15)


@pytest.mark.parametrize(
    ("raised", "named"),
    [
        (np.linalg.LinAlgError("Singular matrix"), "facility, tether, ends: Singular matrix"),
        (OverflowError("(34, 'Numerical result out of range')"), "facility, tether, ends: (34"),
        (ZeroDivisionError("float division by zero"), "facility, tether, ends: float division by zero"),
        (ModelParameterError("limits.z_max", 3.0, "must be < 2"), "actuators.z_max: limits.z_max = 3.0: must be < 2"),
        (ModelParameterError("end_body.radius", -1.0, "must be >= 0"), "ends.radius: end_body.radius = -1.0"),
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
