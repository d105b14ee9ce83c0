"""The compiled kernels bound to one plant, with the Python path's interfaces (``RightHandSide``, the Jacobian)."""

from __future__ import annotations

from functools import cached_property, partial
from typing import Any

import numpy as np
import scipy.sparse
from numpy.typing import NDArray

from tether_ros.core.enumerations import IntegratorMethod
from tether_ros.core.lumped.chain import Chain
from tether_ros.core.lumped.compiled.arithmetic import NUMPY_ABS_FUSED, IntArray
from tether_ros.core.lumped.compiled.cvode_callbacks import native_cvode
from tether_ros.core.lumped.compiled.data import F_TOTAL_MASS, KernelData
from tether_ros.core.lumped.compiled.dop853 import CompiledDop853
from tether_ros.core.lumped.compiled.jacobian import jacobian_entries
from tether_ros.core.lumped.compiled.rhs import WORK_ROWS, right_hand_side, right_hand_side_packed
from tether_ros.core.lumped.compiled.sums import (
    R_ANGULAR_MOMENTUM,
    R_CLAMP_ELASTIC,
    R_COM_VX,
    R_COM_VY,
    R_COM_X,
    R_COM_Y,
    R_GRAVITY,
    R_KINETIC,
    R_SEGMENT_ELASTIC,
    R_SPIN_INERTIA,
    point_sums,
)
from tether_ros.core.lumped.jacobian import DENSE_UP_TO, LumpedJacobian
from tether_ros.core.lumped.layout import LumpedLayout, LumpedState
from tether_ros.core.lumped.outputs import PointSums
from tether_ros.core.records.arrays import FloatArray
from tether_ros.core.records.controls import Controls
from tether_ros.core.run.cvode import CvodeMethod
from tether_ros.core.run.plant import JacobianFunction, SolverFactory


def kernel_data(chain: Chain, layout: LumpedLayout) -> KernelData:
    """The kernels' arrays for ``chain`` in ``layout``, with this numpy's complex ``abs``."""
    return KernelData.of(chain, layout, NUMPY_ABS_FUSED)


def right_hand_side_arrays(data: KernelData) -> tuple[Any, ...]:
    """:func:`~tether_ros.core.lumped.compiled.rhs.right_hand_side`'s arguments after the state and the torque."""
    indices = data.indices
    return (
        indices.positions, indices.velocities, indices.coordinates, indices.rates, indices.scalars, data.floats,
        data.integers, data.inverse_masses, data.segment_stiffness, data.segment_damping, data.rigger_mu_masses,
        data.rigger_offsets,
    )  # fmt: skip


class CompiledEquations:
    """``y' = f(t, y)`` as :class:`~tether_ros.core.lumped.forces.LumpedEquations`, compiled."""

    def __init__(self, data: KernelData, controls: Controls) -> None:
        self.torque = controls.motor_torque
        self._arguments = right_hand_side_arrays(data)
        self._packed = data.packed
        self._work = np.empty((WORK_ROWS, data.indices.positions.shape[0]))

    def __call__(self, time: float, y: FloatArray) -> FloatArray:
        derivative: FloatArray = right_hand_side(y, self.torque, *self._arguments)
        return derivative

    def into(self, time: float, y: FloatArray, out: FloatArray) -> None:
        """``self(time, y)`` written into ``out`` (``run.plant.InPlace``): the same kernel, no array allocated."""
        right_hand_side_packed(self._work, out, y, self.torque, *self._packed)


COMPILED_SOLVERS: dict[IntegratorMethod, type[CompiledDop853]] = {"DOP853": CompiledDop853}
"""The methods with a compiled solver on these kernels (the others run scipy's or CVODE's on the equations)."""
NATIVE_CVODE_METHODS: dict[IntegratorMethod, CvodeMethod] = {"CVODE_BDF": "BDF", "CVODE_ADAMS": "Adams"}
"""The methods CVODE runs on the kernels' C callbacks (``cvode_callbacks.native_cvode``), where it has them."""


def compiled_solver(data: KernelData, method: IntegratorMethod, controls: Controls) -> SolverFactory | None:
    """The compiled solver of ``method`` on these kernels with ``controls`` held, as the driver constructs
    scipy's solvers; None if ``method`` has none."""
    if method in NATIVE_CVODE_METHODS:
        return partial(native_cvode, data=data, torque=controls.motor_torque, method=NATIVE_CVODE_METHODS[method])
    solver = COMPILED_SOLVERS.get(method)
    if solver is None:
        return None
    return partial(solver, torque=controls.motor_torque, kernel_arrays=right_hand_side_arrays(data))


