"""V7: a hanging lumped tether cut at its root (issue 27), through a real bag, judged by the report's evaluation:
the upper free chain's apogee against the rigid release rule, for its own centre of mass (to the gravity
gradient's stretch, 0.25 m) and for the rigid rod of the same material (to the lumping's O(1/N^2) besides)."""

from __future__ import annotations

from pathlib import Path

import pytest

from tether_ros.validation import beyond_cut
from tether_ros.validation.checks import Status
from tether_ros.validation.data import RunData
from tether_ros.validation.runs import run_all

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def test_the_upper_piece_of_a_hanging_lumped_tether_cut_at_its_root_rises_as_the_release_rule_says(
    tmp_path: Path,
) -> None:
    records = run_all(beyond_cut.v7_specs(SCENARIOS), tmp_path / "bags", 1)
    runs = {key: RunData(record) for key, record in records.items()}
    result = beyond_cut.evaluate_v7(runs, tmp_path / "figures")
    assert {check.quantity: check.status for check in result.checks} == {
        "released mass (kg)": Status.PASS,
        "upper piece: apogee above R (m)": Status.PASS,
        "upper piece: apogee above R (m), the rod": Status.PASS,
    }
    chain, rod = (check for check in result.checks if check.quantity.startswith("upper piece"))
    assert chain.ours is not None
    assert chain.ours == pytest.approx(7.0 * beyond_cut.chain_height()[0], rel=0.01)  # the 7 L rule, to first order
    assert chain.ours > rod.expected  # type: ignore[operator]  # the lumping's higher centre


def test_the_lumping_s_first_moment_exceeds_the_rod_s_by_an_eighth_of_a_segment_s_mass_times_its_length() -> None:
    height, mass = beyond_cut.chain_height()
    rest = beyond_cut.HALF_LENGTH_M / beyond_cut.SEGMENTS
    assert (height - beyond_cut.rod_height()) * mass == pytest.approx(beyond_cut.segment_mass() * rest / 8.0, rel=1e-9)
