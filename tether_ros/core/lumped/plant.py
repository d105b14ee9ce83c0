"""The lumped-mass tether of docs/flexible.md as a :class:`~tether_ros.core.run.plant.Plant`.

The physics sits in the package's modules: the lumping (``chain.py``), the state and its vector
(``layout.py``), the right-hand side (``forces.py``), the invariants (``energies.py``), where things are
(``kinematics.py``), the events (``events.py``), the outputs and the shape (``outputs.py``, ``shape.py``) and
the pre-stretched start (``initial.py``). This module binds them to one configuration.
"""

from __future__ import annotations

import importlib
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from functools import cached_property
from types import ModuleType
from typing import Any, ClassVar

from tether_ros.core.enumerations import EventKindName, IntegratorMethod
from tether_ros.core.lumped import energies
from tether_ros.core.lumped.chain import Chain, Cut
from tether_ros.core.lumped.events import LUMPED_EVENTS
from tether_ros.core.lumped.forces import LumpedEquations
from tether_ros.core.lumped.initial import initial_state
from tether_ros.core.lumped.jacobian import LumpedJacobian
from tether_ros.core.lumped.kinematics import VectorKinematics, com_vectors, end_vectors, tether_angle
from tether_ros.core.lumped.layout import LumpedLayout, LumpedState
from tether_ros.core.lumped.outputs import (
    MEASURED_FIELDS,
    PointSums,
    control_inputs_from_fields,
    lumped_outputs,
    measured_fields,
    motor_rate,
    point_sums,
    root_loads,
)
from tether_ros.core.lumped.settings import LumpedKernels, LumpedParameterError, LumpedSettings
from tether_ros.core.lumped.shape import TetherShapeRecord, tether_shape
from tether_ros.core.lumped.strength import LargestStress, VectorStress, break_at, strength_watch, weakest
from tether_ros.core.physics.event_specs import PayloadEvent, handler_of, kinds_of
from tether_ros.core.physics.model import Configuration
from tether_ros.core.records.arrays import FloatArray
from tether_ros.core.records.controls import Controls
from tether_ros.core.records.loads import RootLoad
from tether_ros.core.records.outputs import TetherOutputs
from tether_ros.core.records.start import StartingMotion
from tether_ros.core.run.feedback import ControlInputs
from tether_ros.core.run.plant import (
    Capability,
    EndStop,
    JacobianFunction,
    Outcome,
    RightHandSide,
    SolverFactory,
    Vectors,
    check_actuator_limits,
)
from tether_ros.core.run.triggers import ConditionTrigger

COMPILED_PACKAGE = "tether_ros.core.lumped.compiled"
"""Imported on a compiled plant's first use only: it imports numba, which the rigid model never needs."""


def compiled_kernels() -> ModuleType:
    """The compiled kernels' package (imports numba; compiles on a cold cache, docs/performance.md)."""
    return importlib.import_module(COMPILED_PACKAGE)


