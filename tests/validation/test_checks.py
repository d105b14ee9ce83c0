"""Checks and tolerances: what passes, what fails, and what is reported as not measured."""

from __future__ import annotations

import math

import pytest

from tether_ros.validation.checks import (
    Above,
    Absolute,
    AtMost,
    CaseResult,
    Check,
    Factor,
    Relative,
    Status,
    Tolerance,
    ToleranceError,
)


def check(ours: float | None, expected: float | None, tolerance: Tolerance) -> Check:
    return Check("quantity (unit)", "statement (source)", expected, ours, tolerance)


def test_a_relative_tolerance_accepts_its_bound_and_refuses_beyond_it() -> None:
    assert check(1.25, 1.0, Relative(0.25)).status is Status.PASS
    assert check(1.2501, 1.0, Relative(0.25)).status is Status.FAIL
    assert check(-1.1, -1.0, Relative(0.25)).status is Status.PASS


def test_a_factor_tolerance_needs_the_same_sign() -> None:
    assert check(-0.57, -0.4, Factor(2.0)).status is Status.PASS
    assert check(0.4, -0.4, Factor(2.0)).status is Status.FAIL
    assert check(1231.0, 10_000.0, Factor(2.0)).status is Status.FAIL


def test_bounds_without_an_expected_value() -> None:
    assert check(1e-14, None, AtMost(1e-9)).status is Status.PASS
    assert check(2e-9, None, AtMost(1e-9)).status is Status.FAIL
    assert check(0.0, None, Above(0.0)).status is Status.FAIL
    assert check(3e-6, None, Above(0.0)).status is Status.PASS


@pytest.mark.parametrize("ours", [None, math.nan, math.inf])
def test_a_missing_measurement_is_not_measured_rather_than_dropped(ours: float | None) -> None:
    assert check(ours, 1.0, Relative(0.1)).status is Status.NOT_MEASURED


def test_the_relative_difference_is_signed_and_absent_without_a_reference() -> None:
    assert check(1.576, 2.0, Relative(0.25)).relative_difference == pytest.approx(-0.212, rel=1e-12)
    assert check(-0.569, -0.4, Factor(2.0)).relative_difference == pytest.approx(-0.4225, rel=1e-12)
    assert check(1.0, None, AtMost(2.0)).relative_difference is None
    assert check(1.0, 0.0, Absolute(2.0)).relative_difference is None


def test_a_case_fails_with_one_failed_check_and_is_unmeasured_with_one_missing() -> None:
    tolerance = Relative(0.1)
    passing, failing, missing = check(1.0, 1.0, tolerance), check(2.0, 1.0, tolerance), check(None, 1.0, tolerance)
    assert CaseResult("S0", "t", "s", (passing, passing)).status is Status.PASS
    assert CaseResult("S0", "t", "s", (passing, failing)).status is Status.FAIL
    assert CaseResult("S0", "t", "s", (failing, missing)).status is Status.NOT_MEASURED
    assert CaseResult("S0", "t", "s", (passing, failing)).tolerances == ("10 % relative",)


def test_tolerances_refuse_unusable_parameters_by_name() -> None:
    with pytest.raises(ToleranceError, match="fraction"):
        Relative(-0.1)
    with pytest.raises(ToleranceError, match="factor"):
        Factor(1.0)
    with pytest.raises(ToleranceError, match="expected"):
        check(1.0, None, Relative(0.1)).status  # noqa: B018 - the property raises
