"""Configurations and initial states of the validation cases (validation.md), shared by the core tests, and the
small tether the lumped model's tests and the models' conformance suite (tests/models) fly."""

from __future__ import annotations

import math

from tether_ros.core.constants import MU_EARTH_M3PS2, MU_EARTH_PAPERS_M3PS2
from tether_ros.core.physics.model import (
    ActuatorLimits,
    Configuration,
    Earth,
    EndBody,
    Facility,
    MotorReaction,
    Outrigger,
    SystemParameters,
)
from tether_ros.core.physics.tether import Tether, UniformTether
from tether_ros.core.rigid.initial import hanging_orbit_rate, state_from_coordinates
from tether_ros.core.rigid.state import MotionState
from tether_ros.core.run.settings import IntegratorSettings
from tether_ros.validation.sun2017 import SUN_TABLE_1

CARTMELL_HALF_LENGTH = 50_000.0
CARTMELL_PAYLOAD = 1000.0
S4_INITIAL = {"r": 6_870_000.0, "theta": 97.1877, "theta_dot": 0.00121485}
CIRCULAR_RADIUS = 6_870_000.0

SUN_MOON_RADIUS = SUN_TABLE_1.moon_orbit_radius
SUN_PERIGEE = SUN_TABLE_1.perigee_radius
SUN_APOGEE = SUN_TABLE_1.apogee_radius
SUN_HALF_LENGTH = SUN_TABLE_1.half_length
SUN_PAYLOAD = SUN_TABLE_1.payload_mass
SUN_SPIN_RATE = 0.2307959
"""rad/s, Table 1 of Sun et al."""


def cartmell_config(
    *,
    reaction: MotorReaction = MotorReaction.LVLH,
    axial_drive: bool = False,
    end2_payload: float = CARTMELL_PAYLOAD,
    outrigger: Outrigger | None = None,
    z_max: float | None = None,
    gravity_elements: int = 3,
) -> Configuration:
    """The Cartmell papers' tether (001, 002), papers' mu."""
    model = SystemParameters(
        earth=Earth(MU_EARTH_PAPERS_M3PS2),
        facility=Facility(mass=5000.0, radius=0.5),
        tether=UniformTether(CARTMELL_HALF_LENGTH, material_density=970.0, cross_section_area=62.83e-6),
        limits=ActuatorLimits(z_max=z_max),
        motor_reaction=reaction,
        axial_drive=axial_drive,
        outrigger=outrigger,
        gravity_elements=gravity_elements,
    )
    return Configuration(
        model,
        EndBody(equipment_mass=0.0, payload_mass=CARTMELL_PAYLOAD, radius=0.5),
        EndBody(equipment_mass=0.0, payload_mass=end2_payload, radius=0.5),
    )


def hanging_state(config: Configuration, psi: float = 0.0, z: float = 0.0) -> MotionState:
    """S1-type start: circular orbit at 6870 km, tether at ``psi`` from the vertical, no spin rate."""
    rate = hanging_orbit_rate(config, CIRCULAR_RADIUS, z)
    return state_from_coordinates(CIRCULAR_RADIUS, 0.0, 0.0, rate, psi, 0.0, z)


def s4_state() -> MotionState:
    """S4/S5 start: perigee of the e = 0.2 orbit, tether vertical, not spinning relative to LVLH."""
    return state_from_coordinates(S4_INITIAL["r"], S4_INITIAL["theta"], 0.0, S4_INITIAL["theta_dot"], 0.0, 0.0)


def sun_config(payload1: float = 0.0, payload2: float = 0.0) -> Configuration:
    """S7 before capture: capture equipment only at both ends (Sun et al. Table 1)."""
    return SUN_TABLE_1.configuration(payload1, payload2)


ORBIT_RADIUS_M = 7.0e6
SMALL_TETHER = UniformTether(half_length=10_000.0, material_density=970.0, cross_section_area=5.0e-6)
"""48.5 kg per sub-span."""
SOFT_MODULUS_PA = 2.0e8
"""A soft line: the segments of :data:`SMALL_TETHER` at N = 3 ring at about 0.7 rad/s."""
SOFT_ROOT_STIFFNESS = 2.0e4
"""N m/rad: the rotor (I_r = 625 kg m^2) on its clamps at 8 rad/s, so that an explicit solver's steps stay
near 0.5 s; undamped, so that only the segments' dampers dissipate."""
EXPLICIT = IntegratorSettings(method="DOP853", rtol=1e-11, atol=1e-9)


def small_config(
    tether: Tether = SMALL_TETHER,
    *,
    end_masses: tuple[float, float] = (100.0, 100.0),
    equipment_mass: float = 0.0,
    end_radius: float = 0.0,
    reaction: MotorReaction = MotorReaction.INERTIAL,
    axial_drive: bool = False,
    outrigger: Outrigger | None = None,
    mu: float = MU_EARTH_M3PS2,
    facility_mass: float = 5000.0,
    tau_max: float = math.inf,
) -> Configuration:
    """A facility of 5 t and 0.5 m (I_r = 625 kg m^2) with end bodies of ``end_masses`` (payloads) and
    ``equipment_mass`` each."""
    model = SystemParameters(
        earth=Earth(mu),
        facility=Facility(facility_mass, 0.5),
        tether=tether,
        limits=ActuatorLimits(tau_max=tau_max),
        motor_reaction=MotorReaction.OUTRIGGER if outrigger is not None else reaction,
        axial_drive=axial_drive,
        outrigger=outrigger,
    )
    end1, end2 = (EndBody(equipment_mass, mass, end_radius) for mass in end_masses)
    return Configuration(model, end1, end2)


def circular_state(config: Configuration, psi: float = 0.0, psi_dot: float = 0.0) -> MotionState:
    """The rigid model's state on the hanging tether's circular orbit at ``ORBIT_RADIUS_M``, at ``psi`` from the
    vertical and turning at ``psi_dot``."""
    rate = hanging_orbit_rate(config, ORBIT_RADIUS_M)
    return state_from_coordinates(ORBIT_RADIUS_M, 0.3, 0.0, rate, psi, psi_dot)
