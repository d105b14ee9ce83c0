"""SUNDIALS CVODE's C API, through ctypes on the libraries scikit-sundae bundles, with C callbacks.

:class:`NativeCvode` has the members of scikit-sundae's ``CVODE`` that :class:`~tether_ros.core.run.cvode.CvodeSolver`
uses (``init_step``, ``step``), and sets CVODE up as scikit-sundae does (the same library, the same calls and
options: its tolerances, band solver, ``max_nonlin_iters`` 3, ``max_conv_fails`` 10, ``min_step`` 0, ``max_order``
5 for BDF and 12 for Adams, a stop time set before and cleared after each call), so that a run through it is bit
for bit the run through scikit-sundae, on callbacks that compute the same numbers. The callbacks are C function
addresses (numba ``cfunc``) with their user data: CVODE then takes its steps without a return to Python.

SUNDIALS's error messages go to a handler of this module's, which keeps them (scikit-sundae prints them) in
scikit-sundae's format, for the failure's message.
"""

from __future__ import annotations

import ctypes
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any, Literal, Protocol

import numpy as np

from tether_ros.core.errors import CoreError
from tether_ros.core.records.arrays import FloatArray

LIBRARY_PARTS = ("core", "nvecserial", "sunmatrixband", "sunlinsolband", "cvode")
"""The bundled libraries, in the order of their dependencies (each loaded global for the next)."""

CV_ADAMS = 1
CV_BDF = 2
CV_NORMAL = 1
CV_ONE_STEP = 2
SUN_COMM_NULL = 0
MAX_NONLINEAR_ITERATIONS = 3
"""scikit-sundae's ``max_nonlin_iters`` by default (CVODE's own)."""
MAX_CONVERGENCE_FAILURES = 10
"""scikit-sundae's ``max_conv_fails`` by default (CVODE's own)."""
MAX_ORDERS = {"BDF": 5, "Adams": 12}
"""scikit-sundae's ``max_order`` by default, by method (CVODE's own)."""
METHODS = {"BDF": CV_BDF, "Adams": CV_ADAMS}

# SUNDIALS 7's structures, in bytes, as C callbacks read them: N_Vector and SUNMatrix start with their content's
# pointer; checked against the library's accessors when a problem is set up (check_layout).
# scikit-sundae's build has 32-bit indices (its SUNDIALS_INT_TYPE, "int").
CONTENT = 0
SERIAL_DATA = 8
"""``N_VectorContent_Serial``: sunindextype length, sunbooleantype own_data, sunrealtype* data."""
BAND_LDIM = 8
BAND_STORED_UPPER = 20
BAND_DATA = 24
"""``SUNMatrixContent_Band``: sunindextype M, N, ldim, mu, ml, s_mu, then sunrealtype* data."""

_pointer = ctypes.c_void_p
_real = ctypes.c_double
_index = ctypes.c_int32
"""``sunindextype`` (:data:`INDEX_TYPE`)."""
_ERROR_HANDLER = ctypes.CFUNCTYPE(None, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p, ctypes.c_char_p,
                                  ctypes.c_int, _pointer, _pointer)  # fmt: skip
"""``SUNErrHandlerFn``: line, function, file, message, code, user data, context."""


class NativeCvodeError(CoreError, RuntimeError):
    """A CVODE set-up call failed (the message names it and its flag), or the bundled libraries are missing."""


@cache
def library() -> ctypes.CDLL:
    """CVODE's library, with the libraries it needs loaded before it."""
    import sksundae  # the bundled libraries sit beside the package

    directory = Path(sksundae.__file__).resolve().parent.parent / "scikit_sundae.libs"
    loaded: ctypes.CDLL | None = None
    for part in LIBRARY_PARTS:
        found = sorted(directory.glob(f"libsundials_{part}-*.so*"))
        if not found:
            raise NativeCvodeError(f"SUNDIALS's {part} library is not in {directory}")
        loaded = ctypes.CDLL(str(found[0]), mode=ctypes.RTLD_GLOBAL)
    assert loaded is not None
    return loaded


def _function(name: str, result: Any, *arguments: Any) -> Any:
    function = getattr(library(), name)
    function.restype = result
    function.argtypes = list(arguments)
    return function


def _messages() -> dict[int, str]:
    from sksundae._cy_cvode import CVMESSAGES  # its messages, so that a failure reads as it does through it

    return dict(CVMESSAGES)


