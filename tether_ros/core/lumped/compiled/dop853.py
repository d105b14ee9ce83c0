"""scipy's DOP853 on the lumped model's compiled kernels: a step is one numba call, not a hundred microseconds of
numpy and twelve right-hand sides called from Python (issue 25).

:class:`CompiledDop853` has the members of scipy's ``OdeSolver`` the integration driver uses (its ``Solver``)
and takes scipy's constructor arguments, plus the right-hand side's held torque and arrays and the driver's
evaluation meter. The arithmetic is scipy's, in :mod:`~tether_ros.core.lumped.compiled.dop853_kernels`.

The first evaluation, at the state the solver starts from, goes through ``fun`` (the driver's right-hand side):
the driver counts it and refuses a non-finite derivative there with the components named. Every other
evaluation happens inside numba; each call returns how many it made, and the solver hands the count to the
meter, which raises once the control step's budget is spent (a step that rejects forever is cut off inside
the call at the evaluations the meter had left).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from typing import Any

import numpy as np
from scipy.integrate import OdeSolver

from tether_ros.core.lumped.compiled import dop853_kernels as kernels
from tether_ros.core.records.arrays import FloatArray

RightHandSide = Callable[[float, FloatArray], FloatArray]
EvaluationMeter = Callable[[int], int]
"""Counts the evaluations made (raising once a budget is spent) and returns how many are left."""

UNMETERED = 2**62
"""The evaluations a step may make without a meter (the tests' standalone solvers)."""
SMALLEST_RTOL = 100 * float(np.finfo(float).eps)
"""scipy's floor on ``rtol``."""


class CompiledDop853:
    """scipy's ``DOP853(fun, t0, y0, t_bound, ...)`` with the stages computed by the compiled right-hand side
    ``right_hand_side(y, torque, *kernel_arrays)``, which must be ``fun``'s (the controls held)."""

    def __init__(
        self,
        fun: RightHandSide,
        t0: float,
        y0: FloatArray,
        t_bound: float,
        *,
        torque: float,
        kernel_arrays: tuple[Any, ...],
        evaluations: EvaluationMeter | None = None,
        max_step: float = math.inf,
        rtol: float = 1e-3,
        atol: float | FloatArray = 1e-6,
        first_step: float | None = None,
    ) -> None:
        self._torque = float(torque)
        self._arrays = kernel_arrays
        self._meter = evaluations
        self.t = float(t0)
        self.y: FloatArray = np.array(y0, dtype=np.float64)
        self.n = self.y.size
        self.t_bound = float(t_bound)
        self.t_old: float | None = None
        self.direction = float(np.sign(self.t_bound - self.t)) if self.t_bound != self.t else 1.0
        self.status = "running"
        self.nfev = 0
        self.njev = 0
        self.nlu = 0
        if max_step <= 0:
            raise ValueError("`max_step` must be positive.")
        self.max_step = float(max_step)
        if rtol < SMALLEST_RTOL:
            warnings.warn(f"`rtol` is too small; setting `rtol = {SMALLEST_RTOL}`.", stacklevel=2)
            rtol = SMALLEST_RTOL
        self.rtol = float(rtol)
        tolerance = np.asarray(atol, dtype=np.float64)
        if tolerance.ndim > 0 and tolerance.shape != (self.n,):
            raise ValueError("`atol` has wrong shape.")
        if np.any(tolerance < 0):
            raise ValueError("`atol` must be positive.")
        self.atol: FloatArray = np.array(np.broadcast_to(tolerance, (self.n,)))  # always the kernels' one type
        self.nfev += 1
        self.f: FloatArray = np.array(fun(self.t, self.y), dtype=np.float64)
        self.h_abs = self._first_step(first_step)
        self.K: FloatArray = np.empty((kernels.EXTENDED_STAGES, self.n))
        self.y_old: FloatArray | None = None
        self.h_previous = 0.0

    def _first_step(self, first_step: float | None) -> float:
        interval = abs(self.t_bound - self.t)
        if first_step is not None:
            if first_step <= 0:
                raise ValueError("`first_step` must be positive.")
            if first_step > interval:
                raise ValueError("`first_step` exceeds bounds.")
            return float(first_step)
        if self.n == 0:
            return math.inf
        if interval == 0.0:
            return 0.0
        size = kernels.initial_step(self.y, self.f, interval, self.direction, self.max_step, self.rtol, self.atol,
                                    self._torque, self._arrays)  # fmt: skip
        self._spend(1)
        return float(size)

    def _left(self) -> int:
        return UNMETERED if self._meter is None else self._meter(0)

    def _spend(self, count: int) -> None:
        self.nfev += count
        if self._meter is not None:
            self._meter(count)

    @property
    def step_size(self) -> float | None:
        """s, the last step's length (None before the first), as scipy's."""
        return None if self.t_old is None else abs(self.t - self.t_old)

    def step(self) -> str | None:
        """One natural step toward ``t_bound``; scipy's message if it failed, else None."""
        if self.status != "running":
            raise RuntimeError("Attempt to step on a failed or finished solver.")
        if self.n == 0 or self.t == self.t_bound:
            self.t_old, self.t = self.t, self.t_bound
            self.status = "finished"
            return None
        outcome, t_new, y_new, h, h_abs, count = kernels.step(
            self.t, self.y, self.f, self.h_abs, self.t_bound, self.direction, self.max_step, self.rtol, self.atol,
            self.K, self._left(), self._torque, self._arrays,
        )  # fmt: skip
        self._spend(int(count))
        if outcome != kernels.ACCEPTED:  # TOO_SMALL (SPENT has raised in the meter)
            self.status = "failed"
            return str(OdeSolver.TOO_SMALL_STEP)
        self.h_previous = float(h)
        self.h_abs = float(h_abs)
        self.t_old, self.y_old = self.t, self.y
        self.t, self.y = float(t_new), y_new
        self.f = self.K[kernels.STAGES].copy()
        if self.direction * (self.t - self.t_bound) >= 0:
            self.status = "finished"
        return None

    def dense_output(self) -> Callable[[float], FloatArray]:
        """The seventh-order interpolant over the last step (three more evaluations), as scipy's."""
        if self.t_old is None or self.y_old is None:
            raise RuntimeError("Dense output is available after a successful step was made.")
        if self.n == 0 or self.t == self.t_old:
            value = self.y
            return lambda _time: value
        polynomial = kernels.dense_polynomial(self.K, self.t_old, self.h_previous, self.y_old, self.y, self.f,
                                              self._torque, self._arrays)  # fmt: skip
        self._spend(kernels.EXTENDED_STAGES - kernels.STAGES - 1)
        return Dop853Interpolant(self.t_old, self.t, self.y_old, polynomial)


class Dop853Interpolant:
    """scipy's ``Dop853DenseOutput`` over ``[t_old, t]``, evaluated by a compiled kernel."""

    def __init__(self, t_old: float, t: float, y_old: FloatArray, polynomial: FloatArray) -> None:
        self.t_old = t_old
        self.t = t
        self._h = t - t_old
        self._y_old = y_old
        self._polynomial = polynomial

    def __call__(self, time: float) -> FloatArray:
        value: FloatArray = kernels.dense_value(self._polynomial, self.t_old, self._h, self._y_old, float(time))
        return value
