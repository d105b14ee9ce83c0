"""The seam between a tether model and everything else: what a plant provides to the core.

The integrator (:mod:`tether_ros.core.run.integrator`), the run loop (:mod:`tether_ros.core.run.loop`), the event
schedule, the triggers, the outputs and the controller's measurements call a plant only through
:class:`Plant`; none of them knows which coordinates a model has or where they sit in the integrator's
vector. The rigid model of ``docs/model.md`` is one implementation (:class:`tether_ros.core.rigid.plant.RigidPlant`);
a lumped-mass model (``docs/flexible.md``) is another, with a larger state and no end stops.

A plant is bound to one configuration (the bodies and the masses at the ends); an event gives a new plant.
Implementing one, as scipy's ``OdeSolver`` asks of a solver:

1. ``layout``: a :class:`StateLayout` naming every component of the integrator vector
   (``layout.index("z")``), packing a state into it and unpacking one from it, and the integrals its error
   control may leave out (``unmonitored``). Nothing else indexes the vector.
2. ``equations(controls, state)``: the right-hand side ``y' = f(t, y)`` in that layout with ``controls``
   held (a zero-order hold over a control step); ``state`` supplies what the layout does not integrate.
   ``check_controls`` refuses commands beyond the actuator limits before a step
   (:func:`check_actuator_limits` with the plant's motor rate).
3. ``end_stops`` and ``end_stop_now``: bounds on components of the vector that the integrator locates and
   never crosses (empty when the model has none); ``describe_end_stop`` tells a user about a contact.
4. Invariants: ``kinetic_energy``, ``potential_energy`` and ``angular_momentum`` about Earth's centre.
5. Kinematics in the frame "eci": ``facility``, ``end`` and ``com`` give (position, velocity) pairs, and
   ``tether_angle`` the angle of the tether (end 1's side) from the local vertical, which the alignment
   triggers watch.
6. Impulses: ``apply`` applies a group of payload events of one kind at an instant and returns an
   :class:`Outcome` (the plant after, the state after, the report, the departing bodies); ``event_kinds``
   names the kinds it can apply, from its table of typed events (``RIGID_EVENTS``), and it refuses any other
   (:func:`~tether_ros.core.physics.event_specs.handler_of`, naming the event and the model); a scenario
   asking for one is refused when its run is built (:func:`tether_ros.core.run.build.check_event_kinds`).
7. ``root_load`` at each sub-span root, and ``outputs``: every derived output of a state (the fields of
   ``TetherState.msg`` by name, see ``tether_ros.convert.state_fields``).
8. ``control_inputs``: what the controller measures.
9. ``capabilities``: what the model can do beyond the seam's minimum (:class:`Capability`), as poliastro's
   propagators declare their kinds; the conformance suite (tests/models) selects its checks by it and by
   ``event_kinds``, and a model leaves the ``TetherState`` fields of a capability it lacks at 0
   (:data:`CAPABILITY_FIELDS`).

A plant may also offer its Jacobian (:class:`JacobianPlant`), which the implicit solvers (Radau, BDF, CVODE's)
then use instead of differencing the right-hand side; the rigid model does not. A plant whose Jacobian is
banded in its layout may say so (:class:`BandedPlant`), for CVODE's band solver (``integrator.linear_solver``).
A plant may read the triggers' kinematics straight from the integrator's vector (:class:`VectorKinematicsPlant`):
the driver then evaluates the alignment and perigee triggers at every solver step without unpacking a state.
A plant may bring its own solver for a method (:class:`SolverPlant`): the lumped model's compiled DOP853, which
steps on its compiled right-hand side without a Python call per evaluation. Its right-hand side and Jacobian
functions may have an in-place form (their :data:`IN_PLACE` attribute, an :data:`InPlace`), which CVODE then calls
on its own arrays: no copy of the state and no array allocated per evaluation.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from enum import StrEnum
from typing import TYPE_CHECKING, Any, ClassVar, Generic, Protocol, TypeVar, runtime_checkable

from tether_ros.core.errors import ControlLimitError
from tether_ros.core.records.arrays import FloatArray

if TYPE_CHECKING:
    from tether_ros.core.enumerations import EventKindName, IntegratorMethod
    from tether_ros.core.physics.event_specs import PayloadEvent
    from tether_ros.core.physics.model import ActuatorLimits
    from tether_ros.core.physics.released import ReleasedBody
    from tether_ros.core.records.controls import Controls
    from tether_ros.core.records.loads import RootLoad
    from tether_ros.core.records.outputs import TetherOutputs
    from tether_ros.core.records.reports import EventReport
    from tether_ros.core.run.feedback import ControlInputs


LIMIT_SLACK = 1e-12
"""Relative slack on actuator limits, so a command clipped exactly to a limit is accepted."""


def check_actuator_limits(limits: ActuatorLimits, controls: Controls, motor_rate: float) -> None:
    """Refuse commands beyond ``limits``: the torque, the motor's power at ``motor_rate`` [rad/s], the axial force.

    Every plant's ``check_controls`` calls it with its own motor rate (the rotor's rate less the stator's).
    """
    torque = abs(controls.motor_torque)
    if torque > limits.tau_max * (1.0 + LIMIT_SLACK):
        raise ControlLimitError("controls.motor_torque", controls.motor_torque, f"|tau| > tau_max = {limits.tau_max}")
    if limits.power_max is not None:
        power = torque * abs(motor_rate)
        if power > limits.power_max * (1.0 + LIMIT_SLACK):
            reason = f"motor power {power} W > power_max"
            raise ControlLimitError("controls.motor_torque", controls.motor_torque, reason)
    if abs(controls.axial_force) > limits.force_max * (1.0 + LIMIT_SLACK):
        raise ControlLimitError("controls.axial_force", controls.axial_force, f"|F_z| > force_max = {limits.force_max}")


class Capability(StrEnum):
    """What a tether model can do beyond the seam's minimum (every plant conserves its energy unactuated,
    packs its state, locates triggers and fills the state message's other fields); the events it applies are
    its ``event_kinds``."""

    MOTOR = "motor"
    """A motor torque spins the tether and does work (``motor_work``); the reaction modes of docs/model.md."""
    AXIAL_DRIVE = "axial_drive"
    """The facility moves along the tether (``z``) under an axial force that does work, between end stops."""
    OUTRIGGER = "outrigger"
    """The motor's reaction on a counter-rotating outrigger (its angle ``beta``)."""
    ELASTIC = "elastic"
    """The line stretches and stores elastic energy (part of ``potential_energy``)."""
    DAMPING = "damping"
    """The line dissipates (``dissipated_energy``, integrated)."""
    MOMENTA = "momenta"
    """Its bodies are the whole system: angular momentum about Earth's centre and linear momentum (its mass
    times the centre of mass's velocity) change only by external torques and impulses."""
    TWO_ENDS = "two_ends"
    """A body at each end of the line (a model with one, a pendulum, has nothing at end 2 and its centre of mass
    is the facility's)."""


