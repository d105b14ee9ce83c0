"""Measurements on sampled series: periods, settling, fitted accelerations."""

from __future__ import annotations

import numpy as np
import pytest

from tether_ros.validation.signals import fitted_acceleration, maxima_times, mean_period, settling_time


def test_the_period_of_a_coarsely_sampled_sine_is_found_to_far_below_a_sample() -> None:
    time_s = np.arange(0.0, 10_000.0, 5.0, dtype=np.float64)
    period = 3274.9
    values = 0.01 * np.cos(2.0 * np.pi * time_s / period + 0.3)
    assert mean_period(time_s, values) == pytest.approx(period, rel=1e-4)


def test_a_series_with_one_maximum_has_no_period() -> None:
    time_s = np.linspace(0.0, 1.0, 11)
    assert len(maxima_times(time_s, -((time_s - 0.5) ** 2))) == 1
    assert mean_period(time_s, -((time_s - 0.5) ** 2)) is None


def test_settling_is_the_first_sample_from_which_the_series_stays_inside() -> None:
    time_s = np.arange(6, dtype=np.float64)
    assert settling_time(time_s, np.array([5.0, 2.0, 0.5, 1.5, 0.2, 0.1]), 1.0) == 4.0
    assert settling_time(time_s, np.full(6, 0.5), 1.0) == 0.0
    assert settling_time(time_s, np.array([0.0, 0.0, 0.0, 0.0, 0.0, 2.0]), 1.0) is None


def test_the_fitted_acceleration_of_a_parabola_is_exact() -> None:
    time_s = np.linspace(0.0, 200.0, 201)
    assert fitted_acceleration(time_s, 3.0 + 0.5 * 2.03 * time_s**2) == pytest.approx(2.03, rel=1e-9)
    assert fitted_acceleration(time_s[:3], time_s[:3]) is None
