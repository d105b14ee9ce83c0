"""The controller: its configuration, the table of control laws, and the mode logic that combines them (shared
by node and headless runner). Each law's arithmetic is a pure function in ``feedback.py``.

Modes (physics.md section 5 gives the actuators):

- ``constant``: open loop, the scenario's torque and axial force, as in the papers.
- ``spin_rate``: a PI loop on the inertial spin rate (or a tip speed turned into one), within ``tau_max``
  and ``P_max`` (:func:`~tether_ros.core.run.feedback.spin_rate_torque`).
- ``axial_reset``: brings the facility to the centre of mass and holds it there
  (:func:`~tether_ros.core.run.feedback.axial_reset_force`).

Motor torque from ``spin_rate`` replaces the constant torque; axial force from ``axial_reset`` replaces the
constant force. Limits are applied last, so no command ever exceeds them.

:data:`LAWS` is the one table of control laws: each law's name (the ``Literal`` :data:`ControllerMode`, the
schema's ``controller.modes``), its gains (their scenario keys, runtime parameters and help texts), how the
scenario's section configures it, its command, its stability rule and what it needs. The scenario schema's
checks, ``build_controller`` and the controller node's runtime parameters (``nodes/controller_tuning.py``)
iterate it; a law is its row here and its gains section in ``core/scenario/sections.py``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any, Literal, get_args

from tether_ros.core.physics.model import ActuatorLimits
from tether_ros.core.run.feedback import (
    AxialResetGains,
    ControlError,
    ControlInputs,
    SpinRateGains,
    axial_reset_force,
    limit_force,
    limit_torque,
    spin_rate_torque,
    unstable_gains,
)

ControllerMode = Literal["constant", "spin_rate", "axial_reset"]
"""The control laws a controller combines: the keys of :data:`LAWS`, in its order."""
CONTROLLER_MODES: tuple[ControllerMode, ...] = get_args(ControllerMode)


@dataclass(frozen=True)
class ControllerConfig:
    modes: tuple[ControllerMode, ...] = ("constant",)
    """Names of :data:`~tether_ros.core.enumerations.CONTROLLER_MODES` (the schema's rule: the core trusts them)."""
    motor_torque: float = 0.0
    axial_force: float = 0.0
    spin_rate: SpinRateGains | None = None
    axial_reset: AxialResetGains = field(default_factory=AxialResetGains)
    on_event: dict[str, tuple[ControllerMode, ...]] = field(default_factory=dict)
    """The modes to switch to when an event of a kind (a name of ``EVENT_KINDS``) is reported."""
    limits: ActuatorLimits = field(default_factory=ActuatorLimits)

    def __post_init__(self) -> None:
        for modes in (self.modes, *self.on_event.values()):
            if "spin_rate" in modes and self.spin_rate is None:
                raise ControlError("controller.spin_rate", None, "mode spin_rate needs its gains (a spin_rate section)")


@dataclass(frozen=True)
class Command:
    motor_torque: float
    axial_force: float
    mode: str


@dataclass
class Controller:
    """The mode logic: holds the active modes and the spin loop's integral between steps."""

    config: ControllerConfig
    modes: tuple[ControllerMode, ...] = ()
    spin_integral: float = 0.0

    def __post_init__(self) -> None:
        if not self.modes:
            self.modes = self.config.modes

    def on_event(self, kind: str) -> None:
        """Switch modes when an event report of this kind arrives (if the scenario asks for it)."""
        if kind in self.config.on_event:
            self.modes = self.config.on_event[kind]
            self.spin_integral = 0.0

    def command(self, inputs: ControlInputs, dt: float) -> Command:
        """The active laws' command, in the table's order, within the limits."""
        config = self.config
        limits = config.limits
        torque, force = config.motor_torque, config.axial_force
        for name, law in LAWS.items():
            if name in self.modes:
                torque, force = law.command(self, inputs, dt, torque, force)
        return Command(
            motor_torque=limit_torque(torque, limits, inputs.motor_rate),
            axial_force=limit_force(force, limits),
            mode="+".join(self.modes),
        )


LawCommand = Callable[[Controller, ControlInputs, float, float, float], tuple[float, float]]
"""``(controller, inputs, dt, torque, force) -> (torque, force)``: a law's command, given what runs before it
(the constant torque and force, or another law's); a law that keeps state (an integral) keeps it on the
controller."""


@dataclass(frozen=True)
class Gain:
    """A law's runtime parameter: one key of its scenario section, which ``set_parameters`` may change."""

    description: str
    """The parameter's help text (``controller_node --help``, the ROS parameter's description)."""
    key: str
    """Its scenario key, whose schema rules a runtime value obeys."""
    read: Callable[[ControllerConfig], float | None]
    change: Callable[[ControllerConfig, Any], ControllerConfig]
    """The configuration with the value set: a float (None too for an ``optional`` target)."""
    optional: bool = False
    """A target that may be none: NaN at runtime (ROS parameters have no null), None here."""


@dataclass(frozen=True)
class ControlLaw:
    """One control law: a row of :data:`LAWS`."""

    gains: dict[str, Gain]
    """Its runtime parameters by name."""
    configure: Callable[[Any], dict[str, Any]]
    """The :class:`ControllerConfig` fields it sets from the scenario's ``controller`` section."""
    to_section: Callable[[ControllerConfig, dict[str, Any]], None]
    """Write its gains of a configuration into a ``controller`` section (a dumped dict), for the schema's check
    of a runtime change."""
    command: LawCommand
    unstable: Callable[[Any, float], list[tuple[str, str]]] = lambda section, step: []
    """The scenario keys of its gains in a ``controller`` section that make it unstable at a control step."""
    missing: Callable[[ControllerConfig], str] = lambda config: ""
    """What a configuration lacks for it to run ('' if nothing): a runtime change that leaves it so is refused."""
    needs_axial_drive: bool = False


def _constant_command(
    controller: Controller, inputs: ControlInputs, dt: float, torque: float, force: float
) -> tuple[float, float]:
    return torque, force


def _spin_rate_command(
    controller: Controller, inputs: ControlInputs, dt: float, torque: float, force: float
) -> tuple[float, float]:
    config = controller.config
    assert config.spin_rate is not None  # checked in ControllerConfig
    torque, controller.spin_integral = spin_rate_torque(
        inputs, config.spin_rate, controller.spin_integral, dt, config.limits
    )
    return torque, force


def _axial_reset_command(
    controller: Controller, inputs: ControlInputs, dt: float, torque: float, force: float
) -> tuple[float, float]:
    return torque, axial_reset_force(inputs, controller.config.axial_reset, controller.config.limits)


def _spin_gains(config: ControllerConfig) -> SpinRateGains:
    return config.spin_rate or SpinRateGains()


def _spin_target(name: str) -> Gain:
    """A spin_rate target; setting one clears the other, as the scenario's spin_rate section takes one."""
    other = "target_tip_speed" if name == "target_spin_rate" else "target_spin_rate"

    def change(config: ControllerConfig, value: float | None) -> ControllerConfig:
        gains = _spin_gains(config)
        values = {"target_spin_rate": gains.target_spin_rate, "target_tip_speed": gains.target_tip_speed, name: value}
        if value is not None:
            values[other] = None
        return replace(config, spin_rate=SpinRateGains(bandwidth=gains.bandwidth, **values))

    unit, what = ("rad/s", "inertial spin rate") if name == "target_spin_rate" else ("m/s", "tip speed")
    extra = "" if name == "target_spin_rate" else " relative to the facility"
    return Gain(
        f"{unit}, spin_rate mode's {what} target{extra} (NaN: none)",
        f"controller.spin_rate.{name}",
        lambda config: getattr(config.spin_rate, name) if config.spin_rate is not None else None,
        change,
        optional=True,
    )


def _spin_section(config: ControllerConfig, section: dict[str, Any]) -> None:
    gains = _spin_gains(config)
    spin_rate: dict[str, Any] = {"bandwidth": gains.bandwidth}
    if gains.target_tip_speed is not None:
        spin_rate["target_tip_speed"] = gains.target_tip_speed
    else:
        # No target (NaN) while spin_rate cannot run (missing): its gains obey the section's bounds all the same.
        spin_rate["target_spin_rate"] = 0.0 if gains.target_spin_rate is None else gains.target_spin_rate
    section["spin_rate"] = spin_rate


def _spin_missing(config: ControllerConfig) -> str:
    gains = config.spin_rate
    if gains is None or (gains.target_spin_rate is None and gains.target_tip_speed is None):
        return "spin_rate needs target_spin_rate or target_tip_speed (both are NaN)"
    return ""


def _reset_gain(name: str, description: str) -> Gain:
    return Gain(
        description,
        f"controller.axial_reset.{name}",
        lambda config: float(getattr(config.axial_reset, name)),
        lambda config, value: replace(config, axial_reset=replace(config.axial_reset, **{name: value})),
    )


LAWS: dict[ControllerMode, ControlLaw] = {
    "constant": ControlLaw(
        gains={
            "motor_torque": Gain(
                "N m, constant mode's motor torque",
                "controller.motor_torque",
                lambda config: config.motor_torque,
                lambda config, value: replace(config, motor_torque=value),
            ),
            "axial_force": Gain(
                "N, constant mode's axial force",
                "controller.axial_force",
                lambda config: config.axial_force,
                lambda config, value: replace(config, axial_force=value),
            ),
        },
        configure=lambda section: {"motor_torque": section.motor_torque, "axial_force": section.axial_force},
        to_section=lambda config, section: section.update(
            motor_torque=config.motor_torque, axial_force=config.axial_force
        ),
        command=_constant_command,
    ),
    "spin_rate": ControlLaw(
        gains={
            "target_spin_rate": _spin_target("target_spin_rate"),
            "target_tip_speed": _spin_target("target_tip_speed"),
            "bandwidth": Gain(
                "rad/s, spin_rate mode's closed-loop bandwidth (> 0, bandwidth x control_step < 0.828)",
                "controller.spin_rate.bandwidth",
                lambda config: _spin_gains(config).bandwidth,
                lambda config, value: replace(config, spin_rate=replace(_spin_gains(config), bandwidth=value)),
            ),
        },
        configure=lambda section: {
            "spin_rate": None
            if section.spin_rate is None
            else SpinRateGains(
                section.spin_rate.target_spin_rate, section.spin_rate.target_tip_speed, section.spin_rate.bandwidth
            )
        },
        to_section=_spin_section,
        command=_spin_rate_command,
        unstable=lambda section, step: unstable_gains(
            None if section.spin_rate is None else section.spin_rate.bandwidth, None, 1.0, step
        ),
        missing=_spin_missing,
    ),
    "axial_reset": ControlLaw(
        gains={
            "natural_frequency": _reset_gain(
                "natural_frequency",
                "rad/s, axial_reset mode's natural frequency (> 0, x control_step < 4 damping_ratio)",
            ),
            "damping_ratio": _reset_gain(
                "damping_ratio", "1, axial_reset mode's damping ratio (> 0, x natural_frequency x control_step < 1)"
            ),
        },
        configure=lambda section: {
            "axial_reset": AxialResetGains(section.axial_reset.natural_frequency, section.axial_reset.damping_ratio)
        },
        to_section=lambda config, section: section["axial_reset"].update(
            natural_frequency=config.axial_reset.natural_frequency, damping_ratio=config.axial_reset.damping_ratio
        ),
        command=_axial_reset_command,
        unstable=lambda section, step: unstable_gains(
            None, section.axial_reset.natural_frequency, section.axial_reset.damping_ratio, step
        ),
        needs_axial_drive=True,
    ),
}
"""Every control law, in the order the controller runs them (:data:`ControllerMode`'s)."""