CAPABILITY_FIELDS: dict[Capability, tuple[str, ...]] = {
    Capability.MOTOR: ("motor_work", "motor_torque"),
    Capability.AXIAL_DRIVE: ("z", "z_dot", "axial_work", "axial_force"),
    Capability.OUTRIGGER: ("beta", "beta_dot"),
    Capability.ELASTIC: ("elastic_energy",),
    Capability.DAMPING: ("dissipated_energy",),
    Capability.TWO_ENDS: (
        "end2_mass",
        "end2_relative_speed",
        "end2_root_load",
        "end2_root_stress",
        "end2_stretched_length",
        "com_offset",
    ),
}
"""The ``TetherState`` fields only a model with the capability fills; one without it leaves them at 0."""


class PlantState(Protocol):
    """What the core reads of any plant's state: its time."""

    @property
    def time(self) -> float: ...


StateT = TypeVar("StateT", bound=PlantState)
Vectors = tuple[FloatArray, FloatArray]
"""m and m/s, a position and a velocity in the orbit plane, frame "eci"."""
RightHandSide = Callable[[float, FloatArray], FloatArray]
JacobianFunction = Callable[[float, FloatArray], Any]
"""``(t, y) -> d f / d y``: a dense array or a scipy sparse matrix, as scipy's implicit solvers take it."""
InPlace = Callable[[float, FloatArray, FloatArray], None]
"""``(t, y, out)``: a right-hand side's ``f(t, y)`` (every component) or a Jacobian's dense ``d f / d y`` (every
entry) written into ``out``, bit for bit the function's own result; ``y`` (read-only) is neither kept nor written."""
IN_PLACE = "into"
"""The attribute naming a right-hand side's or a Jacobian function's :data:`InPlace` form, where it has one."""
SolverFactory = Callable[..., Any]
"""Called as scipy's ``OdeSolver`` classes are (``fun, t0, y0, t_bound, rtol=, atol=, max_step=, first_step=``)
with ``evaluations=``, the driver's meter: ``meter(count)`` counts ``count`` right-hand-side evaluations made
without ``fun`` (raising once the budget is spent) and returns how many are left; gives the driver's ``Solver``."""


class StateLayout(Protocol[StateT]):
    """Names of the integrator vector's components and the packing of a state into it."""

    @property
    def names(self) -> tuple[str, ...]:
        """Every component of the vector, in order (coordinates, rates, then integrals such as work)."""
        ...

    @property
    def coordinates(self) -> tuple[str, ...]:
        """The integrated generalised coordinates."""
        ...

    @property
    def rates(self) -> tuple[str, ...]:
        """Their rates, in the same order."""
        ...

    @property
    def size(self) -> int:
        """Length of the vector."""
        ...

    @property
    def unmonitored(self) -> tuple[str, ...]:
        """Integrals the solver's error control leaves out (CVODES's quadratures with ``errconQ`` off).

        Only an integral nothing else depends on may be named: it is then integrated on the steps the motion's
        accuracy chooses, and is as accurate as the motion. The lumped model's dissipated energy is one: its
        integrand ``c g delta'^2`` follows the root clamps' fastest, overdamped mode, and held to ``atol`` it
        alone kept Radau on steps of 1e-11 s (docs/flexible.md section 7).
        """
        ...

    def index(self, name: str) -> int:
        """Position of component ``name``; ValueError when the layout does not integrate it."""
        ...

    def pack(self, state: StateT) -> FloatArray:
        """The vector of ``state``."""
        ...

    def unpack(self, time: float, vector: FloatArray, held: StateT) -> StateT:
        """The state at ``time`` for ``vector``; what the layout does not integrate is copied from ``held``."""
        ...


