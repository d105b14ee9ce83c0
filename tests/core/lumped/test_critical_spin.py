"""A spin past a string's critical rate has no steady stretch: refused before the run, naming the rate.

Issue 23: ``demo_flexible`` with ``youngs_modulus: 1.0e6`` hung at t = 0 (the pre-stretch diverged to a
non-finite start) and with 1e7 tracebacked; N = 2, EA = 1e4 N, 200 kg tips at 0.5 rad/s started from a
strain of 2.8e35 and exited 0.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from tether_ros.core.lumped.initial import critical_spin_rate, gravity_gradient, lowest_axial_frequency
from tether_ros.core.lumped.plant import LumpedPlant
from tether_ros.core.lumped.settings import LumpedParameterError
from tether_ros.core.physics.tether import UniformTether
from tether_ros.core.run.build import build_run
from tether_ros.core.scenario.schema import ScenarioError, load_scenario_text

from tests.core.cases import SMALL_TETHER, SOFT_MODULUS_PA, circular_state, small_config
from tests.core.lumped.cases import lumped_start, plant

SCENARIOS = Path(__file__).resolve().parents[3] / "scenarios"
HANG_GUARD_S = 60
"""s; each refusal below takes well under a second (the 1e6 Pa one hung for ever before)."""


def test_one_segment_s_critical_spin_is_its_stiffness_over_its_tip_mass() -> None:
    """N = 1: ``M phi'^2 = EA / L0`` (M the tip's mass with the half segment it carries), less the gradient."""
    config = small_config(end_masses=(200.0, 300.0))
    lumped = plant(config, segments=1)
    state = lumped_start(lumped, circular_state(config))
    origin, up = state.facility_position, state.offsets[-1] / np.linalg.norm(state.offsets[-1])
    stiffness = SOFT_MODULUS_PA * SMALL_TETHER.cross_section_area / SMALL_TETHER.half_length
    half_segment = 0.5 * SMALL_TETHER.material_density * SMALL_TETHER.cross_section_area * SMALL_TETHER.half_length
    radius = float(np.linalg.norm(origin))
    cosine = float(origin @ up) / radius
    gradient = 3.986004418e14 / radius**3 * (3.0 * cosine**2 - 1.0)
    for end, tip, direction in ((1, 200.0, up), (2, 300.0, -up)):
        expected = math.sqrt(stiffness / (tip + half_segment) - gradient)
        assert gravity_gradient(lumped.chain, origin, direction) == pytest.approx(gradient, rel=1e-12)
        assert critical_spin_rate(lumped.chain, end, origin, direction) == pytest.approx(expected, rel=1e-12)


def test_a_fine_uniform_chain_s_critical_spin_approaches_the_continuum_string_s_lowest_mode() -> None:
    """No tip masses, N = 200: ``omega_1 = (pi / 2) sqrt(E / rho) / l``, the chain O(1/N^2) below it."""
    config = small_config(end_masses=(0.0, 0.0))
    lumped = plant(config, segments=200)
    continuum = 0.5 * math.pi * math.sqrt(SOFT_MODULUS_PA / SMALL_TETHER.material_density) / SMALL_TETHER.half_length
    for end in (1, 2):
        assert lowest_axial_frequency(lumped.chain, end) == pytest.approx(continuum, rel=1e-4)


def _spin_at(fraction: float, segments: int = 3) -> float:
    """rad/s, ``fraction`` of the smaller critical spin of the two sub-spans of the small soft tether."""
    config = small_config(end_masses=(200.0, 200.0))
    lumped = plant(config, segments)
    state = lumped_start(lumped, circular_state(config))
    origin, up = state.facility_position, state.offsets[-1] / np.linalg.norm(state.offsets[-1])
    return fraction * min(
        critical_spin_rate(lumped.chain, 1, origin, up), critical_spin_rate(lumped.chain, 2, origin, -up)
    )


@pytest.mark.timeout(HANG_GUARD_S)
def test_a_spin_just_below_the_critical_rate_starts_stretched_and_one_just_past_it_is_refused_naming_it() -> None:
    config = small_config(end_masses=(200.0, 200.0))
    lumped = plant(config)
    orbit_rate = circular_state(config).theta_dot
    below = _spin_at(0.99)
    stretched = lumped_start(lumped, circular_state(config, psi_dot=below - orbit_rate))
    tip = float(np.linalg.norm(stretched.offsets[-1]))
    assert math.isfinite(tip)
    assert tip > 10.0 * SMALL_TETHER.half_length  # near critical the stretch is many lengths, but steady
    past = _spin_at(1.001)
    with pytest.raises(LumpedParameterError) as error:
        lumped_start(lumped, circular_state(config, psi_dot=past - orbit_rate))
    assert error.value.parameter == "tether.youngs_modulus"
    assert f"critical spin rate of {past / 1.001:.6g} rad/s" in error.value.requirement
    assert "needs a modulus above" in error.value.requirement


def test_the_issue_s_string_spinning_past_its_critical_rate_is_refused_rather_than_started_at_a_strain_of_1e35() -> (
    None
):
    """N = 2, l = 1 km, EA = 1e4 N, 200 kg tips at 0.5 rad/s: ``M phi'^2 = 50 N/m`` against ``EA / L0 = 20 N/m``."""
    line = UniformTether(half_length=1000.0, material_density=970.0, cross_section_area=5.0e-6)
    config = small_config(line, end_masses=(200.0, 200.0))
    lumped = plant(config, segments=2, modulus=1.0e4 / line.cross_section_area)
    orbit_rate = circular_state(config).theta_dot
    with pytest.raises(LumpedParameterError, match="too soft for the spin of 0.5 rad/s: end 1's sub-span"):
        lumped_start(lumped, circular_state(config, psi_dot=0.5 - orbit_rate))


