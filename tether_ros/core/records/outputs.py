"""Derived outputs of physics.md section 8, as one flat record a ROS conversion layer can copy.

Every field of ``TetherState.msg`` except ``header`` and ``step`` appears in :class:`TetherOutputs`
under the same name (vectors as ``(x, y, 0)``); the extra fields at the end are the orbit elements of
the centre of mass and the facility (``OrbitElements.msg``) and the papers' root-load formula.

:func:`shared_fields` fills the fields every tether model derives the same way from its bodies' vectors, root
loads and energies; each model's outputs module adds its own (the coordinates, rates and lengths).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from tether_ros.core.physics.model import Configuration
from tether_ros.core.physics.orbits import OrbitElements, elements_from_state
from tether_ros.core.records.arrays import FloatArray, Vector3, vector3
from tether_ros.core.records.controls import Controls
from tether_ros.core.records.loads import RootLoad

Motion = tuple[FloatArray, FloatArray]
"""m, m/s: a body's position and velocity (frame "eci", orbit plane)."""


class WorkedState(Protocol):
    """What every model's state holds besides its coordinates: the time and the actuators' work since t = 0."""

    @property
    def time(self) -> float: ...

    @property
    def motor_work(self) -> float: ...

    @property
    def axial_work(self) -> float: ...


@dataclass(frozen=True)
class TetherOutputs:
    """Field names and units as in ``TetherState.msg`` (plus the extras documented there)."""

    time: float
    r: float
    theta: float
    psi: float
    z: float
    beta: float
    r_dot: float
    theta_dot: float
    psi_dot: float
    z_dot: float
    beta_dot: float
    spin_rate: float
    com_offset: float
    end1_mass: float
    end2_mass: float
    end1_relative_speed: float
    end2_relative_speed: float
    end1_root_load: float
    end2_root_load: float
    end1_root_stress: float
    end2_root_stress: float
    kinetic_energy: float
    potential_energy: float
    total_energy: float
    motor_work: float
    axial_work: float
    angular_momentum: float
    motor_torque: float
    axial_force: float
    facility_position: Vector3
    facility_velocity: Vector3
    com_position: Vector3
    com_velocity: Vector3
    end1_position: Vector3
    end1_velocity: Vector3
    end2_position: Vector3
    end2_velocity: Vector3
    motor_rate: float
    spin_inertia: float
    elastic_energy: float
    dissipated_energy: float
    max_tension: float
    end1_stretched_length: float
    end2_stretched_length: float
    end1_papers_root_load: float
    """N, ``(M_tip l + lam l^2/2) psi'^2``, for comparison with the papers (not in the message)."""
    end2_papers_root_load: float
    com_orbit: OrbitElements
    """Osculating elements of the centre of mass (body "com")."""
    facility_orbit: OrbitElements
    """Osculating elements of the facility (body "facility")."""


def shared_fields(configuration: Configuration, state: WorkedState, controls: Controls, mu: float, facility: Motion,
                  com: Motion, ends: Mapping[int, Motion], loads: Mapping[int, RootLoad], kinetic: float,
                  potential: float) -> dict[str, Any]:  # fmt: skip
    """The :class:`TetherOutputs` fields every model fills alike, by name: the time and the actuators' work of
    ``state``, the motor torque held over the step, the end masses, the facility's, centre of mass's and ends'
    vectors (``ends`` by end, 1 and 2) with the ends' speeds relative to the facility, the root loads, the energies
    and the orbits (``mu``: the gravitational parameter the model flies with)."""
    facility_r, facility_v = facility
    com_r, com_v = com
    return {
        "time": state.time,
        "end1_mass": configuration.end1.mass,
        "end2_mass": configuration.end2.mass,
        "end1_relative_speed": float(np.linalg.norm(ends[1][1] - facility_v)),
        "end2_relative_speed": float(np.linalg.norm(ends[2][1] - facility_v)),
        "end1_root_load": loads[1].load,
        "end2_root_load": loads[2].load,
        "end1_root_stress": loads[1].stress,
        "end2_root_stress": loads[2].stress,
        "kinetic_energy": kinetic,
        "potential_energy": potential,
        "total_energy": kinetic + potential,
        "motor_work": state.motor_work,
        "axial_work": state.axial_work,
        "motor_torque": controls.motor_torque,
        "facility_position": vector3(facility_r),
        "facility_velocity": vector3(facility_v),
        "com_position": vector3(com_r),
        "com_velocity": vector3(com_v),
        "end1_position": vector3(ends[1][0]),
        "end1_velocity": vector3(ends[1][1]),
        "end2_position": vector3(ends[2][0]),
        "end2_velocity": vector3(ends[2][1]),
        "end1_papers_root_load": loads[1].papers_load,
        "end2_papers_root_load": loads[2].papers_load,
        "com_orbit": elements_from_state(mu, com_r, com_v, "com"),
        "facility_orbit": elements_from_state(mu, facility_r, facility_v, "facility"),
    }
