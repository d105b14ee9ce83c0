"""Properties of controller_node's runtime parameters and SpinTo goals under generated values (issue 23).

Surfaces "runtime parameters" and "action", in-process on the validation the node runs (controller_tuning):

- a change is refused with a TuningRefusedError naming a parameter, or taken; never another exception;
- a refused change leaves the controller as it was (the node applies nothing of it: atomic);
- a taken change is one a scenario file could hold, commands stay finite and within the limits, and a spin
  loop it makes run converges when sampled once a control step on a pure inertia (not the ringing of issue 23,
  item 6);
- a SpinTo goal is rejected with a reason, or its tuning is such a change.

Profiles: the default keeps the suite fast; ``HYPOTHESIS_PROFILE=campaign`` runs many more examples.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any

from hypothesis import given
from hypothesis import strategies as st

from tether_ros.core.records.controls import Controls
from tether_ros.core.run.build import build_run
from tether_ros.core.run.control import CONTROLLER_MODES, Controller
from tether_ros.core.run.feedback import ControlInputs
from tether_ros.core.run.plant import check_actuator_limits
from tether_ros.core.scenario.schema import Scenario, load_scenario
from tether_ros.nodes.controller_tuning import (
    SETTERS,
    TuningRefusedError,
    apply,
    runtime_values,
    spin_goal_problem,
    tuned,
)

from tests.fuzz.profiles import examples
from tests.support.mutations import HOSTILE_NUMBERS, HOSTILE_OTHERS

FAST_EXAMPLES = 60
"""Examples in `make test`: under two seconds (a validation takes about a millisecond)."""
EXAMPLES = examples(FAST_EXAMPLES)

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
RUNS = {name: load_scenario(SCENARIOS / f"{name}.yaml") for name in ("s3_motorised_circular", "s6_loss_circular_50")}
"""A 5 s step without the axial drive, and a 1 s step with it (and on_event: loss)."""
SPIN_TO_TARGETS = {0: "target_spin_rate", 1: "target_tip_speed"}
LOOP_STEPS = 300
"""Control steps of the sampled spin loop on a pure inertia: at 1.02 times the stability limit its error has
grown more than tenfold by then (tests/core/test_control.py)."""
GROWTH_BOUND = 10.0
"""A stable PI loop's error stays within a few times the first (its overshoot); this bound is far above."""

numbers = st.one_of(
    st.sampled_from([value for value in HOSTILE_NUMBERS if isinstance(value, float | int)]),
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(min_value=-1.0, max_value=1.0),
    st.floats(min_value=1e-4, max_value=10.0),
    st.integers(min_value=-(10**30), max_value=10**30),
)
values = st.one_of(
    numbers,
    st.sampled_from(HOSTILE_OTHERS),
    st.lists(st.sampled_from([*CONTROLLER_MODES, "warp", ""]), max_size=4),
)
names = st.one_of(st.sampled_from(list(SETTERS)), st.sampled_from(["use_sim_time", "tau_max", ""]))
changes = st.lists(st.tuples(names, values), min_size=1, max_size=4)


def _controller(scenario: Scenario, switched: bool) -> Controller:
    controller = Controller(build_run(scenario).controller)
    if switched:
        controller.on_event("loss")
    return controller


def _inputs(scenario: Scenario) -> ControlInputs:
    setup = build_run(scenario)
    return setup.plant.control_inputs(setup.plant_state)


INPUTS = {name: _inputs(scenario) for name, scenario in RUNS.items()}


def _spin_loop_is_stable(controller: Controller, inputs: ControlInputs, step: float) -> bool:
    """The spin loop alone on a pure inertia (the run's), without limits, sampled every ``step``: its error
    stays within a bound of the first (a PI loop overshoots; an unstable one grows without bound)."""
    limits = dataclasses.replace(controller.config.limits, tau_max=math.inf, power_max=None)
    loop = Controller(dataclasses.replace(controller.config, limits=limits), modes=("spin_rate",))
    assert controller.config.spin_rate is not None  # the spin_rate mode runs
    target = controller.config.spin_rate.target(inputs)
    spin_rate, first_error = inputs.spin_rate, abs(target - inputs.spin_rate)
    for _ in range(LOOP_STEPS):
        torque = loop.command(dataclasses.replace(inputs, spin_rate=spin_rate), step).motor_torque
        spin_rate += torque * step / inputs.spin_inertia
    return abs(target - spin_rate) <= GROWTH_BOUND * first_error + 1e-12 * abs(target)


def _check_taken(scenario: Scenario, name: str, controller: Controller) -> None:
    """What a taken change must be: runnable, finite, within the limits, a stable spin loop."""
    inputs = INPUTS[name]
    command = controller.command(inputs, scenario.control_step)
    controls = Controls(command.motor_torque, command.axial_force)  # finite, or StateValueError
    check_actuator_limits(controller.config.limits, controls, inputs.motor_rate)
    if "spin_rate" in controller.modes:
        assert _spin_loop_is_stable(controller, inputs, scenario.control_step), "an unstable spin loop was taken"


@EXAMPLES
@given(st.sampled_from(sorted(RUNS)), st.booleans(), changes)
def test_a_generated_change_is_refused_naming_a_parameter_or_taken_as_a_file_would_be(
    name: str, switched: bool, change: list[tuple[str, Any]]
) -> None:
    scenario = RUNS[name]
    controller = _controller(scenario, switched)
    before = (controller.config, controller.modes, runtime_values(controller))
    try:
        tuning = tuned(controller, change, scenario)
    except TuningRefusedError as error:
        refusal = str(error)
    else:
        apply(controller, tuning)
        _check_taken(scenario, name, controller)
        return
    assert refusal.split(":")[0] in (*SETTERS, *(parameter for parameter, _ in change)), refusal
    assert (controller.config, controller.modes) == before[:2]
    assert str(runtime_values(controller)) == str(before[2])  # NaN-safe


@EXAMPLES
@given(st.sampled_from(sorted(RUNS)), st.booleans(), st.integers(-2, 3), numbers, numbers)
def test_a_generated_spin_to_goal_is_rejected_with_a_reason_or_makes_a_tuning_that_runs(
    name: str, switched: bool, kind: int, target: Any, tolerance: Any
) -> None:
    scenario = RUNS[name]
    controller = _controller(scenario, switched)
    target, tolerance = float(target), float(tolerance)
    problem = spin_goal_problem(controller, scenario, SPIN_TO_TARGETS, kind, target, tolerance)
    if problem:
        return
    assert math.isfinite(target)
    assert math.isfinite(tolerance)
    assert tolerance >= 0.0
    modes = ["spin_rate", *(mode for mode in controller.modes if mode == "axial_reset")]
    apply(controller, tuned(controller, [(SPIN_TO_TARGETS[kind], target), ("modes", modes)], scenario))
    _check_taken(scenario, name, controller)
