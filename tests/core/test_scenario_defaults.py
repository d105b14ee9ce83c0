"""A key the scenario leaves out builds the core object the core makes with nothing given.

The schema reads those defaults from the core dataclasses (core/scenario/sections.py), so they are one place;
what is left to check is that building a run passes every default through unchanged.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from enum import Enum
from typing import Any

import pytest

from tether_ros.core.constants import MU_EARTH_PAPERS_M3PS2
from tether_ros.core.physics import model
from tether_ros.core.run import control, feedback
from tether_ros.core.run.build import build_run
from tether_ros.core.run.loop import RunSetup
from tether_ros.core.run.settings import IntegratorSettings, RunSettings
from tether_ros.core.scenario import sections
from tether_ros.core.scenario.schema import load_scenario_text

from tests.core.test_scenario import MINIMAL

LIMITS = {"tau_max", "power_max", "force_max", "z_max"}

_NO_DEFAULT = object()


def core_defaults(record: type[Any]) -> dict[str, Any]:
    """The defaults of a core dataclass's fields; a field without one maps to a marker."""
    found: dict[str, Any] = {}
    for field in dataclasses.fields(record):
        if field.default is not dataclasses.MISSING:
            found[field.name] = field.default
        elif field.default_factory is not dataclasses.MISSING:
            found[field.name] = field.default_factory()
        else:
            found[field.name] = _NO_DEFAULT
    return found


def comparable(value: Any) -> Any:
    """A list and a tuple of the same names are the same default, and so are an enum and its value."""
    if isinstance(value, list | tuple):
        return tuple(comparable(item) for item in value)
    if isinstance(value, Enum):
        return value.value
    return value


BUILT: dict[str, tuple[Callable[[RunSetup], Any], type[Any], set[str]]] = {
    "integrator": (lambda run: run.integrator, IntegratorSettings, {"method", "rtol", "atol", "max_steps"}),
    "model_limits": (lambda run: run.configuration.model.limits, model.ActuatorLimits, LIMITS),
    "controller_limits": (lambda run: run.controller.limits, model.ActuatorLimits, LIMITS),
    "controller": (lambda run: run.controller, control.ControllerConfig, {"modes", "motor_torque", "axial_force"}),
    "axial_reset": (
        lambda run: run.controller.axial_reset,
        feedback.AxialResetGains,
        {"natural_frequency", "damping_ratio"},
    ),
    "publish": (
        lambda run: run.settings,
        RunSettings,
        {"orbit_every", "markers_every", "released_every", "shape_every", "clock_every"},
    ),
    "system_parameters": (
        lambda run: run.configuration.model,
        model.SystemParameters,
        {"motor_reaction", "axial_drive", "gravity_elements"},
    ),
}
"""What a run built from the minimal scenario holds, the core record it is, and the keys the minimal scenario
leaves out (the spin-rate gains have no section there: the gains' own defaults are checked below)."""


@pytest.mark.parametrize(("built", "record", "left_out"), BUILT.values(), ids=BUILT)
def test_a_run_built_from_a_scenario_that_leaves_keys_out_holds_the_core_s_defaults(
    built: Callable[[RunSetup], Any], record: type[Any], left_out: set[str]
) -> None:
    held, defaults = built(build_run(load_scenario_text(MINIMAL))), core_defaults(record)
    assert isinstance(held, record)
    for name in sorted(left_out):
        assert comparable(getattr(held, name)) == comparable(defaults[name]), name


def test_spin_rate_gains_left_out_are_the_core_s() -> None:
    document = MINIMAL + "controller: {modes: [spin_rate], spin_rate: {target_spin_rate: 0.01}}\n"
    gains = build_run(load_scenario_text(document)).controller.spin_rate
    assert isinstance(gains, feedback.SpinRateGains)
    assert (gains.target_tip_speed, gains.bandwidth) == (
        core_defaults(feedback.SpinRateGains)["target_tip_speed"],
        core_defaults(feedback.SpinRateGains)["bandwidth"],
    )


def test_the_papers_gravitational_parameter_is_the_schema_s_default_and_the_core_has_none() -> None:
    """One place for mu's default: the core's Earth is always given one (docs/model.md)."""
    assert sections.Earth().mu == MU_EARTH_PAPERS_M3PS2
    assert core_defaults(model.Earth)["mu"] is _NO_DEFAULT
