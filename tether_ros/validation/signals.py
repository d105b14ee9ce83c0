"""Small measurements on sampled time series: maxima, settling, swings, fitted accelerations.

Each returns None when the series is too short to show what is measured, so the report can say
"not measured" instead of inventing a value.
"""

from __future__ import annotations

import numpy as np

from tether_ros.validation.data import FloatArray


def maxima_times(time_s: FloatArray, values: FloatArray) -> FloatArray:
    """Times of the interior local maxima, each refined by the parabola through it and its neighbours."""
    inner = np.nonzero((values[1:-1] > values[:-2]) & (values[1:-1] >= values[2:]))[0] + 1
    left, centre, right = values[inner - 1], values[inner], values[inner + 1]
    curvature = left - 2.0 * centre + right
    shift = np.where(curvature != 0.0, 0.5 * (left - right) / np.where(curvature != 0.0, curvature, 1.0), 0.0)
    step = time_s[inner + 1] - time_s[inner]
    return np.asarray(time_s[inner] + shift * step, dtype=np.float64)


def mean_period(time_s: FloatArray, values: FloatArray) -> float | None:
    """s, the mean spacing of successive maxima; None with fewer than two."""
    times = maxima_times(time_s, values)
    return float(np.mean(np.diff(times))) if len(times) >= 2 else None


def settling_time(time_s: FloatArray, values: FloatArray, bound: float) -> float | None:
    """s, the first sample time from which ``|values| <= bound`` to the end; None if the end is outside."""
    outside = np.nonzero(np.abs(values) > bound)[0]
    if len(outside) == 0:
        return float(time_s[0])
    last = int(outside[-1])
    return float(time_s[last + 1]) if last + 1 < len(time_s) else None


def swing(values: FloatArray) -> float:
    """max - min."""
    return float(np.max(values) - np.min(values))


def smallest_increment(values: FloatArray) -> float | None:
    """The smallest difference between successive samples; None with fewer than two."""
    return float(np.min(np.diff(values))) if len(values) >= 2 else None


def fitted_acceleration(time_s: FloatArray, values: FloatArray) -> float | None:
    """Twice the quadratic coefficient of a least-squares parabola; None with fewer than four samples."""
    if len(values) < 4:
        return None
    return 2.0 * float(np.polyfit(time_s, values, 2)[0])


def extreme(values: FloatArray) -> float:
    """The sample of largest magnitude, with its sign."""
    return float(values[int(np.argmax(np.abs(values)))])
