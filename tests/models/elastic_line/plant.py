"""A toy third tether model: the facility and the two end bodies as point masses on a massless elastic line.

Each sub-span is a massless spring of rest length ``l`` (the tether's half-length) and stiffness ``E A / l``
that pulls and never pushes (a slack line carries nothing). The bodies feel Earth's point-mass gravity each
at its own radius (the gravity gradient follows). No motor, no axial drive, no outrigger, no damping: the
line is the whole model, and its bodies the whole system, so energy, both momenta and the events' impulses
are exact. A capture is perfectly plastic at the end body; a release leaves the end with what remains of its
body (an end cannot be left massless: its spring would have nothing to pull).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, fields, replace
from typing import Any, ClassVar

import numpy as np

from tether_ros.core.enumerations import EventKindName
from tether_ros.core.errors import ControlLimitError, EventRefusedError
from tether_ros.core.physics.event_specs import (
    Capture,
    EventKind,
    PayloadEvent,
    Release,
    carrying,
    check_distinct_ends,
    handler_of,
    kinds_of,
    lighter,
)
from tether_ros.core.physics.model import Configuration
from tether_ros.core.physics.orbits import elements_from_state
from tether_ros.core.physics.released import ReleasedBody
from tether_ros.core.physics.velocities import payload_velocity_at
from tether_ros.core.records.arrays import FloatArray, vector3
from tether_ros.core.records.controls import Controls
from tether_ros.core.records.loads import RootLoad
from tether_ros.core.records.outputs import TetherOutputs
from tether_ros.core.records.reports import EventSide, report_event
from tether_ros.core.records.start import StartingMotion
from tether_ros.core.run.feedback import ControlInputs
from tether_ros.core.run.plant import Capability, EndStop, Outcome, RightHandSide, Vectors

YOUNGS_MODULUS_PA = 2.0e9
"""A soft line: on the tests' 10 km tether with 130 kg ends the spring (0.1 N/m) rings at about 0.03 rad/s."""
BODIES = ("f", "1", "2")
"""The facility, end 1's body, end 2's body: the rows of the state's positions and velocities."""
END_ROWS = {1: 1, 2: 2}


TWO_PI = 2.0 * math.pi


@dataclass(frozen=True, eq=False)
class LineState:
    """Positions and velocities of the three bodies (rows: :data:`BODIES`), frame "eci", and the angles that
    count the turns."""

    time: float
    positions: FloatArray
    velocities: FloatArray
    angles: FloatArray
    """rad: the facility's polar angle and end 1's offset's angle, integrated (atan2 alone wraps at pi, and an
    alignment trigger watching psi would miss its root there)."""


def on_branch(angle: float, reference: float) -> float:
    """``angle`` plus the whole turns that bring it within half a turn of ``reference``."""
    return angle + TWO_PI * round((reference - angle) / TWO_PI)


@dataclass(frozen=True)
class LineLayout:
    coordinates: tuple[str, ...] = tuple(f"{axis}_{body}" for body in BODIES for axis in ("x", "y"))
    rates: tuple[str, ...] = tuple(f"v{axis}_{body}" for body in BODIES for axis in ("x", "y"))
    unmonitored: tuple[str, ...] = ()
    integrals: tuple[str, ...] = ("theta", "phi")

    @property
    def names(self) -> tuple[str, ...]:
        return self.coordinates + self.rates + self.integrals

    @property
    def size(self) -> int:
        return len(self.names)

    def index(self, name: str) -> int:
        return self.names.index(name)

    def pack(self, state: LineState) -> FloatArray:
        return np.concatenate([state.positions.ravel(), state.velocities.ravel(), state.angles])

    def unpack(self, time: float, vector: FloatArray, held: LineState) -> LineState:
        return LineState(time, vector[:6].reshape(3, 2).copy(), vector[6:12].reshape(3, 2).copy(), vector[12:].copy())


def _cross(first: FloatArray, second: FloatArray) -> float:
    return float(first[0] * second[1] - first[1] * second[0])


