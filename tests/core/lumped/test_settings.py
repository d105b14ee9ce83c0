"""Refusals name the scenario key; the default root clamp holds within 1e-3 rad at tau_max."""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np
import pytest

from tether_ros.core.errors import ParameterError
from tether_ros.core.lumped.chain import CLAMP_DEFLECTION_AT_TAU_MAX, default_root_stiffness
from tether_ros.core.lumped.clamp import clamp
from tether_ros.core.lumped.plant import LumpedPlant
from tether_ros.core.lumped.settings import LumpedParameterError, LumpedSettings
from tether_ros.core.physics.model import Facility
from tether_ros.core.records.controls import Controls

from tests.core.cases import circular_state, small_config
from tests.core.lumped.cases import IMPLICIT, lumped_start, plant, run

BAD_SETTINGS: list[tuple[str, dict[str, Any]]] = [
    ("tether.segments", {"segments": 0}),
    ("tether.segments", {"segments": 2.0}),
    ("tether.segments", {"segments": True}),
    ("tether.youngs_modulus", {}),
    ("tether.youngs_modulus", {"youngs_modulus": -1.0}),
    ("tether.youngs_modulus", {"youngs_modulus": math.inf}),
    ("tether.damping_ratio", {"damping_ratio": -0.1}),
    ("tether.root_stiffness", {"root_stiffness": 0.0}),
    ("tether.root_damping", {"root_damping": -1.0}),
    ("tether.root_damping", {"root_damping": math.nan}),
]


@pytest.mark.parametrize(("key", "values"), BAD_SETTINGS)
def test_an_unusable_setting_is_refused_naming_its_scenario_key(key: str, values: dict[str, Any]) -> None:
    arguments = {"youngs_modulus": 1e9} | values if key != "tether.youngs_modulus" else values
    with pytest.raises(LumpedParameterError) as caught:
        LumpedSettings(**arguments)
    assert caught.value.parameter == key
    assert isinstance(caught.value, ParameterError)


def test_the_axial_drive_is_refused_with_the_lumped_model() -> None:
    config = small_config()
    driven = replace(config, model=replace(config.model, axial_drive=True))
    with pytest.raises(LumpedParameterError) as caught:
        LumpedPlant.of(driven, LumpedSettings(youngs_modulus=1e9))
    assert caught.value.parameter == "axial_drive"


def test_a_facility_without_spin_inertia_is_refused_since_its_rotor_holds_the_clamps() -> None:
    config = small_config()
    pointlike = replace(config, model=replace(config.model, facility=Facility(5000.0, 0.0)))
    with pytest.raises(LumpedParameterError) as caught:
        LumpedPlant.of(pointlike, LumpedSettings(youngs_modulus=1e9))
    assert caught.value.parameter == "facility.radius"


def test_a_rigid_state_with_the_facility_off_the_middle_is_refused() -> None:
    config = small_config()
    with pytest.raises(LumpedParameterError) as caught:
        lumped_start(plant(config), replace(circular_state(config), z=10.0))
    assert caught.value.parameter == "initial_state.z"


def test_the_default_root_stiffness_is_the_larger_of_the_segment_s_and_the_torque_s() -> None:
    assert default_root_stiffness(100.0, 10.0, math.inf) == 1e4
    assert default_root_stiffness(100.0, 10.0, 1e3) == pytest.approx(2e3 / CLAMP_DEFLECTION_AT_TAU_MAX, rel=1e-15)


def test_the_default_clamps_deflect_less_than_a_milliradian_under_a_step_of_tau_max() -> None:
    tau_max = 1.0e6
    config = small_config(tau_max=tau_max, end_masses=(100.0, 0.0))
    lumped = plant(config, segments=2, modulus=5e10)
    chain = lumped.chain
    assert chain.root_stiffness == pytest.approx(2.0 * tau_max / CLAMP_DEFLECTION_AT_TAU_MAX, rel=1e-15)
    start = lumped_start(lumped, circular_state(config, psi_dot=0.05))
    # Samples every 0.5 ms over the first 0.1 s: the clamp settles within a few of its periods (about 1 ms).
    samples = [start.time + 5e-4 * k for k in range(1, 200)]
    track = run(lumped, start, Controls(motor_torque=tau_max), 0.1, 0.1, IMPLICIT, samples)
    track_long = run(lumped, track.states[-1], Controls(motor_torque=tau_max), 600.0, 60.0, IMPLICIT)
    deflections = []
    for state in (*track.states, *track_long.states):
        rotor = (math.cos(state.rotor_angle), math.sin(state.rotor_angle))
        for side, node in ((1.0, chain.facility_index + 1), (-1.0, chain.facility_index - 1)):
            held = clamp(chain, side, state.offsets[node], state.offset_rates[node], rotor, state.rotor_rate)
            deflections.append(abs(held.deflection))
    assert max(deflections) < CLAMP_DEFLECTION_AT_TAU_MAX
    assert max(deflections) > 0.1 * CLAMP_DEFLECTION_AT_TAU_MAX  # the torque does load them
    assert np.isfinite(deflections).all()
