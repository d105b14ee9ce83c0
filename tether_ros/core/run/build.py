"""From a validated :class:`~tether_ros.core.scenario.schema.Scenario` to the core's model, state and controller."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import partial
from typing import Any, TypeVar

import numpy as np

from tether_ros.core import registry
from tether_ros.core.errors import CoreError, EventRefusedError, ParameterError
from tether_ros.core.physics.model import (
    Configuration,
    Earth,
    MotorReaction,
    SystemParameters,
)
from tether_ros.core.physics.orbits import EARTH_RADIUS_M, elements_from_state
from tether_ros.core.records.start import StartingMotion
from tether_ros.core.rigid.initial import state_from_com_orbit, state_from_coordinates
from tether_ros.core.rigid.kinematics import com_position_and_velocity
from tether_ros.core.rigid.start import starting_motion
from tether_ros.core.rigid.state import MotionState
from tether_ros.core.run.control import LAWS, ControllerConfig
from tether_ros.core.run.integrator import band_of
from tether_ros.core.run.loop import RunSetup
from tether_ros.core.run.plant import Plant
from tether_ros.core.run.schedule import EventGroup
from tether_ros.core.run.settings import IntegratorSettings, RunSettings
from tether_ros.core.run.triggers import AlignmentTrigger, PerigeeTrigger, TimeTrigger, Trigger
from tether_ros.core.scenario import schema, sections
from tether_ros.core.scenario.bounds import MAX_MASS_RATIO, MAX_TURNS
from tether_ros.core.scenario.keys import event_key


def build_settings(scenario: schema.Scenario) -> RunSettings:
    publish = scenario.publish
    return RunSettings(
        scenario.duration,
        scenario.control_step,
        publish.orbit_every,
        publish.markers_every,
        publish.released_every,
        publish.shape_every,
        publish.clock_every,
        registry.MODELS[scenario.tether.model].shape_burst(scenario.tether),
    )


def trigger_of(event: sections.Event) -> Trigger:
    if event.trigger == "time":
        return TimeTrigger(event.time)
    if event.trigger == "perigee":
        return PerigeeTrigger(after=event.time)
    return AlignmentTrigger(end1_up=event.trigger == "end1_up", after=event.time)


def event_groups(events: Sequence[sections.Event]) -> list[EventGroup]:
    """Groups in the order their first event appears, each with its first event's trigger.

    Linear in the events (a scenario may carry thousands): each group is built once, after all have joined.
    """
    grouped: dict[str, list[sections.Event]] = {}
    for event in events:
        grouped.setdefault(event.group or event.id, []).append(event)
    return [
        EventGroup(key, trigger_of(members[0]), tuple(member.core() for member in members))
        for key, members in grouped.items()
    ]


def check_event_kinds(scenario: schema.Scenario, plant: Plant[Any]) -> None:
    """Refuse (:class:`BoundError` naming the event) an event of a kind the scenario's tether model cannot apply,
    before anything runs, instead of when its trigger comes."""
    for event in scenario.events:
        if event.kind not in plant.event_kinds:
            raise BoundError(
                f"{event_key(event.id)}.kind",
                f"the {scenario.tether.model} model cannot apply a {event.kind} event "
                f"(it applies {', '.join(plant.event_kinds)})",
            )


def build_configuration(scenario: schema.Scenario) -> Configuration:
    outrigger = scenario.outrigger
    model = SystemParameters(
        earth=Earth(scenario.earth.mu),
        facility=scenario.facility.core(),
        tether=scenario.tether.core(),
        limits=scenario.actuators.core(),
        motor_reaction=MotorReaction(scenario.actuators.motor_reaction),
        axial_drive=scenario.axial_drive,
        outrigger=None if outrigger is None else outrigger.core(),
        gravity_elements=scenario.gravity_elements,
    )
    return Configuration(model=model, end1=scenario.ends.end1.core(), end2=scenario.ends.end2.core())


def build_initial_state(scenario: schema.Scenario, configuration: Configuration) -> MotionState:
    coordinates = scenario.initial_state.coordinates
    if coordinates is not None:
        return state_from_coordinates(
            coordinates.r,
            coordinates.theta,
            coordinates.r_dot,
            coordinates.theta_dot,
            coordinates.psi,
            coordinates.psi_dot,
            coordinates.z,
            coordinates.z_dot,
            beta=coordinates.beta,
            beta_dot=coordinates.beta_dot,
        )
    orbit = scenario.initial_state.com_orbit
    assert orbit is not None  # the schema requires one of the two forms
    eccentricity = orbit.eccentricity
    if eccentricity is None:
        assert orbit.apogee_radius is not None
        eccentricity = (orbit.apogee_radius - orbit.perigee_radius) / (orbit.apogee_radius + orbit.perigee_radius)
    spin_rate, psi_dot = orbit.spin_rate, orbit.psi_dot
    if spin_rate is None and psi_dot is None:
        psi_dot = 0.0
    return state_from_com_orbit(
        configuration,
        orbit.perigee_radius,
        eccentricity,
        orbit.argument_of_perigee,
        orbit.true_anomaly,
        orbit.psi,
        spin_rate=spin_rate,
        psi_dot=psi_dot,
        z=orbit.z,
        z_dot=orbit.z_dot,
    )


def build_plant(
    scenario: schema.Scenario, configuration: Configuration, start: StartingMotion
) -> tuple[Plant[Any], Any]:
    """The tether model ``tether.model`` names (its entry in the registry), bound to ``configuration``, and its
    initial state, built on the run's starting motion.

    The keys a model's section leaves out take the model's defaults. What the model does not support, and a
    state its layout does not hold (a rate of what it keeps fixed), is refused by the core with a
    :class:`~tether_ros.core.errors.ParameterError` naming the parameter.
    """
    tether = scenario.tether
    plant, state = registry.MODELS[tether.model].build(tether, configuration, start)
    plant.layout.pack(state)  # refuses what the layout holds fixed (z_dot without the axial drive, ...)
    return plant, state


def build_controller(scenario: schema.Scenario) -> ControllerConfig:
    """The controller's configuration: each law of ``LAWS`` configures its own fields from the section."""
    section = scenario.controller
    gains: dict[str, Any] = {}
    for law in LAWS.values():
        gains.update(law.configure(section))
    return ControllerConfig(
        modes=tuple(section.modes),
        on_event={kind: tuple(modes) for kind, modes in section.on_event.items()},
        limits=scenario.actuators.core(),
        **gains,
    )