@dataclass(frozen=True)
class ElasticLinePlant:
    """The model bound to ``configuration``'s bodies (the tether's mass left out: the line is massless)."""

    capabilities: ClassVar[frozenset[Capability]] = frozenset(
        {Capability.ELASTIC, Capability.MOMENTA, Capability.TWO_ENDS}
    )

    configuration: Configuration
    youngs_modulus: float = YOUNGS_MODULUS_PA
    """Pa."""
    layout: LineLayout = LineLayout()
    end_stops: tuple[EndStop, ...] = ()
    masses: FloatArray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        config = self.configuration
        masses = np.array([config.model.facility.mass, config.end1.mass, config.end2.mass])
        if not np.all(masses > 0.0):
            raise EventRefusedError("mass", f"every body of an elastic line needs mass, got {masses.tolist()} kg")
        object.__setattr__(self, "masses", masses)

    @property
    def rest_length(self) -> float:
        return self.configuration.half_length

    @property
    def area(self) -> float:
        return float(self.configuration.model.tether.area(np.array([0.0]))[0])

    @property
    def stiffness(self) -> float:
        """N/m, of each sub-span."""
        return self.youngs_modulus * self.area / self.rest_length

    @property
    def mu(self) -> float:
        return self.configuration.model.earth.mu

    def _spans(self, positions: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Each end's offset from the facility, its length and its tension (rows: end 1, end 2)."""
        offsets = positions[1:] - positions[0]
        lengths = np.hypot(offsets[:, 0], offsets[:, 1])
        tensions = self.stiffness * np.maximum(lengths - self.rest_length, 0.0)
        return offsets, lengths, tensions

    def _accelerations(self, positions: FloatArray) -> FloatArray:
        radii = np.hypot(positions[:, 0], positions[:, 1])
        gravity = -self.mu * positions / radii[:, None] ** 3
        offsets, lengths, tensions = self._spans(positions)
        pulls = tensions[:, None] * offsets / lengths[:, None]  # on the facility, towards each end
        forces = np.vstack([pulls.sum(axis=0), -pulls])
        accelerations: FloatArray = gravity + forces / self.masses[:, None]
        return accelerations

    def equations(self, controls: Controls, state: LineState) -> RightHandSide:
        def derivative(_t: float, y: FloatArray) -> FloatArray:
            positions, velocities = y[:6].reshape(3, 2), y[6:12].reshape(3, 2)
            offset, rate = positions[1] - positions[0], velocities[1] - velocities[0]
            turning = [
                _cross(positions[0], velocities[0]) / float(positions[0] @ positions[0]),
                _cross(offset, rate) / float(offset @ offset),
            ]
            return np.concatenate([y[6:12], self._accelerations(positions).ravel(), turning])

        return derivative

    def check_controls(self, state: LineState, controls: Controls) -> None:
        if controls.motor_torque != 0.0:
            raise ControlLimitError("controls.motor_torque", controls.motor_torque, "the elastic line has no motor")
        if controls.axial_force != 0.0:
            raise ControlLimitError("controls.axial_force", controls.axial_force, "the elastic line has no drive")

    def end_stop_now(self, state: LineState, controls: Controls) -> EndStop | None:
        return None

    def describe_end_stop(self, state: LineState, stop: EndStop, controls: Controls, mode: str) -> str:
        return "the elastic line has no end stops"

    def kinetic_energy(self, state: LineState) -> float:
        return 0.5 * float(self.masses @ np.sum(state.velocities**2, axis=1))

    def potential_energy(self, state: LineState) -> float:
        radii = np.hypot(state.positions[:, 0], state.positions[:, 1])
        return -self.mu * float(self.masses @ (1.0 / radii)) + self.elastic_energy(state)

    def elastic_energy(self, state: LineState) -> float:
        _, _, tensions = self._spans(state.positions)
        return 0.5 * float(tensions @ tensions) / self.stiffness

    def angular_momentum(self, state: LineState) -> float:
        moments = state.positions[:, 0] * state.velocities[:, 1] - state.positions[:, 1] * state.velocities[:, 0]
        return float(self.masses @ moments)

    def facility(self, state: LineState) -> Vectors:
        return state.positions[0].copy(), state.velocities[0].copy()

    def end(self, state: LineState, end: int) -> Vectors:
        row = END_ROWS[end]
        return state.positions[row].copy(), state.velocities[row].copy()

    def com(self, state: LineState) -> Vectors:
        total = float(self.masses.sum())
        return self.masses @ state.positions / total, self.masses @ state.velocities / total

    def _polar_angles(self, state: LineState) -> tuple[float, float]:
        """rad, the facility's polar angle and end 1's offset's angle, on the branches the state counts."""
        facility, offset = state.positions[0], state.positions[1] - state.positions[0]
        theta = on_branch(math.atan2(float(facility[1]), float(facility[0])), float(state.angles[0]))
        return theta, on_branch(math.atan2(float(offset[1]), float(offset[0])), float(state.angles[1]))

    def tether_angle(self, state: LineState) -> float:
        """rad, end 1's offset from the facility's local vertical (continuous: it counts the turns)."""
        theta, phi = self._polar_angles(state)
        return phi - theta

    def _spin_rate(self, state: LineState) -> float:
        """rad/s, the inertial rate of end 1's offset from the facility."""
        offset, rate = state.positions[1] - state.positions[0], state.velocities[1] - state.velocities[0]
        return _cross(offset, rate) / float(offset @ offset)

    @property
    def event_kinds(self) -> tuple[EventKindName, ...]:
        return kinds_of(LINE_EVENTS)

    def apply(self, state: LineState, events: Sequence[PayloadEvent], event_id: str = "") -> Outcome[LineState]:
        impulse = handler_of(LINE_EVENTS, events, event_id, "elastic_line")
        check_distinct_ends([event.end for event in events])
        return impulse(self, state, events, event_id)

    def _side(self, state: LineState) -> EventSide:
        return EventSide(self.configuration, self._spin_rate(state), self.com(state))

    def _outcome(
        self,
        event: tuple[str, EventKind, list[int]],
        state: LineState,
        after: tuple[ElasticLinePlant, LineState],
        dissipated: float,
        bodies: tuple[ReleasedBody, ...] = (),
    ) -> Outcome[LineState]:
        """The outcome of ``event`` (its id, kind and ends) from ``state`` to ``after``, with its report."""
        event_id, kind, ends = event
        plant, moved = after
        sides = (self._side(state), plant._side(moved))
        ids = [body.id for body in bodies]
        report = report_event(event_id, kind, ends, state.time, sides, self.facility(state), dissipated, ids)
        return Outcome(plant, moved, report, bodies)

    def capture(self, state: LineState, captures: Sequence[Capture], event_id: str) -> Outcome[LineState]:
        """Perfectly plastic at each end body: its velocity becomes the mass-weighted mean of both."""
        bodies = {1: self.configuration.end1, 2: self.configuration.end2}
        velocities = state.velocities.copy()
        sense = math.copysign(1.0, _cross(state.positions[0], state.velocities[0]))
        dissipated = 0.0
        for capture in captures:
            row, body = END_ROWS[capture.end], bodies[capture.end]
            end_r, end_v = state.positions[row], state.velocities[row]
            payload = payload_velocity_at(capture.velocity, end_r, end_v, state.velocities[0], sense, self.mu)
            bodies[capture.end] = carrying(body, capture)
            velocities[row] = (body.mass * end_v + capture.mass * payload) / (body.mass + capture.mass)
            relative = end_v - payload  # the relative motion's kinetic energy: a sum of squares
            dissipated += 0.5 * body.mass * capture.mass / (body.mass + capture.mass) * float(relative @ relative)
        after = replace(self, configuration=Configuration(self.configuration.model, bodies[1], bodies[2]))
        moved = replace(state, velocities=velocities)
        ends = [capture.end for capture in captures]
        return self._outcome((event_id, EventKind.CAPTURE, ends), state, (after, moved), dissipated)

    def release(self, state: LineState, releases: Sequence[Release], event_id: str) -> Outcome[LineState]:
        """Each body leaves with its end's velocity plus its push; the end keeps the momentum's balance."""
        bodies = {1: self.configuration.end1, 2: self.configuration.end2}
        velocities = state.velocities.copy()
        departed = []
        for item in releases:
            row, body = END_ROWS[item.end], bodies[item.end]
            removed = item.removed_mass(body)
            remaining = lighter(body, removed)
            if remaining.mass <= 0.0:
                raise EventRefusedError("mass", f"an elastic line's end {item.end} cannot be left without mass")
            push = np.array(item.separation_velocity, dtype=np.float64)
            end_r, end_v = state.positions[row].copy(), state.velocities[row].copy()
            velocities[row] = end_v - removed * push / remaining.mass
            body_id = f"{event_id or 'body'}.end{item.end}"
            departed.append(ReleasedBody(body_id, item.end, removed, state.time, end_r, end_v + push, self.mu))
            bodies[item.end] = remaining
        after = replace(self, configuration=Configuration(self.configuration.model, bodies[1], bodies[2]))
        moved = replace(state, velocities=velocities) if np.any(velocities != state.velocities) else state
        event = (event_id, releases[0].kind, [item.end for item in releases])
        return self._outcome(event, state, (after, moved), 0.0, tuple(departed))

    def root_load(self, state: LineState, controls: Controls, end: int) -> RootLoad:
        _, lengths, tensions = self._spans(state.positions)
        tension = float(tensions[end - 1])
        papers = self.masses[end] * float(lengths[end - 1]) * self._spin_rate(state) ** 2
        return RootLoad(load=tension, stress=tension / self.area, papers_load=float(papers))

    def outputs(self, state: LineState, controls: Controls) -> TetherOutputs:
        facility_r, facility_v = self.facility(state)
        com_r, com_v = self.com(state)
        offsets, lengths, tensions = self._spans(state.positions)
        radius = float(np.hypot(*facility_r))
        theta = self._polar_angles(state)[0]
        r_dot, theta_dot = float(facility_r @ facility_v) / radius, _cross(facility_r, facility_v) / radius**2
        spin = self._spin_rate(state)
        loads = {end: self.root_load(state, controls, end) for end in (1, 2)}
        kinetic, potential = self.kinetic_energy(state), self.potential_energy(state)
        along = offsets[0] / lengths[0]
        values: dict[str, Any] = {item.name: 0.0 for item in fields(TetherOutputs)}
        values.update(
            time=state.time,
            r=radius,
            theta=theta,
            psi=self.tether_angle(state),
            r_dot=r_dot,
            theta_dot=theta_dot,
            psi_dot=spin - theta_dot,
            spin_rate=spin,
            com_offset=float((com_r - facility_r) @ along),
            end1_mass=self.configuration.end1.mass,
            end2_mass=self.configuration.end2.mass,
            kinetic_energy=kinetic,
            potential_energy=potential,
            total_energy=kinetic + potential,
            angular_momentum=self.angular_momentum(state),
            motor_rate=spin,
            spin_inertia=float(self.masses[1:] @ lengths**2),
            elastic_energy=self.elastic_energy(state),
            max_tension=float(tensions.max()),
            com_orbit=elements_from_state(self.mu, com_r, com_v, "com"),
            facility_orbit=elements_from_state(self.mu, facility_r, facility_v, "facility"),
        )
        for end in (1, 2):
            end_r, end_v = self.end(state, end)
            values.update(
                {
                    f"end{end}_relative_speed": float(np.hypot(*(end_v - facility_v))),
                    f"end{end}_root_load": loads[end].load,
                    f"end{end}_root_stress": loads[end].stress,
                    f"end{end}_papers_root_load": loads[end].papers_load,
                    f"end{end}_stretched_length": float(lengths[end - 1]),
                    f"end{end}_position": vector3(end_r),
                    f"end{end}_velocity": vector3(end_v),
                }
            )
        for name, (position, velocity) in (("facility", (facility_r, facility_v)), ("com", (com_r, com_v))):
            values[f"{name}_position"], values[f"{name}_velocity"] = vector3(position), vector3(velocity)
        return TetherOutputs(**values)

    def control_inputs(self, state: LineState) -> ControlInputs:
        """What the controller measures, from the state message's fields (as the node measures them)."""
        outputs = self.outputs(state, Controls())
        return measure(self.configuration, {item.name: getattr(outputs, item.name) for item in fields(outputs)})

    def start_from(self, rigid: StartingMotion) -> LineState:
        """The line straight along the start's tether, each sub-span stretched to carry its end's spin."""
        spin = rigid.theta_dot + rigid.psi_dot
        outward = np.array([math.cos(rigid.theta), math.sin(rigid.theta)])
        facility_v = rigid.r_dot * outward + rigid.r * rigid.theta_dot * np.array([-outward[1], outward[0]])
        phi = rigid.theta + rigid.psi
        along, across = np.array([math.cos(phi), math.sin(phi)]), np.array([-math.sin(phi), math.cos(phi)])
        positions, velocities = [rigid.r * outward], [facility_v]
        for sign, mass in ((1.0, self.masses[1]), (-1.0, self.masses[2])):
            length = self.rest_length * self.stiffness / (self.stiffness - mass * spin**2)
            positions.append(positions[0] + sign * length * along)
            velocities.append(facility_v + sign * length * spin * across)
        return LineState(rigid.time, np.array(positions), np.array(velocities), np.array([rigid.theta, phi]))


def measure(configuration: Configuration, fields: Mapping[str, Any]) -> ControlInputs:
    """What the controller measures of the line, from ``TetherState`` fields (vectors as (x, y, z))."""
    masses = (configuration.end1.mass, configuration.end2.mass)
    lengths = (float(fields["end1_stretched_length"]), float(fields["end2_stretched_length"]))
    return ControlInputs(
        spin_rate=float(fields["spin_rate"]),
        motor_rate=float(fields["motor_rate"]),
        spin_inertia=float(fields["spin_inertia"]),
        z=0.0,
        z_dot=0.0,
        facility_mass=configuration.model.facility.mass,
        carried_mass=masses[0] + masses[1],
        carried_first_moment=masses[0] * lengths[0] - masses[1] * lengths[1],
        tip_radius=lengths[0],
    )


LINE_EVENTS: dict[type, Callable[[ElasticLinePlant, LineState, Sequence[Any], str], Outcome[LineState]]] = {
    Capture: ElasticLinePlant.capture,
    Release: ElasticLinePlant.release,
}
"""The line's table of typed events (a loss is a :class:`Release` of kind LOSS)."""
