"""scipy's DOP853 step, initial step and dense output, compiled, calling the compiled right-hand side in place.

Each function is scipy's (``scipy/integrate/_ivp/rk.py``, ``common.py``) operation by operation, with scipy's
own coefficients (``scipy.integrate.DOP853``'s tables): its stages, its error norm (the fifth- and third-order
estimates blended as Hairer's code does), its step-size control (SAFETY, MIN_FACTOR, MAX_FACTOR, the exponent
-1/8, no growth after a rejection), its clipping to ``max_step``, to the bound and to ten spacings of ``t``,
``select_initial_step`` and the seventh-order dense output. The only difference is the order of the sums:
scipy forms the stages' combinations and the error estimates with BLAS dot products, these sum stage by stage,
so the two agree to rounding (``tests/core/lumped/test_compiled_dop853.py`` states by how much), not to the bit.

The right-hand side is the lumped model's (:func:`~tether_ros.core.lumped.compiled.rhs.right_hand_side`) with
the plant's arrays passed as one tuple, ``kernel``; it is autonomous (the controls are held over a leg), so the
stages' times are not needed. Every evaluation is counted; a step stops once the count passes ``limit`` (the
driver's evaluation budget), where scipy's would go on rejecting.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy.integrate import DOP853

from tether_ros.core.lumped.compiled.arithmetic import kernel
from tether_ros.core.lumped.compiled.rhs import WORK_ROWS, right_hand_side, right_hand_side_into
from tether_ros.core.records.arrays import FloatArray

SAFETY = 0.9
MIN_FACTOR = 0.2
MAX_FACTOR = 10.0
"""scipy's step-size control (``rk.py``)."""
ERROR_ORDER = DOP853.error_estimator_order
"""7: the error is proportional to ``h ** 8``."""
ERROR_EXPONENT = -1.0 / (ERROR_ORDER + 1)
STAGES = DOP853.n_stages
"""12: the stages of a step; the thirteenth row of the stages is the derivative at the step's end."""
EXTENDED_STAGES = STAGES + 1 + DOP853.A_EXTRA.shape[0]
"""16: with the dense output's three extra stages."""
INTERPOLATOR_POWER = 3 + DOP853.D.shape[0]
"""7: the rows of the dense output's polynomial."""

STAGE_A = np.zeros((EXTENDED_STAGES, EXTENDED_STAGES))
STAGE_A[:STAGES, :STAGES] = DOP853.A
STAGE_A[STAGES + 1 :] = DOP853.A_EXTRA
B = np.ascontiguousarray(DOP853.B, dtype=np.float64)
E3 = np.ascontiguousarray(DOP853.E3, dtype=np.float64)
E5 = np.ascontiguousarray(DOP853.E5, dtype=np.float64)
D = np.ascontiguousarray(DOP853.D, dtype=np.float64)

ACCEPTED = 0
"""A step's outcome: accepted."""
TOO_SMALL = 1
"""No step: the step size fell below ten spacings of ``t`` (scipy's TOO_SMALL_STEP)."""
SPENT = 2
"""No step: the evaluations passed the limit."""


@kernel
def _norm(x: FloatArray) -> float:
    """scipy's RMS norm, ``np.linalg.norm(x) / sqrt(n)``."""
    total = 0.0
    for value in x:
        total += value * value
    norm: float = math.sqrt(total) / x.shape[0] ** 0.5
    return norm


@kernel
def _weigh(stages: FloatArray, count: int, weights: FloatArray, total: FloatArray) -> None:
    """``total = stages[:count].T @ weights[:count]``, each component summed in the stages' order (stage by stage
    over the whole vector, so that the loop over components vectorises)."""
    total[:] = 0.0
    for stage in range(count):
        weight = weights[stage]
        for item in range(total.shape[0]):
            total[item] += stages[stage, item] * weight


@kernel
def _weighted(stages: FloatArray, count: int, weights: FloatArray) -> FloatArray:
    """:func:`_weigh` into a new vector."""
    total = np.empty(stages.shape[1])
    _weigh(stages, count, weights, total)
    return total


@kernel
def _combine(stages: FloatArray, row: int, y: FloatArray, h: float, point: FloatArray) -> FloatArray:
    """``point = y + (K[:row].T @ A[row, :row]) * h``: the state a stage is evaluated at."""
    _weigh(stages, row, STAGE_A[row], point)
    for item in range(point.shape[0]):
        point[item] = y[item] + point[item] * h
    return point


@kernel
def initial_step(y0: FloatArray, f0: FloatArray, interval: float, direction: float, max_step: float, rtol: float,
                 atol: FloatArray, torque: float, kernel_arrays: Any) -> float:  # fmt: skip
    """scipy's ``select_initial_step`` for DOP853 (one evaluation; ``interval`` > 0, ``y0`` not empty)."""
    scale = atol + np.abs(y0) * rtol
    d0 = _norm(y0 / scale)
    d1 = _norm(f0 / scale)
    h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
    h0 = min(h0, interval)
    f1 = right_hand_side(y0 + h0 * direction * f0, torque, *kernel_arrays)
    d2 = _norm((f1 - f0) / scale) / h0
    quiet = d1 <= 1e-15 and d2 <= 1e-15
    h1 = max(1e-6, h0 * 1e-3) if quiet else (0.01 / max(d1, d2)) ** (1.0 / (ERROR_ORDER + 1))
    return min(100.0 * h0, h1, interval, max_step)