class NativeCallbacks(Protocol):
    """C callbacks for CVODE and their books: the addresses of a ``CVRhsFn``, a ``CVLsJacFn`` and the user data
    they take, and what the right-hand side saw (as :class:`~tether_ros.core.run.cvode.CvodeSolver` keeps)."""

    @property
    def rhs(self) -> int: ...

    @property
    def jacobian(self) -> int: ...

    @property
    def user_data(self) -> int: ...

    @property
    def tries(self) -> int:
        """The distinct times the right-hand side was evaluated at."""

    @property
    def evaluated_at(self) -> tuple[float, float]:
        """The last two of them."""

    @property
    def evaluations(self) -> int:
        """The right-hand side's calls (a refused one too)."""

    def limit_evaluations(self, limit: int) -> None:
        """Past ``limit`` calls, the right-hand side refuses (CVODE stops, ``CV_RHSFUNC_FAIL``)."""


@dataclass(frozen=True)
class StepResult:
    """What a CVODE call returned, as scikit-sundae's result has it."""

    status: int
    t: float
    y: FloatArray
    nfev: int
    njev: int

    @property
    def success(self) -> bool:
        return self.status >= 0

    @property
    def message(self) -> str:
        return _messages().get(self.status, f"CVODE returned flag {self.status}.")


