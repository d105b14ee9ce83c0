"""From a validated :class:`~tether_ros.core.scenario.Scenario` to the core's model, state and controller."""

from __future__ import annotations

import math
from dataclasses import dataclass

from tether_ros.core import scenario as schema
from tether_ros.core.control import AxialResetGains, ControllerConfig, SpinRateGains
from tether_ros.core.initial import state_from_com_orbit, state_from_coordinates
from tether_ros.core.integrator import IntegratorSettings
from tether_ros.core.model import (
    ActuatorLimits,
    Configuration,
    Earth,
    EndBody,
    Facility,
    MotorReaction,
    Outrigger,
    TetherModel,
)
from tether_ros.core.state import MotionState
from tether_ros.core.tether import TaperedTether, Tether, UniformTether


@dataclass(frozen=True)
class RunSetup:
    """Everything a run needs from its scenario, as core objects."""

    scenario: schema.Scenario
    configuration: Configuration
    initial_state: MotionState
    integrator: IntegratorSettings
    controller: ControllerConfig

    @property
    def step_count(self) -> int:
        """Control steps in the run (the last one may be shorter when duration is not a multiple)."""
        return math.ceil(self.scenario.duration / self.scenario.control_step - 1e-9)


def build_tether(section: schema.Tether) -> Tether:
    if section.taper is not None:
        return TaperedTether(
            half_length=section.half_length,
            material_density=section.material_density,
            strength=section.taper.strength,
            design_tip_speed=section.taper.design_tip_speed,
            design_tip_mass=section.taper.design_tip_mass,
        )
    assert section.cross_section_area is not None  # the schema requires one of the two
    return UniformTether(section.half_length, section.material_density, section.cross_section_area)


def build_limits(section: schema.Actuators) -> ActuatorLimits:
    return ActuatorLimits(
        tau_max=section.tau_max, power_max=section.power_max, force_max=section.force_max, z_max=section.z_max
    )


def build_configuration(scenario: schema.Scenario) -> Configuration:
    outrigger = scenario.outrigger
    model = TetherModel(
        earth=Earth(scenario.earth.mu),
        facility=Facility(scenario.facility.mass, scenario.facility.radius),
        tether=build_tether(scenario.tether),
        limits=build_limits(scenario.actuators),
        motor_reaction=MotorReaction(scenario.actuators.motor_reaction),
        axial_drive=scenario.axial_drive,
        outrigger=None
        if outrigger is None
        else Outrigger(outrigger.counter_mass, outrigger.half_length, outrigger.line_density),
        gravity_elements=scenario.gravity_elements,
    )
    ends = scenario.ends
    return Configuration(
        model=model,
        end1=EndBody(ends.end1.equipment_mass, ends.end1.payload_mass, ends.end1.radius),
        end2=EndBody(ends.end2.equipment_mass, ends.end2.payload_mass, ends.end2.radius),
    )


def build_initial_state(scenario: schema.Scenario, configuration: Configuration) -> MotionState:
    coordinates = scenario.initial_state.coordinates
    if coordinates is not None:
        return state_from_coordinates(
            coordinates.r, coordinates.theta, coordinates.r_dot, coordinates.theta_dot,
            coordinates.psi, coordinates.psi_dot, coordinates.z, coordinates.z_dot,
            beta=coordinates.beta, beta_dot=coordinates.beta_dot,
        )  # fmt: skip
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
        configuration, orbit.perigee_radius, eccentricity, orbit.argument_of_perigee, orbit.true_anomaly,
        orbit.psi, spin_rate=spin_rate, psi_dot=psi_dot,
    )  # fmt: skip


def build_controller(scenario: schema.Scenario) -> ControllerConfig:
    section = scenario.controller
    spin = section.spin_rate
    return ControllerConfig(
        modes=tuple(section.modes),
        motor_torque=section.motor_torque,
        axial_force=section.axial_force,
        spin_rate=None if spin is None else SpinRateGains(spin.target_spin_rate, spin.target_tip_speed, spin.bandwidth),
        axial_reset=AxialResetGains(section.axial_reset.natural_frequency, section.axial_reset.damping_ratio),
        on_event={kind: tuple(modes) for kind, modes in section.on_event.items()},
        limits=build_limits(scenario.actuators),
    )


def build_run(scenario: schema.Scenario) -> RunSetup:
    """Core objects for ``scenario``; core validation errors propagate with the parameter's name."""
    configuration = build_configuration(scenario)
    integrator = scenario.integrator
    return RunSetup(
        scenario=scenario,
        configuration=configuration,
        initial_state=build_initial_state(scenario, configuration),
        integrator=IntegratorSettings(method=integrator.method, rtol=integrator.rtol, atol=integrator.atol),
        controller=build_controller(scenario),
    )
