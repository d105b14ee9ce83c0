"""controller_node's runtime parameters, without ROS: what a change does and what is refused, and why."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import pytest

from tether_ros.core.run.build import build_run
from tether_ros.core.run.control import Controller, ControllerConfig
from tether_ros.core.run.feedback import SpinRateGains
from tether_ros.core.scenario.schema import Scenario, load_scenario
from tether_ros.nodes.controller_tuning import SETTERS, TuningRefusedError, apply, runtime_values, tuned

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
S3 = load_scenario(SCENARIOS / "s3_motorised_circular.yaml")
"""Control step 5 s, 10,000 s, constant mode, no axial drive."""
S6 = load_scenario(SCENARIOS / "s6_loss_circular_50.yaml")
"""Control step 1 s, 3,000 s, the axial drive, on_event loss: constant + axial_reset."""


def _controller(scenario: Scenario = S3) -> Controller:
    return Controller(build_run(scenario).controller)


def test_every_runtime_parameter_has_a_value_a_description_and_a_scenario_key() -> None:
    values = runtime_values(_controller())
    assert set(values) == set(SETTERS)
    assert math.isnan(values["target_spin_rate"])
    assert values["modes"] == ["constant"]
    assert all(setter.key.startswith("controller.") for setter in SETTERS.values())


def test_the_values_say_the_modes_that_run_after_an_event_switch() -> None:
    controller = _controller(S6)
    controller.on_event("loss")
    assert runtime_values(controller)["modes"] == ["constant", "axial_reset"]


def test_a_refused_change_leaves_the_controller_as_it_was_and_names_the_parameter() -> None:
    controller = _controller()
    before = (controller.config, controller.modes)
    with pytest.raises(TuningRefusedError, match="^bandwidth: controller.spin_rate.bandwidth: "):
        # Taken together, or not at all: the torque is not applied either.
        tuned(controller, [("motor_torque", 2.0e6), ("target_spin_rate", 0.002), ("bandwidth", 0.0)], S3)
    with pytest.raises(TuningRefusedError, match=r"^modes: controller.modes.0: Input should be 'constant'"):
        tuned(controller, [("modes", ["warp"])], S3)
    with pytest.raises(TuningRefusedError, match="spin_rate needs target_spin_rate or target_tip_speed"):
        tuned(controller, [("modes", ["spin_rate"])], S3)
    with pytest.raises(TuningRefusedError, match="^motor_torque: controller.motor_torque: Input should be a finite"):
        tuned(controller, [("motor_torque", math.inf)], S3)
    with pytest.raises(TuningRefusedError, match="^modes: axial_drive: controller mode axial_reset needs axial_drive"):
        tuned(controller, [("modes", ["axial_reset"])], S3)
    with pytest.raises(TuningRefusedError, match="^motor_torque: must be a number, not 'a'"):
        tuned(controller, [("motor_torque", "a")], S3)
    assert (controller.config, controller.modes) == before


# (scenario, change, the parameter and scenario key refused): issue 23, items 6 and 14, each taken before.
HOSTILE_CHANGES: list[tuple[Scenario, list[tuple[str, Any]], str]] = [
    (S3, [("target_spin_rate", 1e308)], "target_spin_rate: controller.spin_rate.target_spin_rate"),
    (S3, [("target_tip_speed", -5.0)], "target_tip_speed: controller.spin_rate.target_tip_speed"),
    (S3, [("target_tip_speed", 1e9)], "target_tip_speed: controller.spin_rate.target_tip_speed"),
    (S6, [("damping_ratio", 150.0)], "damping_ratio: controller.axial_reset.damping_ratio"),
    (S6, [("natural_frequency", 1e200)], "natural_frequency: controller.axial_reset"),
    (S6, [("natural_frequency", 0.9), ("damping_ratio", 0.2)], "natural_frequency: controller.axial_reset"),
    (S3, [("target_spin_rate", 0.002), ("bandwidth", 1e200)], "bandwidth: controller.spin_rate.bandwidth: Input"),
    # S3's step is 5 s: 0.17 rad/s makes 0.85 per step, above the spin loop's 0.828 (Nyquist would allow 0.63).
    (S3, [("target_spin_rate", 0.002), ("modes", ["spin_rate"]), ("bandwidth", 0.17)], "bandwidth: controller."),
]


@pytest.mark.parametrize(("scenario", "changes", "named"), HOSTILE_CHANGES, ids=lambda item: str(item)[:50])
def test_a_runtime_value_a_scenario_file_could_not_hold_is_refused_naming_the_parameter_and_its_key(
    scenario: Scenario, changes: list[tuple[str, Any]], named: str
) -> None:
    controller = _controller(scenario)
    with pytest.raises(TuningRefusedError) as caught:
        tuned(controller, changes, scenario)
    assert str(caught.value).startswith(named), caught.value


def test_a_stable_bandwidth_is_taken_and_an_unstable_one_refused_once_the_spin_loop_can_run() -> None:
    controller = _controller()
    # While spin_rate cannot run its loop's stability does not apply, as in a scenario file.
    apply(controller, tuned(controller, [("target_spin_rate", 0.002), ("bandwidth", 0.17)], S3))
    # The change of modes makes it run: the refusal names the gain that the loop cannot run with.
    with pytest.raises(TuningRefusedError, match="^bandwidth: controller.spin_rate.bandwidth: .* would be unstable"):
        tuned(controller, [("modes", ["spin_rate"])], S3)
    apply(controller, tuned(controller, [("modes", ["spin_rate"]), ("bandwidth", 0.16)], S3))
    assert (controller.modes, controller.config.spin_rate) == (
        ("spin_rate",),
        SpinRateGains(target_spin_rate=0.002, bandwidth=0.16),
    )


def test_a_target_replaces_the_other_kind_and_a_change_of_modes_restarts_the_integral() -> None:
    controller = Controller(
        ControllerConfig(modes=("spin_rate",), spin_rate=SpinRateGains(target_tip_speed=100.0)), spin_integral=0.5
    )
    apply(controller, tuned(controller, [("target_spin_rate", 0.002)], S6))
    assert controller.config.spin_rate == SpinRateGains(target_spin_rate=0.002, target_tip_speed=None)
    assert controller.spin_integral == 0.5
    apply(controller, tuned(controller, [("modes", ["spin_rate", "axial_reset"])], S6))
    assert controller.modes == ("spin_rate", "axial_reset")
    assert controller.spin_integral == 0.0
