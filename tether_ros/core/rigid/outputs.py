"""Derived outputs of physics.md section 8, as one flat record a ROS conversion layer can copy.

Every field of ``TetherState.msg`` except ``header`` and ``step`` appears in :class:`TetherOutputs`
under the same name (vectors as ``(x, y, 0)``); the extra fields at the end are the orbit elements of
the centre of mass and the facility (``OrbitElements.msg``) and the papers' root-load formula.
"""

from __future__ import annotations

from tether_ros.core.physics.model import Configuration
from tether_ros.core.records.controls import Controls
from tether_ros.core.records.outputs import TetherOutputs, shared_fields
from tether_ros.core.rigid.dynamics import (
    accelerations,
    angular_momentum,
    kinetic_energy,
    motor_rate,
    potential_energy,
    spin_inertia,
)
from tether_ros.core.rigid.kinematics import (
    com_offset,
    com_position_and_velocity,
    end_position_and_velocity,
    facility_position,
    facility_velocity,
)
from tether_ros.core.rigid.loads import root_load
from tether_ros.core.rigid.state import MotionState


def derived_outputs(config: Configuration, state: MotionState, controls: Controls) -> TetherOutputs:
    """Every derived output at ``state``; ``controls`` are those held over the step ending there."""
    mu = config.model.earth.mu
    facility_r, facility_v = facility_position(state), facility_velocity(state)
    com_r, com_v = com_position_and_velocity(config, state)
    ends = {end: end_position_and_velocity(config, state, end) for end in (1, 2)}
    accel = accelerations(config, controls, state)
    loads = {end: root_load(config, state, controls, end, accel) for end in (1, 2)}
    kinetic, potential = kinetic_energy(config, state), potential_energy(config, state)
    shared = shared_fields(config, state, controls, mu, (facility_r, facility_v), (com_r, com_v), ends, loads,
                           kinetic, potential)  # fmt: skip
    return TetherOutputs(
        **shared,
        r=state.r,
        theta=state.theta,
        psi=state.psi,
        z=state.z,
        beta=state.beta,
        r_dot=state.r_dot,
        theta_dot=state.theta_dot,
        psi_dot=state.psi_dot,
        z_dot=state.z_dot,
        beta_dot=state.beta_dot,
        spin_rate=state.spin_rate,
        com_offset=com_offset(config, state.z),
        angular_momentum=angular_momentum(config, state),
        axial_force=controls.axial_force if config.model.axial_drive else 0.0,
        motor_rate=motor_rate(config, state),
        spin_inertia=spin_inertia(config, state),
        elastic_energy=0.0,
        dissipated_energy=0.0,
        max_tension=max(loads[1].load, loads[2].load),
        end1_stretched_length=config.end_coordinate(1) - state.z,
        end2_stretched_length=state.z - config.end_coordinate(2),
    )
