"""Control laws: limits are never exceeded, the spin loop does not wind up, the axial reset converges."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from tether_ros.core.physics.model import ActuatorLimits
from tether_ros.core.run.control import LAWS, Controller, ControllerConfig
from tether_ros.core.run.feedback import (
    SPIN_LOOP_GAIN_LIMIT,
    AxialResetGains,
    ControlError,
    ControlInputs,
    SpinRateGains,
    axial_reset_force,
    axial_reset_target_z,
    limit_torque,
    spin_rate_torque,
    unstable_gains,
)
from tether_ros.core.scenario import sections
from tether_ros.core.scenario.schema import ScenarioError, parse_scenario, read_yaml

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"

CARTMELL_INPUTS = ControlInputs(
    spin_rate=1.1e-3,
    motor_rate=1.1e-3,
    spin_inertia=1.0e13,
    z=0.0,
    z_dot=0.0,
    facility_mass=5000.0,
    carried_mass=6095.2 + 1050.0,
    carried_first_moment=(1000.0 - 50.0) * 50_000.0,
    tip_radius=50_000.0,
)


def test_torque_is_clamped_to_the_torque_limit_and_the_power_limit() -> None:
    limits = ActuatorLimits(tau_max=25e6, power_max=1e5)
    assert limit_torque(1e9, limits, motor_rate=1e-3) == pytest.approx(25e6, rel=1e-15)
    assert limit_torque(-1e9, limits, motor_rate=0.04) == pytest.approx(-1e5 / 0.04, rel=1e-15)


def test_a_spin_rate_mode_without_its_gains_is_refused_naming_the_scenario_key() -> None:
    with pytest.raises(ControlError, match="mode spin_rate needs its gains") as caught:
        ControllerConfig(modes=("constant",), on_event={"capture": ("spin_rate",)})
    assert caught.value.parameter == "controller.spin_rate"


def test_the_spin_loop_does_not_wind_up_while_saturated() -> None:
    """Far from the target the torque saturates; the integral must stay where it was."""
    gains = SpinRateGains(target_spin_rate=0.2, bandwidth=0.01)
    limits = ActuatorLimits(tau_max=5e6)
    torque, integral = spin_rate_torque(CARTMELL_INPUTS, gains, integral=0.0, dt=1.0, limits=limits)
    assert torque == pytest.approx(5e6, rel=1e-15)
    assert integral == 0.0


def test_the_spin_loop_reaches_its_target_on_a_rigid_rotor_without_overshooting_much() -> None:
    inertia = 1.0e13
    gains = SpinRateGains(target_spin_rate=0.02, bandwidth=0.01)
    limits = ActuatorLimits(tau_max=5e6, power_max=2e5)
    controller = Controller(ControllerConfig(modes=("spin_rate",), spin_rate=gains, limits=limits))
    rate = 0.0
    peak = 0.0
    for _ in range(200_000):
        inputs = ControlInputs(**{**CARTMELL_INPUTS.__dict__, "spin_rate": rate, "motor_rate": rate})
        command = controller.command(inputs, dt=1.0)
        assert abs(command.motor_torque) <= limits.tau_max
        assert abs(command.motor_torque * rate) <= limits.power_max * (1 + 1e-12)  # type: ignore[operator]
        rate += command.motor_torque / inertia
        peak = max(peak, rate)
    assert rate == pytest.approx(0.02, rel=1e-4)
    assert peak < 0.02 * 1.05


def test_the_axial_target_is_the_centre_of_mass_inside_the_end_stops() -> None:
    assert axial_reset_target_z(CARTMELL_INPUTS, ActuatorLimits()) == pytest.approx(
        950.0 * 50_000.0 / 7145.2, rel=1e-12
    )
    assert axial_reset_target_z(CARTMELL_INPUTS, ActuatorLimits(z_max=2000.0)) == pytest.approx(1900.0, rel=1e-12)


@pytest.mark.parametrize("spin_rate", [1.1e-3, 0.012])
def test_the_axial_reset_brings_a_bead_on_a_spinning_rod_to_its_target_within_the_force_limit(
    spin_rate: float,
) -> None:
    """The two-body model of the module docstring, saturated at 6250 N as in the papers."""
    limits = ActuatorLimits(force_max=6250.0, z_max=25_000.0)
    gains = AxialResetGains(natural_frequency=0.05, damping_ratio=1.0)
    inputs = ControlInputs(**{**CARTMELL_INPUTS.__dict__, "spin_rate": spin_rate})
    total = inputs.facility_mass + inputs.carried_mass
    reduced_mass = inputs.facility_mass * inputs.carried_mass / total
    target = axial_reset_target_z(inputs, limits)

    def rhs(_t: float, y: np.ndarray) -> list[float]:
        state = ControlInputs(**{**inputs.__dict__, "z": y[0], "z_dot": y[1]})
        force = axial_reset_force(state, gains, limits)
        assert abs(force) <= limits.force_max
        return [y[1], spin_rate**2 * (y[0] - target) + force / reduced_mass]

    solution = solve_ivp(rhs, (0.0, 2000.0), [0.0, 0.0], max_step=0.5, rtol=1e-9, atol=1e-9)
    assert solution.success
    assert abs(solution.y[0, -1] - target) < 1.0
    assert np.max(solution.y[0]) < target + 1.0


def _spin_loop_error(bandwidth_per_step: float, steps: int = 400) -> float:
    """|error| over the last 50 of ``steps`` control steps of 1 s, spin loop on a pure inertia, no limits."""
    controller = Controller(
        ControllerConfig(
            modes=("spin_rate",), spin_rate=SpinRateGains(target_spin_rate=1.0, bandwidth=bandwidth_per_step)
        )
    )
    spin_rate, errors = 0.0, []
    for _ in range(steps):
        inputs = dataclasses.replace(CARTMELL_INPUTS, spin_rate=spin_rate, motor_rate=spin_rate, spin_inertia=1.0)
        spin_rate += controller.command(inputs, 1.0).motor_torque  # I = 1 kg m^2, h = 1 s
        errors.append(abs(1.0 - spin_rate))
    return max(errors[-50:])


def _axial_reset_offset(frequency_per_step: float, damping_ratio: float, steps: int = 3000) -> float:
    """|z| + |z_dot| after ``steps`` steps of 1 s of the axial reset from z = 1 m, no spin, no limits."""
    controller = Controller(
        ControllerConfig(
            modes=("axial_reset",),
            axial_reset=AxialResetGains(natural_frequency=frequency_per_step, damping_ratio=damping_ratio),
        )
    )
    inputs = dataclasses.replace(CARTMELL_INPUTS, spin_rate=0.0, facility_mass=1.0, carried_mass=1.0,
                                 carried_first_moment=0.0)  # fmt: skip
    z, z_dot, reduced_mass = 1.0, 0.0, 0.5
    for _ in range(steps):
        acceleration = controller.command(dataclasses.replace(inputs, z=z, z_dot=z_dot), 1.0).axial_force / reduced_mass
        z, z_dot = z + z_dot + 0.5 * acceleration, z_dot + acceleration
    return abs(z) + abs(z_dot)


def test_the_sampled_spin_loop_settles_just_below_its_gain_limit_and_diverges_just_above() -> None:
    assert abs(SPIN_LOOP_GAIN_LIMIT - 0.8284) < 1e-4
    assert _spin_loop_error(0.98 * SPIN_LOOP_GAIN_LIMIT) < 1e-3
    assert not _spin_loop_error(1.02 * SPIN_LOOP_GAIN_LIMIT) < 1.0
    assert unstable_gains(0.98 * SPIN_LOOP_GAIN_LIMIT, None, 1.0, 1.0) == []
    ((key, reason),) = unstable_gains(1.02 * SPIN_LOOP_GAIN_LIMIT, None, 1.0, 1.0)
    assert key == "controller.spin_rate.bandwidth"
    assert "would be unstable" in reason


@pytest.mark.parametrize("damping_ratio", [0.1, 0.5, 1.0, 2.0])
def test_the_sampled_axial_reset_settles_just_inside_its_stability_limit_and_diverges_just_outside(
    damping_ratio: float,
) -> None:
    limit = min(4.0 * damping_ratio, 1.0 / damping_ratio)  # per control step: unstable_gains' two conditions
    assert _axial_reset_offset(0.98 * limit, damping_ratio) < 0.5
    assert not _axial_reset_offset(1.02 * limit, damping_ratio) < 2.0  # grown (to inf or NaN at the far end)
    assert unstable_gains(None, 0.98 * limit, damping_ratio, 1.0) == []
    assert unstable_gains(None, 1.02 * limit, damping_ratio, 1.0) != []


def test_a_scenario_whose_sampled_loop_is_unstable_is_refused_naming_the_gain() -> None:
    """S3's step is 5 s: a bandwidth of 0.18 rad/s (0.9 per step) passed the old rule (1 per step) and rang."""
    document = read_yaml((SCENARIOS / "s3_motorised_circular.yaml").read_text(encoding="utf-8"))
    document["controller"] = {"modes": ["spin_rate"], "spin_rate": {"target_spin_rate": 0.002, "bandwidth": 0.18}}
    with pytest.raises(ScenarioError, match=r"s3: controller.spin_rate.bandwidth: 0.18 rad/s .* would be unstable"):
        parse_scenario(document, "s3")
    document["controller"]["spin_rate"]["bandwidth"] = 0.16
    parse_scenario(document, "s3")


@pytest.mark.parametrize(("mode", "name"), [(mode, name) for mode, law in LAWS.items() for name in law.gains])
def test_each_gain_of_the_table_reads_back_what_it_sets_under_a_key_of_the_scenario(mode: str, name: str) -> None:
    gain = LAWS[mode].gains[name]  # type: ignore[index]
    config = ControllerConfig(spin_rate=SpinRateGains(target_spin_rate=0.01))
    value = 0.123
    assert gain.read(gain.change(config, value)) == value
    section: Any = {
        "controller": sections.Controller.model_validate({"spin_rate": {"target_spin_rate": 0.01}}).model_dump()
    }
    *path, last = gain.key.split(".")
    for part in path:
        section = section[part]
    assert last in section


def test_a_target_set_clears_the_other_and_none_leaves_it() -> None:
    config = ControllerConfig(spin_rate=SpinRateGains(target_spin_rate=0.01))
    tip = LAWS["spin_rate"].gains["target_tip_speed"]
    changed = tip.change(config, 50.0)
    assert changed.spin_rate == SpinRateGains(target_spin_rate=None, target_tip_speed=50.0)
    assert tip.change(config, None).spin_rate == config.spin_rate
