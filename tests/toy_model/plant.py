"""A toy tether model: a point-mass pendulum on a rigid massless arm, on a Kepler orbit.

It has its own state, a smaller layout and no end stops; nothing outside it knows its coordinates. The plant
seam's test runs it by hand (``Run(replace(setup, plant=..., plant_state=...))``); its registry entry
(``spec.py``) runs it from a scenario.

Its facility is far heavier than the bob and follows a Kepler orbit of its own, so the toy is no closed system:
it declares no capability (its momenta are not conserved), and its only event is a release.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, fields
from typing import Any, ClassVar

import numpy as np

from tether_ros.core.constants import MU_EARTH_M3PS2
from tether_ros.core.enumerations import EventKindName
from tether_ros.core.errors import ControlLimitError, EventRefusedError
from tether_ros.core.physics.event_specs import PayloadEvent, Release, check_distinct_ends, handler_of
from tether_ros.core.physics.orbits import elements_from_state
from tether_ros.core.physics.released import ReleasedBody
from tether_ros.core.records.arrays import FloatArray
from tether_ros.core.records.controls import Controls
from tether_ros.core.records.loads import RootLoad
from tether_ros.core.records.outputs import TetherOutputs
from tether_ros.core.records.reports import EventReport
from tether_ros.core.run.feedback import ControlInputs
from tether_ros.core.run.plant import Capability, EndStop, Outcome, RightHandSide, Vectors

ARM_M = 1000.0
"""m, the pendulum's length."""
ARM_AREA_M2 = 1.0e-5
"""m^2, the arm's cross-section (for its stress)."""
RELEASE_ANGLES: list[float] = []
"""psi at each release the toy applied."""


@dataclass(frozen=True, kw_only=True)
class PendulumState:
    time: float = 0.0
    r: float
    theta: float
    psi: float
    r_dot: float
    theta_dot: float
    psi_dot: float


@dataclass(frozen=True)
class PendulumLayout:
    coordinates: tuple[str, ...] = ("r", "theta", "psi")
    rates: tuple[str, ...] = ("r_dot", "theta_dot", "psi_dot")

    @property
    def names(self) -> tuple[str, ...]:
        return self.coordinates + self.rates

    @property
    def size(self) -> int:
        return len(self.names)

    @property
    def unmonitored(self) -> tuple[str, ...]:
        return ()

    def index(self, name: str) -> int:
        return self.names.index(name)

    def pack(self, state: PendulumState) -> FloatArray:
        return np.array([getattr(state, name) for name in self.names])

    def unpack(self, time: float, vector: FloatArray, held: PendulumState) -> PendulumState:
        return PendulumState(time=time, **dict(zip(self.names, vector.tolist(), strict=True)))