@dataclass(frozen=True)
class LumpedPlant:
    """The lumped model with ``configuration``'s bodies and end masses, lumped as ``settings`` say."""

    capabilities: ClassVar[frozenset[Capability]] = frozenset(
        {
            Capability.MOTOR,
            Capability.OUTRIGGER,
            Capability.ELASTIC,
            Capability.DAMPING,
            Capability.MOMENTA,
            Capability.TWO_ENDS,
        }
    )
    """No axial drive (docs/flexible.md section 2)."""

    configuration: Configuration
    settings: LumpedSettings
    kernels: LumpedKernels = LumpedKernels.COMPILED
    """The compiled kernels or the Python reference (:class:`LumpedKernels`)."""
    cuts: tuple[Cut, ...] = ()
    """The segments broken so far (``sever`` events, :mod:`~tether_ros.core.lumped.sever`), in order."""
    chain: Chain = field(init=False, repr=False, compare=False)
    layout: LumpedLayout = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        model = self.configuration.model
        if model.axial_drive:
            raise LumpedParameterError(
                "axial_drive",
                True,
                "the lumped model has no axial drive (docs/flexible.md section 2): set "
                "axial_drive: false or tether.model: rigid",
            )
        object.__setattr__(self, "chain", Chain.of(self.configuration, self.settings, self.cuts))
        object.__setattr__(self, "layout", LumpedLayout(self.settings.segments, model.outrigger is not None))

    @classmethod
    def of(cls, configuration: Configuration, settings: LumpedSettings,
           kernels: LumpedKernels = LumpedKernels.COMPILED) -> LumpedPlant:  # fmt: skip
        """The plant; refuses (:class:`LumpedParameterError` naming the key) what the model does not support."""
        return cls(configuration, settings, kernels)

    def with_kernels(self, kernels: LumpedKernels) -> LumpedPlant:
        """This plant computing with ``kernels`` (the benchmark and the tests fly both on one scenario)."""
        return replace(self, kernels=kernels)

    def after(self, configuration: Configuration) -> LumpedPlant:
        """The plant with another configuration (after an event), lumped, cut and computed as this one."""
        return LumpedPlant(configuration, self.settings, self.kernels, self.cuts)

    def severed(self, configuration: Configuration, cut: Cut) -> LumpedPlant:
        """The plant on ``configuration`` with ``cut``'s segment broken too (a ``sever``, ``sever.py``)."""
        return LumpedPlant(configuration, self.settings, self.kernels, (*self.cuts, cut))

    @cached_property
    def _kernel_data(self) -> Any:
        """The compiled kernels' arrays (``compiled.data.KernelData``) of this chain and layout."""
        return compiled_kernels().kernel_data(self.chain, self.layout)

    def initial_state(self, start: StartingMotion) -> LumpedState:
        """The tether straight along ``start``'s geometry, pre-stretched (:func:`~.initial.initial_state`)."""
        return initial_state(self.chain, start)

    def equations(self, controls: Controls, state: LumpedState) -> RightHandSide:
        if self.kernels is LumpedKernels.PYTHON:
            return LumpedEquations(self.chain, self.layout, controls)
        equations: RightHandSide = compiled_kernels().CompiledEquations(self._kernel_data, controls)
        return equations

    @cached_property
    def _jacobian(self) -> LumpedJacobian:
        return LumpedJacobian(self.chain, self.layout)

    @cached_property
    def _compiled_jacobian(self) -> Any:
        return compiled_kernels().CompiledJacobian(self._kernel_data, self._jacobian)

    def jacobian(self, controls: Controls, state: LumpedState) -> JacobianFunction:
        """``d f / d y`` of :meth:`equations`, dense or sparse (``LumpedJacobian.bound``), for the implicit solvers."""
        if self.kernels is LumpedKernels.PYTHON:
            return self._jacobian.bound(controls)
        bound: JacobianFunction = self._compiled_jacobian.bound(controls)
        return bound

    def solver(self, method: IntegratorMethod, controls: Controls) -> SolverFactory | None:
        """The compiled DOP853, and CVODE on C callbacks, on the compiled kernels
        (:class:`~tether_ros.core.run.plant.SolverPlant`); the Python reference path, and every other method, run
        the driver's (scipy's or CVODE's)."""
        if self.kernels is LumpedKernels.PYTHON:
            return None
        factory: SolverFactory | None = compiled_kernels().compiled_solver(self._kernel_data, method, controls)
        return factory

    def bandwidths(self) -> tuple[int, int]:
        """``(lower, upper)`` of the Jacobian's band in the layout (:class:`~tether_ros.core.run.plant.BandedPlant`):
        CVODE's band solver keeps these diagonals and drops the border's far entries (``LumpedLayout.bandwidths``),
        a modified Newton iteration on the same equations (docs/flexible.md section 7)."""
        return self.layout.bandwidths

    def check_controls(self, state: LumpedState, controls: Controls) -> None:
        """Refuse commands beyond the actuator limits (torque, power at the present motor rate, force)."""
        check_actuator_limits(self.configuration.model.limits, controls, motor_rate(self.chain, state))

    @property
    def end_stops(self) -> tuple[EndStop, ...]:
        """None: the lumped model has no axial drive."""
        return ()

    def end_stop_now(self, state: LumpedState, controls: Controls) -> EndStop | None:
        return None

    def describe_end_stop(self, state: LumpedState, stop: EndStop, controls: Controls, mode: str) -> str:
        return "the lumped model has no end stops (it has no axial drive)"

    def kinetic_energy(self, state: LumpedState) -> float:
        return energies.kinetic_energy(self.chain, state)

    def potential_energy(self, state: LumpedState) -> float:
        """J, gravity plus the segments' and clamps' elastic energy."""
        return energies.potential_energy(self.chain, state)

    def angular_momentum(self, state: LumpedState) -> float:
        return energies.angular_momentum(self.chain, state)

    def facility(self, state: LumpedState) -> Vectors:
        return state.facility_position.copy(), state.facility_velocity.copy()

    def end(self, state: LumpedState, end: int) -> Vectors:
        """The tip node of end ``end``."""
        return end_vectors(self.chain, state, end)

    def com(self, state: LumpedState) -> Vectors:
        return com_vectors(self.chain, state)

    def tether_angle(self, state: LumpedState) -> float:
        """rad, the chord from the facility to end 1's tip node, from the local vertical."""
        return tether_angle(self.chain, state)

    @cached_property
    def _vector_kinematics(self) -> VectorKinematics:
        return VectorKinematics(self.chain, self.layout)

    def tether_angle_of(self, vector: FloatArray) -> float:
        """:meth:`tether_angle` of the state in ``vector``, to the bit (``VectorKinematicsPlant``: the triggers')."""
        return self._vector_kinematics.tether_angle(vector)

    def com_of(self, vector: FloatArray) -> Vectors:
        """:meth:`com` of the state in ``vector``, to the bit."""
        return self._vector_kinematics.com(vector)

    @property
    def event_kinds(self) -> tuple[EventKindName, ...]:
        return kinds_of(LUMPED_EVENTS)

    def apply(self, state: LumpedState, events: Sequence[PayloadEvent], event_id: str = "") -> Outcome[LumpedState]:
        impulse = handler_of(LUMPED_EVENTS, events, event_id, "lumped")
        return impulse(self, state, events, event_id)

    @cached_property
    def _strength_watch(self) -> ConditionTrigger | None:
        strength = self.settings.breaking_stress
        if strength is None:
            return None
        if self.kernels is LumpedKernels.PYTHON:
            largest: LargestStress = VectorStress(self.chain, self.layout)
        else:
            largest = compiled_kernels().CompiledStress(self._kernel_data, self.chain.segment_areas)
        return strength_watch(self, strength, largest)

    def strength_watch(self) -> ConditionTrigger | None:
        """The tether's largest stress reaching ``settings.breaking_stress`` (``core/run/breaking.py``)."""
        return self._strength_watch

    def strength_breaks(self, state: LumpedState) -> tuple[PayloadEvent, ...]:
        """The cut of the segment with the largest stress at ``state`` (:mod:`~tether_ros.core.lumped.strength`)."""
        segment, _ = weakest(self, state)
        return (break_at(self.chain, segment),)

    @cached_property
    def _last_state(self) -> dict[str, Any]:
        """The last state whose sums were taken, its sums and, once computed, its outputs: a step's outputs, shape
        and measurements share them."""
        return {}

    def point_sums(self, state: LumpedState) -> PointSums:
        """The per-step sums over points and segments (``outputs.PointSums``) of ``state``, by :attr:`kernels`."""
        last = self._last_state
        if last.get("state") is not state:
            if self.kernels is LumpedKernels.PYTHON:
                sums = point_sums(self.chain, state)
            else:
                sums = compiled_kernels().compiled_point_sums(self._kernel_data, state)
            last.clear()
            last.update(state=state, sums=sums)
        result: PointSums = last["sums"]
        return result

    def root_load(self, state: LumpedState, controls: Controls, end: int) -> RootLoad:
        """The tension of the root segment towards ``end``."""
        return root_loads(self.chain, self.configuration, state, self.point_sums(state).tensions)[end]

    def outputs(self, state: LumpedState, controls: Controls) -> TetherOutputs:
        outputs = lumped_outputs(self.chain, self.configuration, state, controls, self.point_sums(state))
        self._last_state["outputs"] = outputs  # of the state point_sums just held
        return outputs

    def shape(self, state: LumpedState) -> TetherShapeRecord:
        """Every point's position and velocity and every segment's tension and strain (``TetherShape.msg``)."""
        sums = self.point_sums(state)
        return tether_shape(self.chain, state, sums.tensions, sums.lengths)

    def control_inputs(self, state: LumpedState) -> ControlInputs:
        """What the controller measures, from the ``TetherState`` fields it is sent (as the controller node)."""
        sums = self.point_sums(state)
        outputs: TetherOutputs | None = self._last_state.get("outputs")  # the state's, computed as measured_fields
        if outputs is None:
            fields = measured_fields(self.chain, state, sums.spin_inertia)
        else:
            fields = {name: getattr(outputs, name) for name in MEASURED_FIELDS}
        return control_inputs_from_fields(self.configuration, fields)
