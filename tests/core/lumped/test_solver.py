"""The lumped model on the implicit solver: what its error control holds and what it leaves out."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tether_ros.core.lumped.layout import LumpedLayout
from tether_ros.core.physics.tether import UniformTether
from tether_ros.core.records.controls import Controls
from tether_ros.core.rigid.state import StateLayout
from tether_ros.core.run.settings import IntegratorSettings

from tests.core.cases import circular_state, small_config
from tests.core.lumped.cases import lumped_start, plant, run

F5_LIKE_TETHER = UniformTether(half_length=50_000.0, material_density=970.0, cross_section_area=62.83e-6)
"""F5's tether (3,047.6 kg per sub-span); with E = 2.5e14 Pa its default clamps hold k = EA L0 = 4e14 N m/rad."""
STIFF_MODULUS_PA = 2.5e14
TORQUE_STEP_NM = 5.0e6
SPAN_S = 0.1
RADAU = IntegratorSettings(method="Radau", rtol=1e-8, atol=1e-6)


def test_the_dissipated_energy_is_outside_the_error_norm_and_every_other_component_inside() -> None:
    layout = LumpedLayout(segments_per_span=3, outrigger=False)
    tolerances = RADAU.absolute_tolerance(layout)
    assert isinstance(tolerances, np.ndarray)
    assert tolerances[layout.index("dissipated_energy")] == math.inf
    others = np.delete(tolerances, layout.index("dissipated_energy"))
    assert np.all(others == RADAU.atol)
    chosen = IntegratorSettings(method="Radau", component_atol={"dissipated_energy": 1e-3})
    chosen_tolerances = chosen.absolute_tolerance(layout)
    assert isinstance(chosen_tolerances, np.ndarray)
    assert chosen_tolerances[layout.index("dissipated_energy")] == 1e-3


def test_the_rigid_layout_keeps_the_scalar_tolerance() -> None:
    layout = StateLayout(axial=True, outrigger=False)
    assert RADAU.absolute_tolerance(layout) == RADAU.atol


def test_a_torque_step_on_a_stiff_tether_stays_on_long_steps_and_dissipates_what_a_monitored_run_does() -> None:
    # The default clamps overdamp the rotor (c / I_r about 1e10 /s): held to atol, the dissipation's integrand
    # on that mode kept Radau near 1e-11 s steps (F5's first 10 s took 700,000 evaluations).
    config = small_config(F5_LIKE_TETHER, end_masses=(1000.0, 1000.0))
    lumped = plant(config, segments=2, modulus=STIFF_MODULUS_PA)
    start = lumped_start(lumped, circular_state(config, psi_dot=0.01))
    controls = Controls(motor_torque=TORQUE_STEP_NM)
    free = run(lumped, start, controls, SPAN_S, SPAN_S, RADAU)
    monitored_settings = IntegratorSettings(method="Radau", rtol=RADAU.rtol, atol=RADAU.atol,
                                            component_atol={"dissipated_energy": RADAU.atol})  # fmt: skip
    monitored = run(lumped, start, controls, SPAN_S, SPAN_S, monitored_settings)
    assert free.nfev * 5 < monitored.nfev
    final, reference = free.states[-1], monitored.states[-1]
    assert final.dissipated_energy > 0.0
    assert final.dissipated_energy == pytest.approx(reference.dissipated_energy, rel=1e-4)
    assert final.motor_work == pytest.approx(reference.motor_work, rel=RADAU.rtol)
    energy_change = lumped.kinetic_energy(final) + lumped.potential_energy(final) - (
        lumped.kinetic_energy(start) + lumped.potential_energy(start))  # fmt: skip
    total_energy = abs(lumped.kinetic_energy(start)) + abs(lumped.potential_energy(start))
    balance = final.motor_work - final.dissipated_energy - energy_change
    assert abs(balance) < 1e-13 * total_energy  # the total energy (1e13 J) is rounded to 2e-3 J in float64