@dataclass(frozen=True)
class PendulumPlant:
    """A facility on a Kepler orbit (far heavier than the bob) with a bob of ``mass`` on a rigid massless arm."""

    capabilities: ClassVar[frozenset[Capability]] = frozenset()

    mass: float
    layout: PendulumLayout = PendulumLayout()
    end_stops: tuple[EndStop, ...] = ()

    def equations(self, controls: Controls, state: PendulumState) -> RightHandSide:
        def derivative(_t: float, y: FloatArray) -> FloatArray:
            r, _, psi, r_dot, theta_dot, psi_dot = y.tolist()
            theta_accel = -2.0 * r_dot * theta_dot / r
            gradient = 1.5 * MU_EARTH_M3PS2 / r**3 * math.sin(2.0 * psi)
            return np.array(
                [r_dot, theta_dot, psi_dot, r * theta_dot**2 - MU_EARTH_M3PS2 / r**2, theta_accel,
                 -gradient - theta_accel],
            )  # fmt: skip

        return derivative

    def check_controls(self, state: PendulumState, controls: Controls) -> None:
        """The pendulum has no actuators: any command is refused naming it (an assertion was a traceback)."""
        for name in ("motor_torque", "axial_force"):
            value = getattr(controls, name)
            if value != 0.0:
                raise ControlLimitError(f"controls.{name}", value, "the pendulum has no actuators")

    def end_stop_now(self, state: PendulumState, controls: Controls) -> EndStop | None:
        return None

    def describe_end_stop(self, state: PendulumState, stop: EndStop, controls: Controls, mode: str) -> str:
        raise AssertionError("the pendulum has no end stops")

    def kinetic_energy(self, state: PendulumState) -> float:
        """J, in the frame turning with the facility's orbit: with the potential, the Jacobi integral (an invariant
        on a circular orbit; the bob's inertial energy is not one, its facility being a body apart)."""
        return 0.5 * self.mass * ARM_M**2 * state.psi_dot**2

    def potential_energy(self, state: PendulumState) -> float:
        return -1.5 * self.mass * MU_EARTH_M3PS2 / state.r**3 * ARM_M**2 * math.cos(state.psi) ** 2

    def angular_momentum(self, state: PendulumState) -> float:
        return self.mass * ARM_M**2 * (state.theta_dot + state.psi_dot)

    def facility(self, state: PendulumState) -> Vectors:
        radial = np.array([math.cos(state.theta), math.sin(state.theta)])
        transverse = np.array([-radial[1], radial[0]])
        return state.r * radial, state.r_dot * radial + state.r * state.theta_dot * transverse

    def end(self, state: PendulumState, end: int) -> Vectors:
        position, velocity = self.facility(state)
        if end == 2:
            return position, velocity
        phi = state.theta + state.psi
        along, across = np.array([math.cos(phi), math.sin(phi)]), np.array([-math.sin(phi), math.cos(phi)])
        return position + ARM_M * along, velocity + ARM_M * (state.theta_dot + state.psi_dot) * across

    def com(self, state: PendulumState) -> Vectors:
        return self.facility(state)

    def tether_angle(self, state: PendulumState) -> float:
        return state.psi

    event_kinds: tuple[EventKindName, ...] = ("loss", "release")
    """The toy releases its bob; it cannot capture (``apply`` refuses, as every plant does)."""

    def apply(self, state: PendulumState, events: Sequence[PayloadEvent], event_id: str = "") -> Outcome[Any]:
        handler_of({Release: True}, events, event_id, "pendulum")
        check_distinct_ends([event.end for event in events])
        (release,) = events
        assert isinstance(release, Release)
        if release.end != 1 or (release.mass or 0.0) > self.mass:
            raise EventRefusedError("mass", f"the pendulum holds its {self.mass} kg bob at end 1 alone")
        RELEASE_ANGLES.append(state.psi)
        after = PendulumPlant(0.0)
        position, velocity = self.end(state, release.end)
        body = ReleasedBody(f"{event_id}.end1", 1, self.mass, state.time, position, velocity, MU_EARTH_M3PS2)
        com = self.com(state)
        orbit = elements_from_state(MU_EARTH_M3PS2, com[0], com[1], "com")
        spin = state.theta_dot + state.psi_dot
        report = EventReport(
            event_id, release.kind, release.end, state.time, -self.mass, self.mass, 0.0, 0.0, 0.0, spin, spin,
            (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), 0.0, 0.0, 0.0, orbit, orbit, body.id,
        )  # fmt: skip
        return Outcome(after, state, report, (body,))

    def root_load(self, state: PendulumState, controls: Controls, end: int) -> RootLoad:
        """The arm's tension: the bob's centripetal pull and the gravity gradient along the arm (both ends)."""
        spin = state.theta_dot + state.psi_dot
        tension = self.mass * ARM_M * (spin**2 + 3.0 * MU_EARTH_M3PS2 / state.r**3 * math.cos(state.psi) ** 2)
        return RootLoad(tension, tension / ARM_AREA_M2, self.mass * ARM_M * state.psi_dot**2)

    def outputs(self, state: PendulumState, controls: Controls) -> TetherOutputs:
        values: dict[str, Any] = {item.name: 0.0 for item in fields(TetherOutputs)}
        facility, com = self.facility(state), self.com(state)
        values.update(
            time=state.time, r=state.r, theta=state.theta, psi=state.psi, r_dot=state.r_dot,
            theta_dot=state.theta_dot, psi_dot=state.psi_dot, spin_rate=state.theta_dot + state.psi_dot,
            end1_mass=self.mass, kinetic_energy=self.kinetic_energy(state),
            potential_energy=self.potential_energy(state), angular_momentum=self.angular_momentum(state),
        )  # fmt: skip
        values["total_energy"] = values["kinetic_energy"] + values["potential_energy"]
        load = self.root_load(state, controls, 1)
        values.update(
            end1_relative_speed=ARM_M * abs(state.theta_dot + state.psi_dot),
            end1_root_load=load.load,
            end1_root_stress=load.stress,
            end1_papers_root_load=load.papers_load,
            max_tension=load.load,
            end1_stretched_length=ARM_M,
            motor_rate=state.psi_dot,
            spin_inertia=self.mass * ARM_M**2,
        )
        for name, (position, velocity) in (("facility", facility), ("com", com), ("end1", self.end(state, 1)),
                                           ("end2", self.end(state, 2))):  # fmt: skip
            values[f"{name}_position"] = (float(position[0]), float(position[1]), 0.0)
            values[f"{name}_velocity"] = (float(velocity[0]), float(velocity[1]), 0.0)
        values["com_orbit"] = elements_from_state(MU_EARTH_M3PS2, com[0], com[1], "com")
        values["facility_orbit"] = elements_from_state(MU_EARTH_M3PS2, facility[0], facility[1], "facility")
        return TetherOutputs(**values)

    def control_inputs(self, state: PendulumState) -> ControlInputs:
        return ControlInputs(state.theta_dot + state.psi_dot, state.psi_dot, self.mass * ARM_M**2, 0.0, 0.0,
                             1.0, self.mass, self.mass * ARM_M, ARM_M)  # fmt: skip

    def state_from_com_orbit(
        self,
        perigee_radius: float,
        eccentricity: float,
        argument_of_perigee: float = 0.0,
        true_anomaly: float = 0.0,
        psi: float = 0.0,
        *,
        spin_rate: float | None = None,
        psi_dot: float | None = None,
        time: float = 0.0,
    ) -> PendulumState:
        assert eccentricity == 0.0
        assert spin_rate is None
        assert psi_dot is not None
        rate = math.sqrt(MU_EARTH_M3PS2 / perigee_radius**3)
        return PendulumState(time=time, r=perigee_radius, theta=argument_of_perigee + true_anomaly, psi=psi,
                             r_dot=0.0, theta_dot=rate, psi_dot=psi_dot)  # fmt: skip