@runtime_checkable
class JacobianPlant(Protocol):
    """A plant that gives the Jacobian of its right-hand side (optional; see the module docstring)."""

    def jacobian(self, controls: Controls, state: Any) -> JacobianFunction:
        """``d f / d y`` of ``equations(controls, state)``."""
        ...


@runtime_checkable
class BandedPlant(Protocol):
    """A plant that declares its Jacobian's bandwidths (optional; see the module docstring)."""

    def bandwidths(self) -> tuple[int, int] | None:
        """``(lower, upper)``: ``d f_i / d y_j`` is zero unless ``-lower <= j - i <= upper``; None if not banded."""
        ...


@runtime_checkable
class SolverPlant(Protocol):
    """A plant with a solver of its own for some methods (optional; see the module docstring)."""

    def solver(self, method: IntegratorMethod, controls: Controls) -> SolverFactory | None:
        """The solver of ``method`` with ``controls`` held (its ``fun`` is ``equations(controls, ...)``),
        None for the driver's own."""
        ...


@runtime_checkable
class VectorKinematicsPlant(Protocol):
    """A plant that reads the triggers' kinematics from its layout's vector (optional; see the module docstring).

    Each must equal, to the bit, its namesake of the state ``layout.unpack(time, vector)``: the driver evaluates
    the triggers with these at every solver step, the state's everywhere else.
    """

    def tether_angle_of(self, vector: FloatArray) -> float:
        """rad, :meth:`Plant.tether_angle` of the state in ``vector``."""
        ...

    def com_of(self, vector: FloatArray) -> Vectors:
        """:meth:`Plant.com` of the state in ``vector``."""
        ...


@dataclass(frozen=True)
class EndStop:
    """A bound the integrator locates and never crosses: ``vector[component] = side * bound``, moving outwards."""

    component: str
    """Name of the component in the plant's layout."""
    bound: float
    """> 0, in the component's unit."""
    side: int
    """+1 (the upper bound) or -1 (the lower bound)."""


@dataclass(frozen=True)
class Outcome(Generic[StateT]):
    """A plant and its state after an event, the event's report, and any bodies that left."""

    plant: Plant[StateT]
    state: StateT
    report: EventReport
    released: tuple[ReleasedBody, ...] = ()


class Plant(Protocol[StateT]):
    """A tether model bound to one configuration (module docstring: what an implementation provides)."""

    capabilities: ClassVar[frozenset[Capability]]
    """What the model can do (whatever the configuration it is bound to asks of it)."""

    @property
    def layout(self) -> StateLayout[StateT]: ...

    def equations(self, controls: Controls, state: StateT) -> RightHandSide: ...

    def check_controls(self, state: StateT, controls: Controls) -> None:
        """Raise :class:`~tether_ros.core.errors.ControlLimitError` for commands beyond the limits."""
        ...

    @property
    def end_stops(self) -> tuple[EndStop, ...]: ...

    def end_stop_now(self, state: StateT, controls: Controls) -> EndStop | None:
        """The stop ``state`` is at (or beyond) and would move further out of, else None."""
        ...

    def describe_end_stop(self, state: StateT, stop: EndStop, controls: Controls, mode: str) -> str:
        """What a user reads when a run stopped at ``stop``: where, what happened, and what to change.

        ``controls`` were held over the last step, which the controller's ``mode`` produced ('' if unknown).
        """
        ...

    def kinetic_energy(self, state: StateT) -> float: ...

    def potential_energy(self, state: StateT) -> float: ...

    def angular_momentum(self, state: StateT) -> float: ...

    def facility(self, state: StateT) -> Vectors: ...

    def end(self, state: StateT, end: int) -> Vectors: ...

    def com(self, state: StateT) -> Vectors: ...

    def tether_angle(self, state: StateT) -> float:
        """rad, the tether's angle (end 1's side) from the facility's local vertical."""
        ...

    @property
    def event_kinds(self) -> tuple[EventKindName, ...]:
        """The event kinds ``apply`` takes (names of ``EVENT_KINDS``)."""
        ...

    def apply(self, state: StateT, events: Sequence[PayloadEvent], event_id: str = "") -> Outcome[StateT]:
        """Apply a group of events of one kind at ``state``; raises
        :class:`~tether_ros.core.errors.EventRefusedError` naming the problem (a kind it cannot apply too)."""
        ...

    def root_load(self, state: StateT, controls: Controls, end: int) -> RootLoad: ...

    def outputs(self, state: StateT, controls: Controls) -> TetherOutputs: ...

    def control_inputs(self, state: StateT) -> ControlInputs: ...
