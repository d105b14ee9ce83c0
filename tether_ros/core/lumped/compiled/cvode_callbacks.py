"""CVODE's right-hand side and Jacobian for the compiled lumped kernels, as C functions (numba ``cfunc``).

CVODE (:mod:`tether_ros.core.run.cvode_library`) calls them straight from C, with no return to Python an
evaluation. They are compiled once (cached on disk as every kernel, ``arithmetic.c_kernel``), not per plant: a
plant's arrays reach them through CVODE's ``user_data``, a pointer to an int64 array of :data:`SLOTS`
(:class:`CallbackData`), the arrays' addresses and sizes, read with ``pointer_at``. SUNDIALS's vectors and band
matrix are read through their structures' fields (``N_VectorContent_Serial``'s data, ``SUNMatrixContent_Band``'s
data, ldim and s_mu: SUNDIALS 7's layout in scikit-sundae's build, checked against the library's accessors when a
problem is set up, ``cvode_library.check_layout``).

The right-hand side keeps the books :class:`~tether_ros.core.run.cvode.CvodeSolver` keeps from its Python
callback (the last two distinct times it was evaluated at, the tries) and counts evaluations against a limit:
past it, it returns :data:`UNRECOVERABLE` (CVODE stops with ``CV_RHSFUNC_FAIL``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cache
from typing import Any

import numpy as np
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic
from numba.np.numpy_support import carray
from numpy.typing import NDArray

from tether_ros.core.lumped.compiled.arithmetic import c_kernel, kernel
from tether_ros.core.lumped.compiled.data import (
    P_COORDINATES,
    P_DAMPING,
    P_FLOATS,
    P_INTEGERS,
    P_INVERSE_MASSES,
    P_POSITIONS,
    P_RATES,
    P_RIGGER_MU_MASSES,
    P_RIGGER_OFFSETS,
    P_SCALARS,
    P_STIFFNESS,
    P_VELOCITIES,
    KernelData,
)
from tether_ros.core.lumped.compiled.jacobian import jacobian_entries
from tether_ros.core.lumped.compiled.rhs import (
    WORK_ROWS,
    float_part,
    integer_part,
    right_hand_side_packed,
)
from tether_ros.core.records.arrays import FloatArray
from tether_ros.core.run.cvode import CvodeMethod, CvodeSolver, EvaluationMeter, Jacobian, RightHandSide
from tether_ros.core.run.cvode_library import BAND_DATA, BAND_LDIM, BAND_STORED_UPPER, CONTENT, SERIAL_DATA
from tether_ros.core.run.plant import InPlace

# CVODE's convention for a user function's return value.
SUCCESS = 0
UNRECOVERABLE = -1
"""Negative: CVODE stops (``CV_RHSFUNC_FAIL``); a positive value would ask it to retry with a smaller step."""

# The slots of the user-data array (int64 each): sizes, and the addresses of the plant's arrays.
S_SIZE = 0
S_WORK = 1
S_POINTS = 2
S_INTEGERS = 3
S_INTEGERS_LENGTH = 4
S_FLOATS = 5
S_FLOATS_LENGTH = 6
S_JACOBIAN_FLOATS = 7
S_TORQUE = 8
S_TIMES = 9
"""float64[2]: the last two distinct times the right-hand side was evaluated at (before, last)."""
S_COUNTS = 10
"""int64[COUNTS]: at :data:`C_TRIES`, :data:`C_EVALUATIONS` and :data:`C_LIMIT`."""
S_DENSE = 11
"""float64[size^2]: the Jacobian's dense matrix, row-major (the kernel's places), before its band is copied."""
S_PLACES = 12
S_LOWER = 13
S_UPPER = 14
SLOTS = 15

C_TRIES = 0
C_EVALUATIONS = 1
C_LIMIT = 2
COUNTS = 3

JACOBIAN_FLOAT_FIELDS = ("floats", "point_masses", "segment_stiffness", "segment_damping", "rigger_masses",
                         "rigger_offsets")  # fmt: skip
"""The Jacobian's float arrays, packed as ``KernelData.packed`` packs the right-hand side's (part for part the same
sizes, so that the packed integer array's float bounds serve both)."""
RHS_FLOAT_FIELDS = ("floats", "inverse_masses", "segment_stiffness", "segment_damping", "rigger_mu_masses",
                    "rigger_offsets")  # fmt: skip


def _pointer_at(typingctx: Any, address: Any) -> Any:
    """The ``void*`` at an integer address (LLVM's ``inttoptr``)."""

    def codegen(context: Any, builder: Any, signature: Any, arguments: Any) -> Any:
        return builder.inttoptr(arguments[0], cgutils.voidptr_t)

    return types.voidptr(types.int64), codegen


def _address_of(typingctx: Any, pointer: Any) -> Any:
    """The integer address of a ``void*`` (LLVM's ``ptrtoint``)."""

    def codegen(context: Any, builder: Any, signature: Any, arguments: Any) -> Any:
        return builder.ptrtoint(arguments[0], cgutils.intp_t)

    return types.int64(types.voidptr), codegen


pointer_at: Any = intrinsic(_pointer_at)
address_of: Any = intrinsic(_address_of)


@kernel
def _word(address: int, offset: int) -> int:
    """The int64 at ``address + offset``."""
    return carray(pointer_at(address + offset), (1,), np.int64)[0]  # type: ignore[no-any-return, unused-ignore]


@kernel
def _index(address: int, offset: int) -> int:
    """The ``sunindextype`` (int32 in scikit-sundae's build) at ``address + offset``."""
    return carray(pointer_at(address + offset), (1,), np.int32)[0]  # type: ignore[no-any-return, unused-ignore]


@kernel
def _vector_data(vector: int) -> int:
    """The address of a serial ``N_Vector``'s data."""
    return _word(_word(vector, CONTENT), SERIAL_DATA)


RHS_SIGNATURE = types.intc(types.double, types.voidptr, types.voidptr, types.voidptr)
JACOBIAN_SIGNATURE = types.intc(types.double, types.voidptr, types.voidptr, types.voidptr, types.voidptr,
                                types.voidptr, types.voidptr, types.voidptr)  # fmt: skip


def rhs_callback(time: float, y: Any, derivative: Any, user_data: Any) -> int:
    """CVODE's ``CVRhsFn``: the plant's right-hand side at ``time`` and ``y`` into ``derivative``."""
    slots = carray(user_data, (SLOTS,), np.int64)
    counts = carray(pointer_at(slots[S_COUNTS]), (COUNTS,), np.int64)
    counts[C_EVALUATIONS] += 1
    if counts[C_EVALUATIONS] > counts[C_LIMIT]:
        return UNRECOVERABLE
    size = slots[S_SIZE]
    right_hand_side_packed(
        carray(pointer_at(slots[S_WORK]), (WORK_ROWS, slots[S_POINTS]), np.float64),
        carray(pointer_at(_vector_data(address_of(derivative))), (size,), np.float64),
        carray(pointer_at(_vector_data(address_of(y))), (size,), np.float64),
        carray(pointer_at(slots[S_TORQUE]), (1,), np.float64)[0],
        carray(pointer_at(slots[S_INTEGERS]), (slots[S_INTEGERS_LENGTH],), np.intp),
        carray(pointer_at(slots[S_FLOATS]), (slots[S_FLOATS_LENGTH],), np.float64),
    )
    times = carray(pointer_at(slots[S_TIMES]), (2,), np.float64)
    if time != times[1]:
        times[0] = times[1]
        times[1] = time
        counts[C_TRIES] += 1
    return SUCCESS


def jacobian_callback(time: float, y: Any, _derivative: Any, matrix: Any, user_data: Any, _work1: Any,
                      _work2: Any, _work3: Any) -> int:  # fmt: skip
    """CVODE's ``CVLsJacFn``: ``d f / d y`` at ``y`` into its band matrix (zeroed by CVODE), through the dense
    matrix the kernel sums into, copied on the band as scikit-sundae's ``np2smat_band`` copies it."""
    slots = carray(user_data, (SLOTS,), np.int64)
    size = slots[S_SIZE]
    integers = carray(pointer_at(slots[S_INTEGERS]), (slots[S_INTEGERS_LENGTH],), np.intp)
    floats = carray(pointer_at(slots[S_JACOBIAN_FLOATS]), (slots[S_FLOATS_LENGTH],), np.float64)
    dense = carray(pointer_at(slots[S_DENSE]), (size * size,), np.float64)
    dense[:] = 0.0
    jacobian_entries(
        carray(pointer_at(_vector_data(address_of(y))), (size,), np.float64),
        carray(pointer_at(slots[S_TORQUE]), (1,), np.float64)[0],
        integer_part(integers, P_POSITIONS).reshape((-1, 2)), integer_part(integers, P_VELOCITIES).reshape((-1, 2)),
        integer_part(integers, P_COORDINATES), integer_part(integers, P_RATES), integer_part(integers, P_SCALARS),
        float_part(integers, floats, P_FLOATS), integer_part(integers, P_INTEGERS),
        float_part(integers, floats, P_INVERSE_MASSES), float_part(integers, floats, P_STIFFNESS),
        float_part(integers, floats, P_DAMPING), float_part(integers, floats, P_RIGGER_MU_MASSES),
        float_part(integers, floats, P_RIGGER_OFFSETS), dense,
        carray(pointer_at(slots[S_PLACES]), (size * size,), np.intp),
    )  # fmt: skip
    content = _word(address_of(matrix), CONTENT)
    ldim = _index(content, BAND_LDIM)
    stored_upper = _index(content, BAND_STORED_UPPER)
    band = carray(pointer_at(_word(content, BAND_DATA)), (size * ldim,), np.float64)
    lower, upper = slots[S_LOWER], slots[S_UPPER]
    for column in range(size):
        for row in range(max(0, column - upper), min(size, column + lower + 1)):
            band[column * ldim + row - column + stored_upper] = dense[row * size + column]
    return SUCCESS


@cache
def compiled_callbacks() -> tuple[Any, Any]:
    """:func:`rhs_callback` and :func:`jacobian_callback` as C functions (numba's ``cfunc``, their ``address``
    CVODE's), compiled (or loaded from the cache) at their first use, not on import: the prewarm clears the cache
    before it compiles (``lumped.prewarm``), and a run on another method never loads them."""
    return c_kernel(RHS_SIGNATURE)(rhs_callback), c_kernel(JACOBIAN_SIGNATURE)(jacobian_callback)


@dataclass
class CallbackData:
    """One plant's arrays for the callbacks, and :attr:`slots`, the user data CVODE hands them (kept alive here
    as long as the solver that holds its address)."""

    size: int
    work: FloatArray
    integers: NDArray[np.intp]
    floats: FloatArray
    jacobian_floats: FloatArray
    torque: FloatArray
    band: tuple[int, int]
    times: FloatArray = field(default_factory=lambda: np.zeros(2))
    counts: NDArray[np.int64] = field(default_factory=lambda: np.zeros(COUNTS, dtype=np.int64))
    slots: NDArray[np.int64] = field(init=False)
    _dense: FloatArray = field(init=False)
    _places: NDArray[np.intp] = field(init=False)

    def __post_init__(self) -> None:
        self._dense = np.zeros(self.size * self.size)
        self._places = np.arange(self.size * self.size, dtype=np.intp)
        self.counts[C_LIMIT] = np.iinfo(np.int64).max
        slots = np.zeros(SLOTS, dtype=np.int64)
        slots[S_SIZE] = self.size
        slots[S_WORK] = self.work.ctypes.data
        slots[S_POINTS] = self.work.shape[1]
        slots[S_INTEGERS] = self.integers.ctypes.data
        slots[S_INTEGERS_LENGTH] = self.integers.size
        slots[S_FLOATS] = self.floats.ctypes.data
        slots[S_FLOATS_LENGTH] = self.floats.size
        slots[S_JACOBIAN_FLOATS] = self.jacobian_floats.ctypes.data
        slots[S_TORQUE] = self.torque.ctypes.data
        slots[S_TIMES] = self.times.ctypes.data
        slots[S_COUNTS] = self.counts.ctypes.data
        slots[S_DENSE] = self._dense.ctypes.data
        slots[S_PLACES] = self._places.ctypes.data
        slots[S_LOWER], slots[S_UPPER] = self.band
        self.slots = slots

    @classmethod
    def of(cls, data: KernelData, size: int, torque: float, band: tuple[int, int], start: float) -> CallbackData:
        """The callbacks' data for the plant of ``data`` (``size`` components) with ``torque`` held, its
        Jacobian's ``band`` (lower, upper) and the leg starting at ``start``."""
        integers, floats = data.packed
        rhs_parts = [np.ravel(getattr(data, name)) for name in RHS_FLOAT_FIELDS]
        jacobian_parts = [np.ravel(getattr(data, name)) for name in JACOBIAN_FLOAT_FIELDS]
        if [part.size for part in rhs_parts] != [part.size for part in jacobian_parts]:
            raise ValueError("the Jacobian's float arrays do not pack as the right-hand side's")
        points = data.indices.positions.shape[0]
        return cls(
            size=size,
            work=np.empty((WORK_ROWS, points)),
            integers=integers,
            floats=floats,
            jacobian_floats=np.ascontiguousarray(np.concatenate(jacobian_parts), dtype=np.float64),
            torque=np.array([torque]),
            band=band,
            times=np.array([start, start]),
        )

    @property
    def rhs(self) -> int:
        return int(compiled_callbacks()[0].address)

    @property
    def jacobian(self) -> int:
        return int(compiled_callbacks()[1].address)

    @property
    def user_data(self) -> int:
        return int(self.slots.ctypes.data)

    @property
    def tries(self) -> int:
        return int(self.counts[C_TRIES])

    @property
    def evaluated_at(self) -> tuple[float, float]:
        return float(self.times[0]), float(self.times[1])

    @property
    def evaluations(self) -> int:
        return int(self.counts[C_EVALUATIONS])

    def limit_evaluations(self, limit: int) -> None:
        self.counts[C_LIMIT] = limit


def native_cvode(
    fun: RightHandSide,
    t0: float,
    y0: FloatArray,
    t_bound: float,
    *,
    data: KernelData,
    torque: float,
    method: CvodeMethod,
    evaluations: EvaluationMeter | None = None,
    band: tuple[int, int] | None = None,
    jac: Jacobian | None = None,
    into: InPlace | None = None,
    **options: Any,
) -> CvodeSolver:
    """CVODE on these callbacks (``CvodeSolver(native=...)``) as the driver constructs its solvers, where it has
    them: the band solver with the plant's Jacobian; otherwise scikit-sundae's on ``into`` (which the driver
    counts itself) and ``jac``."""
    if band is None or jac is None:
        return CvodeSolver(fun, t0, y0, t_bound, method=method, jac=jac, band=band, into=into, **options)
    callbacks = CallbackData.of(data, int(np.size(y0)), torque, band, float(t0))
    return CvodeSolver(fun, t0, y0, t_bound, method=method, jac=jac, band=band, native=callbacks,
                       evaluations=evaluations, **options)  # fmt: skip