class CompiledJacobian:
    """``d f / d y`` as :class:`~tether_ros.core.lumped.jacobian.LumpedJacobian`, compiled; the sparse matrix
    (above :data:`DENSE_UP_TO` components) has the Python path's pattern, its data summed straight into place."""

    def __init__(self, data: KernelData, reference: LumpedJacobian) -> None:
        indices = data.indices
        self._arguments = (
            indices.positions, indices.velocities, indices.coordinates, indices.rates, indices.scalars, data.floats,
            data.integers, data.point_masses, data.segment_stiffness, data.segment_damping, data.rigger_masses,
            data.rigger_offsets,
        )  # fmt: skip
        self._shape = reference.shape
        self._reference = reference

    @cached_property
    def _dense_places(self) -> IntArray:
        return np.arange(self._shape[0] * self._shape[1], dtype=np.intp)

    @cached_property
    def _sparse_pattern(self) -> tuple[NDArray[np.int32], NDArray[np.int32], IntArray]:
        return self._reference.pattern

    def dense(self, y: FloatArray, torque: float) -> FloatArray:
        out = np.zeros(self._shape[0] * self._shape[1])
        jacobian_entries(np.ascontiguousarray(y, dtype=np.float64), torque, *self._arguments, out, self._dense_places)
        return out.reshape(self._shape)

    def dense_into(self, y: FloatArray, torque: float, matrix: FloatArray) -> None:
        """:meth:`dense` summed into ``matrix`` (C-contiguous, its shape), zeroed first as :meth:`dense`'s is."""
        if not matrix.flags.c_contiguous:  # its flat view would be a copy
            raise ValueError("the Jacobian's matrix must be C-contiguous to be written in place")
        entries = matrix.reshape(-1)
        entries.fill(0.0)
        jacobian_entries(np.ascontiguousarray(y, dtype=np.float64), torque, *self._arguments, entries,
                         self._dense_places)  # fmt: skip

    def matrix(self, y: FloatArray, torque: float) -> scipy.sparse.csc_matrix:
        indices, indptr, slots = self._sparse_pattern
        data = np.zeros(indices.size)
        jacobian_entries(np.ascontiguousarray(y, dtype=np.float64), torque, *self._arguments, data, slots)
        return scipy.sparse.csc_matrix((data, indices, indptr), shape=self._shape)

    def bound(self, controls: Controls) -> JacobianFunction:
        """As :meth:`LumpedJacobian.bound`: dense up to :data:`DENSE_UP_TO` components, sparse above."""
        torque = controls.motor_torque
        if self._shape[0] <= DENSE_UP_TO:
            return DenseJacobian(self, torque)
        return lambda _time, y: self.matrix(y, torque)


class DenseJacobian:
    """:meth:`CompiledJacobian.dense` with the torque held, and its in-place form (``run.plant.InPlace``)."""

    def __init__(self, jacobian: CompiledJacobian, torque: float) -> None:
        self._jacobian = jacobian
        self._torque = torque

    def __call__(self, _time: float, y: FloatArray) -> FloatArray:
        return self._jacobian.dense(y, self._torque)

    def into(self, _time: float, y: FloatArray, out: FloatArray) -> None:
        self._jacobian.dense_into(y, self._torque, out)


def compiled_point_sums(data: KernelData, state: LumpedState) -> PointSums:
    """:func:`~tether_ros.core.lumped.outputs.point_sums` of ``state``, compiled."""
    angles = np.array([state.rotor_angle, state.rotor_rate, state.outrigger_angle, state.outrigger_rate])
    scalars, tensions, lengths = point_sums(
        np.ascontiguousarray(state.facility_position, dtype=np.float64),
        np.ascontiguousarray(state.facility_velocity, dtype=np.float64),
        np.ascontiguousarray(state.offsets, dtype=np.float64),
        np.ascontiguousarray(state.offset_rates, dtype=np.float64),
        angles, data.floats, data.integers, data.point_masses, data.gravity_masses, float(data.floats[F_TOTAL_MASS]),
        data.segment_stiffness, data.segment_damping, data.rigger_masses, data.rigger_offsets,
    )  # fmt: skip
    values = scalars.tolist()
    return PointSums(
        kinetic_energy=values[R_KINETIC], gravity_energy=values[R_GRAVITY],
        elastic_energy=values[R_SEGMENT_ELASTIC] + values[R_CLAMP_ELASTIC],
        angular_momentum=values[R_ANGULAR_MOMENTUM], spin_inertia=values[R_SPIN_INERTIA],
        com_position=scalars[R_COM_X : R_COM_Y + 1].copy(), com_velocity=scalars[R_COM_VX : R_COM_VY + 1].copy(),
        tensions=tensions, lengths=lengths,
    )  # fmt: skip