@pytest.mark.timeout(HANG_GUARD_S)
def test_a_spin_a_hair_below_the_critical_rate_is_refused_rather_than_started_from_an_unsettled_stretch() -> None:
    config = small_config(end_masses=(200.0, 200.0))
    lumped = plant(config)
    orbit_rate = circular_state(config).theta_dot
    with pytest.raises(LumpedParameterError, match="does not settle in 10,000 passes"):
        lumped_start(lumped, circular_state(config, psi_dot=_spin_at(0.9995) - orbit_rate))


@pytest.mark.timeout(HANG_GUARD_S)
@pytest.mark.parametrize("modulus", ["1.0e6", "1.0e7"])
def test_demo_flexible_with_a_soft_line_is_refused_before_the_run_naming_the_critical_spin(modulus: str) -> None:
    """1e6 Pa (the schema's minimum) hung for ever at t = 0; 1e7 Pa tracebacked with an OverflowError."""
    text = (
        (SCENARIOS / "demo_flexible.yaml").read_text().replace("youngs_modulus: 135.0e9", f"youngs_modulus: {modulus}")
    )
    with pytest.raises(ScenarioError) as error:
        build_run(load_scenario_text(text, "soft.yaml"), "soft.yaml")
    message = str(error.value)
    assert message.startswith("soft.yaml: tether.youngs_modulus: ")
    assert "too soft for the spin of 0.230796 rad/s" in message
    assert "critical spin rate of" in message
    if modulus == "1.0e6":  # the numbers docs/flexible.md quotes
        assert "critical spin rate of 0.00486" in message
        assert "needs a modulus above 2.029e+09 Pa" in message


def test_the_shipped_flexible_demo_spins_far_below_its_critical_rate() -> None:
    """The real Zylon line: its critical spin (1.88 rad/s, docs/flexible.md) is eight times the demo's."""
    setup = build_run(load_scenario_text((SCENARIOS / "demo_flexible.yaml").read_text(), "demo_flexible.yaml"))
    assert isinstance(setup.plant, LumpedPlant)
    chain = setup.plant.chain
    state = setup.plant_state
    origin, up = state.facility_position, state.offsets[-1] / np.linalg.norm(state.offsets[-1])
    for end, direction in ((1, up), (2, -up)):
        assert critical_spin_rate(chain, end, origin, direction) == pytest.approx(1.88, abs=0.005)


def test_a_density_too_small_for_the_nodes_frequencies_is_refused_naming_the_key() -> None:
    """The scenario fuzz campaign: 1e-300 kg/m^3 raised scipy's "array must not contain infs or NaNs"."""
    text = (SCENARIOS / "f4_libration.yaml").read_text()
    density = next(line for line in text.splitlines() if line.strip().startswith("material_density:"))
    text = text.replace(density, density.split(":")[0] + ": 1.0e-300")
    with pytest.raises(ScenarioError) as error:
        build_run(load_scenario_text(text, "light.yaml"), "light.yaml")
    message = str(error.value)
    assert message.startswith("light.yaml: tether.material_density: "), message
    assert "too light for the lumped model" in message