BUILD_ERRORS = (ParameterError, EventRefusedError, np.linalg.LinAlgError, ArithmeticError)
"""What building the core objects can raise on a scenario the schema let through (ArithmeticError: overflow,
division by zero); each is reported as a :class:`~tether_ros.core.scenario.schema.ScenarioError`."""

_Built = TypeVar("_Built")


def build_run(scenario: schema.Scenario, source: str = "<scenario>") -> RunSetup:
    """Core objects for ``scenario``, checked against the bounds that need the model.

    Raises :class:`~tether_ros.core.scenario.schema.ScenarioError` naming the key, whatever the core refuses, so
    that a caller validates a scenario completely by loading it and building its run.
    """
    built = partial(_built, source, state_form=scenario.initial_state.form)
    configuration = built("facility, tether, ends", lambda: build_configuration(scenario))
    rigid_state = built("initial_state", lambda: build_initial_state(scenario, configuration))
    start = built("initial_state", lambda: starting_motion(configuration, rigid_state))
    plant, plant_state = built("tether", lambda: build_plant(scenario, configuration, start))
    built("events", lambda: check_event_kinds(scenario, plant))
    integrator = scenario.integrator
    setup = RunSetup(
        configuration=configuration,
        start=start,
        plant=plant,
        plant_state=plant_state,
        integrator=built(
            "integrator",
            lambda: _integrator_settings(integrator, plant),
        ),
        controller=built("controller", lambda: build_controller(scenario)),
        settings=build_settings(scenario),
        events=tuple(built("events", lambda: event_groups(scenario.events))),
    )
    built("initial_state", lambda: check_model_bounds(setup, rigid_state))
    return setup


