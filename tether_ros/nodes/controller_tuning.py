"""controller_node's runtime parameters: the modes, targets and gains ``set_parameters`` may change (ROS-free).

One table names each parameter, its description, its scenario key and how a value changes the controller:
the modes, and each law's gains, derived from the table of laws (:data:`tether_ros.core.run.control.LAWS`). A
change is validated as a whole (a request that sets several parameters is taken or refused together) by the
scenario's own schema: the scenario with the changed controller section must pass every rule a scenario file
must (bounds, rates within the run's turns, gains within the stability of the loop sampled once a control
step, :func:`tether_ros.core.run.feedback.unstable_gains`), so a runtime value can never be one a file could not
hold. A refused change leaves the controller and the parameter as they were, with the reason for the caller.
NaN for a target means "no target" (ROS parameters have no null).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, replace
from typing import Any, cast

from pydantic import ValidationError

from tether_ros.core.run.control import LAWS, Controller, ControllerConfig, ControllerMode, Gain
from tether_ros.core.run.feedback import ControlError
from tether_ros.core.scenario.schema import Scenario, describe_validation_error
from tether_ros.nodes.errors import NodeError


class TuningRefusedError(NodeError, ValueError):
    """A runtime parameter change the controller cannot take; the message names the parameter and why."""


@dataclass(frozen=True)
class Tuning:
    """What the runtime parameters set: the configuration and the active modes."""

    config: ControllerConfig
    modes: tuple[ControllerMode, ...]


def _number(name: str, value: Any) -> float:
    """A number (its range is the schema's rule, checked with the whole change)."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise TuningRefusedError(f"{name}: must be a number, not {value!r}")
    return float(value)


def _target(name: str, value: Any) -> float | None:
    """A target, or None for NaN (no target)."""
    if isinstance(value, float) and math.isnan(value):
        return None
    return _number(name, value)


def _set_modes(tuning: Tuning, value: Any) -> Tuning:
    if isinstance(value, str) or not isinstance(value, list | tuple):
        raise TuningRefusedError(f"modes: must be a list of mode names, not {value!r}")
    # The names are the schema's rule (checked with the whole change); the core trusts them once checked.
    return replace(tuning, modes=cast(tuple[ControllerMode, ...], tuple(value)))


@dataclass(frozen=True)
class Setter:
    description: str
    key: str
    """The scenario key the parameter stands for (whose schema rules it obeys)."""
    change: Callable[[Tuning, Any], Tuning]
    """How a value changes the tuning; raises TuningRefusedError for a value that is not of the parameter's type."""


def _gain_setter(name: str, gain: Gain) -> Setter:
    """The setter of a law's gain: a number (a target: NaN for none), put into the configuration by the law."""

    def change(tuning: Tuning, value: Any) -> Tuning:
        number = _target(name, value) if gain.optional else _number(name, value)
        return replace(tuning, config=gain.change(tuning.config, number))

    return Setter(gain.description, gain.key, change)


GAINS: dict[str, Gain] = {name: gain for law in LAWS.values() for name, gain in law.gains.items()}
"""Every law's runtime parameters (``LAWS``), by name."""
SETTERS: dict[str, Setter] = {
    "modes": Setter(f"active controller modes ({', '.join(LAWS)})", "controller.modes", _set_modes),
    **{name: _gain_setter(name, gain) for name, gain in GAINS.items()},
}
"""Every runtime parameter: the modes, and each law's gains."""
OTHER_KEYS = {"axial_drive": "modes"}
"""Scenario keys outside the controller section that a runtime change can break, and the parameter to name."""


def runtime_values(controller: Controller) -> dict[str, Any]:
    """Each runtime parameter's value for what ``controller`` runs: its active modes (which an event's
    ``on_event`` switch changes), its targets (NaN: none) and gains."""
    values: dict[str, Any] = {"modes": list(controller.modes)}
    for name, gain in GAINS.items():
        value = gain.read(controller.config)
        values[name] = math.nan if value is None else value
    return values


def tuned(controller: Controller, changes: Iterable[tuple[str, Any]], scenario: Scenario) -> Tuning:
    """The controller's tuning with every change applied, or TuningRefusedError naming the first bad one.

    ``scenario``: the run's, whose schema the tuning must pass as its controller section.
    """
    tuning = Tuning(controller.config, controller.modes)
    try:
        for name, value in changes:
            if name not in SETTERS:
                raise TuningRefusedError(f"{name}: not a runtime parameter (those are {', '.join(SETTERS)})")
            tuning = SETTERS[name].change(tuning, value)
    except ControlError as error:  # ControllerConfig's own checks, run by replace()
        raise TuningRefusedError(str(error)) from None
    wanted = set(tuning.modes).union(tuning.config.modes, *tuning.config.on_event.values())
    for mode, law in LAWS.items():
        if mode in wanted and (problem := law.missing(tuning.config)):
            raise TuningRefusedError(f"modes: {problem}")
    check_against_scenario(tuning, scenario)
    return tuning


def check_against_scenario(tuning: Tuning, scenario: Scenario) -> None:
    """Raise TuningRefusedError unless ``scenario`` with the tuning as its controller section passes the schema
    (the running modes stand for the section's ``modes``, as they are what a later step runs)."""
    section = scenario.controller.model_dump()
    section["modes"] = list(tuning.modes)
    for law in LAWS.values():
        law.to_section(tuning.config, section)
    try:
        Scenario.model_validate({**scenario.model_dump(), "controller": section})
    except ValidationError as error:
        first = describe_validation_error(error, "runtime").splitlines()[0].removeprefix("runtime: ")
        location, _, message = first.partition(": ")
        raise TuningRefusedError(f"{_parameter_of(location)}: {location}: {message}") from None


def _parameter_of(location: str) -> str:
    """The runtime parameter whose scenario key ``location`` is (or is under), else the key."""
    for name, setter in SETTERS.items():
        if location == setter.key or location.startswith(setter.key + "."):
            return name
    return OTHER_KEYS.get(location, location)


def apply(controller: Controller, tuning: Tuning) -> None:
    """Put a validated tuning into the controller; a change of modes restarts the spin loop's integral."""
    if tuning.modes != controller.modes:
        controller.spin_integral = 0.0
    controller.config = tuning.config
    controller.modes = tuning.modes


DEFAULT_TOLERANCE = 0.01
"""A SpinTo goal with tolerance 0 is reached within this fraction of its target."""


def spin_goal_changes(controller: Controller, value_name: str, target: float) -> list[tuple[str, Any]]:
    """The runtime parameters a SpinTo goal sets: its target, and the spin_rate loop (with axial_reset if on)."""
    modes = ["spin_rate", *(mode for mode in controller.modes if mode == "axial_reset")]
    return [(value_name, float(target)), ("modes", modes)]


def spin_goal_problem(
    controller: Controller, scenario: Scenario, targets: Mapping[int, str], kind: int, target: float, tolerance: float
) -> str:
    """Why a SpinTo goal cannot run on ``controller`` ('' if it can): ``kind`` among ``targets`` (the runtime
    parameter of each target kind), finite values, and the tuning it makes within the scenario's rules."""
    if kind not in targets:
        return f"target_kind {kind} is none of {sorted(targets)}"
    if not (math.isfinite(target) and math.isfinite(tolerance) and tolerance >= 0.0):
        return f"target {target} and tolerance {tolerance} must be finite, the tolerance >= 0"
    if target == 0.0 and tolerance == 0.0:
        # Tolerance 0 means 1 % of |target|: for a target of 0, a value no state ever reaches exactly.
        return "a target of 0 needs a tolerance > 0"
    try:
        tuned(controller, spin_goal_changes(controller, targets[kind], target), scenario)
    except TuningRefusedError as error:
        return str(error)
    return ""