class NativeCvode:
    """One CVODE problem on C callbacks (``rhs`` and ``jacobian``: addresses of ``CVRhsFn`` and ``CVLsJacFn``)
    with ``user_data`` (an address they are handed), its band solver of ``band`` (lower, upper)."""

    def __init__(self, rhs: int, jacobian: int, user_data: int, size: int, *, method: Literal["BDF", "Adams"],
                 rtol: float, atol: float | FloatArray, max_step: float, first_step: float, max_num_steps: int,
                 band: tuple[int, int]) -> None:  # fmt: skip
        self.size = size
        self.printed: list[str] = []
        """SUNDIALS's error messages since :meth:`take_printed`."""
        self._handler = _ERROR_HANDLER(self._error)
        context = _pointer()
        create = _function("SUNContext_Create", ctypes.c_int, ctypes.c_int, ctypes.POINTER(_pointer))
        self._check("SUNContext_Create", create(SUN_COMM_NULL, ctypes.byref(context)))
        self._context = context
        new_vector = _function("N_VNew_Serial", _pointer, _index, _pointer)
        self._data = _function("N_VGetArrayPointer", ctypes.POINTER(_real), _pointer)
        self._y = new_vector(size, context)
        self._atol = new_vector(size, context)
        self._mem = _function("CVodeCreate", _pointer, ctypes.c_int, _pointer)(METHODS[method], context)
        if not self._y or not self._mem:
            raise NativeCvodeError("CVODE's memory could not be allocated")
        self._user_data = user_data
        self._rhs = rhs
        self._jacobian = jacobian
        self._options = (method, rtol, atol, max_step, first_step, max_num_steps, band)
        self._matrix: int | None = None
        self._solver: int | None = None

    def state(self) -> FloatArray:
        """CVODE's state vector (a view of its own)."""
        return np.ctypeslib.as_array(self._data(self._y), (self.size,))

    def _check(self, name: str, flag: int) -> None:
        if flag < 0:
            raise NativeCvodeError(f"{name} failed with flag {flag}")

    def _call(self, name: str, *arguments: Any) -> None:
        types = [type(argument) if isinstance(argument, ctypes._SimpleCData) else _pointer for argument in arguments]
        self._check(name, _function(name, ctypes.c_int, _pointer, *types)(self._mem, *arguments))

    def _error(self, _line: int, function: bytes, _file: bytes, message: bytes, code: int, _user: Any,
               _context: Any) -> None:  # fmt: skip
        text = message.decode("utf-8").replace(", ,", ",").strip()
        self.printed.append(f"[{function.decode('utf-8')}, Error: {code}] {text}")

    def take_printed(self) -> str:
        printed = " ".join(" ".join(self.printed).split())
        self.printed.clear()
        return printed

    def _setup(self, t0: float) -> None:
        method, rtol, atol, max_step, first_step, max_num_steps, band = self._options
        self._call("CVodeSetUserData", _pointer(self._user_data))
        self._call("CVodeInit", _pointer(self._rhs), _real(t0), _pointer(self._y))
        if np.ndim(atol) == 0:
            self._call("CVodeSStolerances", _real(rtol), _real(float(atol)))
        else:
            np.ctypeslib.as_array(self._data(self._atol), (self.size,))[:] = atol
            self._call("CVodeSVtolerances", _real(rtol), _pointer(self._atol))
        lower, upper = band
        self._matrix = _function("SUNBandMatrix", _pointer, _index, _index, _index, _pointer)(
            self.size, upper, lower, self._context
        )
        self._solver = _function("SUNLinSol_Band", _pointer, _pointer, _pointer, _pointer)(
            self._y, self._matrix, self._context
        )
        if not self._matrix or not self._solver:
            raise NativeCvodeError("CVODE's band matrix or solver could not be allocated")
        self._call("CVodeSetLinearSolver", _pointer(self._solver), _pointer(self._matrix))
        self._call("CVodeSetJacFn", _pointer(self._jacobian))
        self._call("CVodeSetMaxNonlinIters", ctypes.c_int(MAX_NONLINEAR_ITERATIONS))
        self._call("CVodeSetMaxConvFails", ctypes.c_int(MAX_CONVERGENCE_FAILURES))
        _function("SUNContext_ClearErrHandlers", ctypes.c_int, _pointer)(self._context)
        _function("SUNContext_PushErrHandler", ctypes.c_int, _pointer, _ERROR_HANDLER, _pointer)(
            self._context, self._handler, None
        )
        self._call("CVodeSetInitStep", _real(first_step))
        self._call("CVodeSetMinStep", _real(0.0))
        self._call("CVodeSetMaxStep", _real(max_step))
        self._call("CVodeSetMaxOrd", ctypes.c_int(MAX_ORDERS[method]))
        self._call("CVodeSetMaxNumSteps", ctypes.c_long(max_num_steps))

    def _counts(self) -> tuple[int, int]:
        evaluations, jacobians = ctypes.c_long(), ctypes.c_long()
        self._call("CVodeGetNumRhsEvals", ctypes.byref(evaluations))
        self._call("CVodeGetNumJacEvals", ctypes.byref(jacobians))
        return evaluations.value, jacobians.value

    def init_step(self, t0: float, y0: FloatArray) -> StepResult:
        """scikit-sundae's ``init_step``: the problem set up at ``t0`` and ``y0``."""
        self.state()[:] = y0
        self._setup(t0)
        check_layout(self)
        return StepResult(0, t0, self.state().copy(), *self._counts())

    def step(self, time: float, method: Literal["normal", "onestep"], tstop: float | None) -> StepResult:
        """scikit-sundae's ``step``: one ``CVode`` call toward ``time``, ``tstop`` (if given) its stop time."""
        if tstop is not None:
            self._call("CVodeSetStopTime", _real(tstop))
        reached = _real()
        itask = CV_NORMAL if method == "normal" else CV_ONE_STEP
        flag = _function("CVode", ctypes.c_int, _pointer, _real, _pointer, ctypes.POINTER(_real), ctypes.c_int)(
            self._mem, time, self._y, ctypes.byref(reached), itask
        )
        result = StepResult(int(flag), reached.value, self.state().copy(), *self._counts())
        self._call("CVodeClearStopTime")
        return result

    def __del__(self) -> None:
        if getattr(self, "_mem", None):
            mem = _pointer(self._mem)
            _function("CVodeFree", None, ctypes.POINTER(_pointer))(ctypes.byref(mem))
        if getattr(self, "_solver", None):
            _function("SUNLinSolFree", ctypes.c_int, _pointer)(self._solver)
        if getattr(self, "_matrix", None):
            _function("SUNMatDestroy", None, _pointer)(self._matrix)
        for vector in (getattr(self, "_y", None), getattr(self, "_atol", None)):
            if vector:
                _function("N_VDestroy", None, _pointer)(vector)
        if getattr(self, "_context", None) is not None:
            _function("SUNContext_Free", ctypes.c_int, ctypes.POINTER(_pointer))(ctypes.byref(self._context))


def check_layout(cvode: NativeCvode) -> None:
    """The structure offsets C callbacks read (:data:`SERIAL_DATA`, ...) checked against this library's
    accessors, on ``cvode``'s own vector and matrix."""

    def word(address: int, offset: int) -> int:
        return ctypes.c_int64.from_address(address + offset).value

    def index(address: int, offset: int) -> int:
        return _index.from_address(address + offset).value

    vector = int(cvode._y)
    pointer = ctypes.cast(cvode._data(cvode._y), _pointer).value
    matrix = int(cvode._matrix or 0)
    content = word(matrix, CONTENT)
    band_data = _function("SUNBandMatrix_Data", _pointer, _pointer)(matrix)
    ldim = _function("SUNBandMatrix_LDim", _index, _pointer)(matrix)
    stored = _function("SUNBandMatrix_StoredUpperBandwidth", _index, _pointer)(matrix)
    if (word(word(vector, CONTENT), SERIAL_DATA) != pointer or word(content, BAND_DATA) != band_data
            or index(content, BAND_LDIM) != ldim or index(content, BAND_STORED_UPPER) != stored):  # fmt: skip
        raise NativeCvodeError("SUNDIALS's vector or band matrix is not laid out as the callbacks read it")