def _integrator_settings(integrator: sections.Integrator, plant: Plant[Any]) -> IntegratorSettings:
    """The core's settings of the scenario's ``integrator``, refused where they do not fit ``plant``."""
    settings = IntegratorSettings(
        method=integrator.method,
        rtol=integrator.rtol,
        atol=integrator.atol,
        max_steps=integrator.max_steps,
        linear_solver=integrator.linear_solver,
    )
    band_of(settings, plant)
    return settings


def _built(source: str, section: str, build: Callable[[], _Built], *, state_form: str) -> _Built:
    """``build()``, with what the core raises turned into a ScenarioError naming the key (or the section; a
    state's coordinate under the ``initial_state`` form the scenario uses, ``state_form``)."""
    try:
        return build()
    except BoundError as error:
        raise schema.ScenarioError(f"{source}: {error.key}: {error}") from None
    except BUILD_ERRORS as error:
        key = sections.scenario_key(error.parameter, state_form) if isinstance(error, ParameterError) else section
        raise schema.ScenarioError(f"{source}: {key}: {error}") from None


class BoundError(CoreError, ValueError):
    """A scenario outside a bound that needs the built model; ``key`` is the scenario key to change."""

    def __init__(self, key: str, message: str) -> None:
        super().__init__(message)
        self.key = key


def check_model_bounds(setup: RunSetup, state: MotionState) -> None:
    """The bounds of :mod:`tether_ros.core.scenario.schema` that need the model: the orbit, masses and spin-up.

    The centre of mass's orbit must stay above the Earth with the tether (its perigee more than a half-length
    above the surface), the facility must not be too light for what it carries
    (:data:`~tether_ros.core.scenario.bounds.MAX_MASS_RATIO`), and a constant motor torque held for the whole run
    must not spin the tether beyond :data:`~tether_ros.core.scenario.bounds.MAX_TURNS` turns in the run.
    ``state`` is the scenario's initial state, as the rigid model reads it (the form ``initial_state`` gives).
    """
    configuration, settings = setup.configuration, setup.settings
    position, velocity = com_position_and_velocity(configuration, state)
    orbit = elements_from_state(configuration.model.earth.mu, position, velocity)
    half_length = configuration.half_length
    if not orbit.perigee_radius - half_length > EARTH_RADIUS_M:
        raise BoundError(
            "initial_state",
            f"the centre of mass's orbit has its perigee at {orbit.perigee_radius:.6g} m: the tether (half_length "
            f"{half_length} m) would reach into the Earth (radius {EARTH_RADIUS_M} m)",
        )
    facility_mass = configuration.model.facility.mass
    ratio = configuration.total_mass / facility_mass
    if not ratio <= MAX_MASS_RATIO:
        raise BoundError(
            "facility.mass",
            f"{facility_mass} kg is {ratio:.4g} times lighter than the whole configuration "
            f"({configuration.total_mass:.6g} kg), more than {MAX_MASS_RATIO:g}",
        )
    motor_torque, duration = setup.controller.motor_torque, settings.duration
    torque = min(abs(motor_torque), configuration.model.limits.tau_max)
    inertia = configuration.mass.second_moment_about_facility(state.z) + configuration.mass.spin_inertia
    spin = abs(state.spin_rate) + torque * duration / inertia
    if not spin <= schema.max_rate(duration):
        raise BoundError(
            "controller.motor_torque",
            f"{motor_torque} N m for {duration} s spins the tether (spin inertia "
            f"{inertia:.4g} kg m^2) up to {spin:.4g} rad/s, more than {MAX_TURNS:g} turns in the run "
            f"(at most {schema.max_rate(duration):.4g} rad/s)",
        )