@kernel
def step(t: float, y: FloatArray, f: FloatArray, h_abs: float, t_bound: float, direction: float, max_step: float,
         rtol: float, atol: FloatArray, stages: FloatArray, limit: int, torque: float, kernel_arrays: Any
         ) -> tuple[int, float, FloatArray, float, float, int]:  # fmt: skip
    """scipy's ``RungeKutta._step_impl`` from ``t``: (outcome, t_new, y_new, h, next h_abs, evaluations).

    ``stages`` (16 rows) holds the accepted step's stages afterwards, its thirteenth row ``f`` at ``t_new``.
    """
    n = y.shape[0]
    min_step = 10.0 * abs(np.nextafter(t, direction * np.inf) - t)
    if h_abs > max_step:
        h_abs = max_step
    elif h_abs < min_step:
        h_abs = min_step
    rejected = False
    evaluations = 0
    point = np.empty(n)
    work = np.empty((WORK_ROWS, kernel_arrays[0].shape[0]))
    while True:
        if h_abs < min_step:
            return TOO_SMALL, t, y, 0.0, h_abs, evaluations
        if evaluations > limit:
            return SPENT, t, y, 0.0, h_abs, evaluations
        h = h_abs * direction
        t_new = t + h
        if direction * (t_new - t_bound) > 0:
            t_new = t_bound
        h = t_new - t
        h_abs = abs(h)

        stages[0] = f
        for row in range(1, STAGES):
            right_hand_side_into(work, stages[row], _combine(stages, row, y, h, point), torque, *kernel_arrays)
        y_new = y + h * _weighted(stages, STAGES, B)
        right_hand_side_into(work, stages[STAGES], y_new, torque, *kernel_arrays)
        evaluations += STAGES

        scale = atol + np.maximum(np.abs(y), np.abs(y_new)) * rtol
        error5 = _weighted(stages, STAGES + 1, E5) / scale
        error3 = _weighted(stages, STAGES + 1, E3) / scale
        squares5 = 0.0
        squares3 = 0.0
        for item in range(n):
            squares5 += error5[item] * error5[item]
            squares3 += error3[item] * error3[item]
        norm5 = math.sqrt(squares5) ** 2  # np.linalg.norm(err5) ** 2, as scipy squares it
        norm3 = math.sqrt(squares3) ** 2
        exact = norm5 == 0.0 and norm3 == 0.0
        error_norm = 0.0 if exact else abs(h) * norm5 / math.sqrt((norm5 + 0.01 * norm3) * n)

        if error_norm < 1.0:
            if error_norm == 0.0:
                factor = MAX_FACTOR
            else:
                factor = SAFETY * error_norm**ERROR_EXPONENT
                factor = factor if factor < MAX_FACTOR else MAX_FACTOR  # min(MAX_FACTOR, factor), NaN as Python's
            if rejected:
                factor = factor if factor < 1.0 else 1.0
            return ACCEPTED, t_new, y_new, h, h_abs * factor, evaluations
        factor = SAFETY * error_norm**ERROR_EXPONENT
        h_abs *= factor if factor > MIN_FACTOR else MIN_FACTOR  # max(MIN_FACTOR, factor), NaN as Python's
        rejected = True


@kernel
def dense_polynomial(stages: FloatArray, t_old: float, h: float, y_old: FloatArray, y: FloatArray, f: FloatArray,
                     torque: float, kernel_arrays: Any) -> FloatArray:  # fmt: skip
    """scipy's ``DOP853._dense_output_impl``: the three extra stages into ``stages``, then the polynomial."""
    point = np.empty(y.shape[0])
    work = np.empty((WORK_ROWS, kernel_arrays[0].shape[0]))
    for row in range(STAGES + 1, EXTENDED_STAGES):
        right_hand_side_into(work, stages[row], _combine(stages, row, y_old, h, point), torque, *kernel_arrays)
    polynomial = np.empty((INTERPOLATOR_POWER, y.shape[0]))
    delta = y - y_old
    f_old = stages[0]
    polynomial[0] = delta
    polynomial[1] = h * f_old - delta
    polynomial[2] = 2 * delta - h * (f + f_old)
    for row in range(INTERPOLATOR_POWER - 3):
        polynomial[3 + row] = h * _weighted(stages, EXTENDED_STAGES, D[row])
    return polynomial


@kernel
def dense_value(polynomial: FloatArray, t_old: float, h: float, y_old: FloatArray, time: float) -> FloatArray:
    """scipy's ``Dop853DenseOutput`` at ``time``."""
    x = (time - t_old) / h
    value = np.zeros_like(y_old)
    for index in range(INTERPOLATOR_POWER):
        value += polynomial[INTERPOLATOR_POWER - 1 - index]
        if index % 2 == 0:
            value *= x
        else:
            value *= 1 - x
    value += y_old
    return value
