"""The rigid planar model (docs/model.md, physics.md) as a :class:`~tether_ros.core.run.plant.Plant`.

The physics stays where it is: the state and its layout (``state.py``), the equations of motion and the
invariants (``dynamics.py``), the kinematics (``kinematics.py``), the root loads (``loads.py``), the
derived outputs (``outputs.py``), the impulses (``events.py``) and the initial states (``initial.py``).
This module binds them to one configuration behind the plant interface, with the two rules that are
the rigid model's own: the actuator limits and the axial end stops.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar

from tether_ros.core.enumerations import EventKindName
from tether_ros.core.physics.event_specs import PayloadEvent, handler_of, kinds_of
from tether_ros.core.physics.model import Configuration
from tether_ros.core.records.controls import Controls
from tether_ros.core.records.loads import RootLoad
from tether_ros.core.records.outputs import TetherOutputs
from tether_ros.core.rigid.dynamics import (
    EquationsOfMotion,
    accelerations,
    angular_momentum,
    kinetic_energy,
    motor_rate,
    potential_energy,
    spin_inertia,
)
from tether_ros.core.rigid.end_stop_advice import end_stop_advice
from tether_ros.core.rigid.events import RIGID_EVENTS
from tether_ros.core.rigid.kinematics import (
    com_position_and_velocity,
    end_position_and_velocity,
    facility_position,
    facility_velocity,
)
from tether_ros.core.rigid.loads import root_load
from tether_ros.core.rigid.outputs import derived_outputs
from tether_ros.core.rigid.state import COORDINATES, RATES, MotionState, StateLayout
from tether_ros.core.run.feedback import ControlInputs
from tether_ros.core.run.plant import Capability, EndStop, Outcome, RightHandSide, Vectors, check_actuator_limits

STATE_FIELDS = COORDINATES + RATES
"""The :class:`MotionState` fields a ``TetherState`` message carries under the same names."""

AXIAL_COMPONENT = "z"
"""The coordinate the axial end stops bound."""


@dataclass(frozen=True)
class RigidPlant:
    """The rigid model with ``configuration``'s bodies and end masses."""

    capabilities: ClassVar[frozenset[Capability]] = frozenset(
        {
            Capability.MOTOR,
            Capability.AXIAL_DRIVE,
            Capability.OUTRIGGER,
            Capability.MOMENTA,
            Capability.TWO_ENDS,
        }
    )
    """Rigid: no elastic energy, no dissipation."""

    configuration: Configuration

    @property
    def layout(self) -> StateLayout:
        return StateLayout.of(self.configuration)

    def equations(self, controls: Controls, state: MotionState) -> RightHandSide:
        return EquationsOfMotion(self.configuration, controls, state.z)

    def check_controls(self, state: MotionState, controls: Controls) -> None:
        """Refuse commands beyond the actuator limits (torque, power at the present rotor rate, force)."""
        check_actuator_limits(self.configuration.model.limits, controls, motor_rate(self.configuration, state))

    @property
    def end_stops(self) -> tuple[EndStop, ...]:
        """``z = +z_max`` and ``z = -z_max`` with the axial drive and a ``z_max``, else none."""
        model = self.configuration.model
        z_max = model.limits.z_max
        if not model.axial_drive or z_max is None:
            return ()
        return (EndStop(AXIAL_COMPONENT, z_max, 1), EndStop(AXIAL_COMPONENT, z_max, -1))

    def end_stop_now(self, state: MotionState, controls: Controls) -> EndStop | None:
        """The stop the facility is at (or beyond) and would move further out of."""
        stops = self.end_stops
        if not stops or abs(state.z) < stops[0].bound:
            return None
        side = 1 if state.z > 0.0 else -1
        stop = next(stop for stop in stops if stop.side == side)
        outward_rate = side * state.z_dot
        if outward_rate > 0.0:
            return stop
        if outward_rate == 0.0 and side * self._axial_acceleration(state, controls) > 0.0:
            return stop
        return None

    def _axial_acceleration(self, state: MotionState, controls: Controls) -> float:
        return accelerations(self.configuration, controls, state)[COORDINATES.index(AXIAL_COMPONENT)]

    def describe_end_stop(self, state: MotionState, stop: EndStop, controls: Controls, mode: str) -> str:
        side = "end-1" if stop.side > 0 else "end-2"
        advice = end_stop_advice(self.configuration, self.control_inputs(state), controls, mode, stop.side)
        return (
            f"on the {side} side, z = {state.z:+,.3f} m against z_max = {stop.bound:,.3f} m; the simulator does "
            f"not integrate past an end stop. {advice}"
        )

    def kinetic_energy(self, state: MotionState) -> float:
        return kinetic_energy(self.configuration, state)

    def potential_energy(self, state: MotionState) -> float:
        return potential_energy(self.configuration, state)

    def angular_momentum(self, state: MotionState) -> float:
        return angular_momentum(self.configuration, state)

    def facility(self, state: MotionState) -> Vectors:
        return facility_position(state), facility_velocity(state)

    def end(self, state: MotionState, end: int) -> Vectors:
        return end_position_and_velocity(self.configuration, state, end)

    def com(self, state: MotionState) -> Vectors:
        return com_position_and_velocity(self.configuration, state)

    def tether_angle(self, state: MotionState) -> float:
        return state.psi

    @property
    def event_kinds(self) -> tuple[EventKindName, ...]:
        return kinds_of(RIGID_EVENTS)

    def apply(self, state: MotionState, events: Sequence[PayloadEvent], event_id: str = "") -> Outcome[MotionState]:
        impulse = handler_of(RIGID_EVENTS, events, event_id, "rigid")
        outcome = impulse(self.configuration, state, events, event_id)
        return Outcome(RigidPlant(outcome.configuration), outcome.state, outcome.report, outcome.released)

    def root_load(self, state: MotionState, controls: Controls, end: int) -> RootLoad:
        return root_load(self.configuration, state, controls, end)

    def outputs(self, state: MotionState, controls: Controls) -> TetherOutputs:
        return derived_outputs(self.configuration, state, controls)

    def control_inputs(self, state: MotionState) -> ControlInputs:
        """What the controller measures, from the configuration it knows and the state it is sent."""
        configuration = self.configuration
        mass = configuration.mass
        facility_mass = configuration.total_mass - mass.carried_mass
        return ControlInputs(
            spin_rate=state.spin_rate,
            motor_rate=motor_rate(configuration, state),
            spin_inertia=spin_inertia(configuration, state),
            z=state.z,
            z_dot=state.z_dot,
            facility_mass=facility_mass,
            carried_mass=mass.carried_mass,
            carried_first_moment=mass.first_moment,
            tip_radius=configuration.end_coordinate(1) - state.z,
        )
