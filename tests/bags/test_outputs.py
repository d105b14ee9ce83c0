"""Export, figures and comparisons of bags."""

from __future__ import annotations

import importlib.util
from pathlib import Path
from typing import Any

import pandas as pd
import pytest

from tether_ros.analysis.export import CSV, PARQUET, ExportFormatError, export_bag
from tether_ros.analysis.plots import CUT_FIGURE, FIGURES, SHAPE_FIGURES, plot_bag
from tether_ros.bags.compare import InvalidToleranceError, NonNumericFieldError, Tolerance, compare_bags
from tether_ros.bags.metadata import read_metadata

from tests.bags.helpers import copy_bag

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
Z_PERTURBATION_M = 1e-3


def test_export_writes_one_csv_per_topic_with_every_message(tmp_path: Path, synthetic_bag: Path) -> None:
    result = export_bag(synthetic_bag, tmp_path / "csv", formats=[CSV])
    metadata = read_metadata(synthetic_bag)
    assert len(result.files) == len(metadata.topics)
    for topic in metadata.topics:
        frame = pd.read_csv(tmp_path / "csv" / f"{topic.name.strip('/').replace('/', '_')}.csv")
        assert len(frame) == topic.message_count, topic.name
    state = pd.read_csv(tmp_path / "csv" / "tether_state.csv")
    assert {"time_s", "r", "com_position.x", "end2_velocity.y"} <= set(state.columns)
    assert "markers.length" in pd.read_csv(tmp_path / "csv" / "tether_markers.csv").columns


def test_export_writes_parquet_when_pyarrow_is_installed(tmp_path: Path, synthetic_bag: Path) -> None:
    if importlib.util.find_spec("pyarrow") is None:
        with pytest.raises(ExportFormatError, match="pyarrow"):
            export_bag(synthetic_bag, tmp_path, formats=[PARQUET])
        return
    export_bag(synthetic_bag, tmp_path, topics=["/tether/state"], formats=[PARQUET])
    frame = pd.read_parquet(tmp_path / "tether_state.parquet")
    assert len(frame) == read_metadata(synthetic_bag).topic("/tether/state").message_count  # type: ignore[union-attr]


def test_export_rejects_an_unknown_format(tmp_path: Path, synthetic_bag: Path) -> None:
    with pytest.raises(ExportFormatError, match="xlsx"):
        export_bag(synthetic_bag, tmp_path, formats=["xlsx"])


def test_plot_writes_every_standard_figure(tmp_path: Path, any_bag: Path, synthetic_bag: Path) -> None:
    result = plot_bag(any_bag, tmp_path)
    if any_bag == synthetic_bag:  # it has every topic; a reference run may lack some
        assert result.skipped == {}
    rigid = sorted(name for name in FIGURES if name not in SHAPE_FIGURES and name != CUT_FIGURE)
    assert sorted([p.stem for p in result.written] + list(result.skipped)) == rigid, "a rigid run has no shape, no cut"
    for path in result.written:
        assert path.read_bytes()[:8] == PNG_SIGNATURE


def test_a_figure_without_its_topic_is_skipped_with_the_reason(tmp_path: Path, synthetic_bag: Path) -> None:
    bag = copy_bag(synthetic_bag, tmp_path / "no_commands", keep=lambda topic, _: topic != "/tether/command")
    result = plot_bag(bag, tmp_path / "figures")
    assert set(result.skipped) == {"commands"}
    assert "/tether/command" in result.skipped["commands"]


def test_a_bag_compared_with_itself_passes(any_bag: Path) -> None:
    comparison = compare_bags(any_bag, any_bag)
    assert comparison.passed
    assert comparison.matched == read_metadata(any_bag).topic("/tether/state").message_count  # type: ignore[union-attr]
    assert all(f.max_abs == 0 for f in comparison.fields)


def _perturb_z(topic: str, message: Any) -> Any:
    if topic == "/tether/state":
        message.z += Z_PERTURBATION_M
    return message


def test_a_perturbed_copy_fails_on_the_perturbed_field_only(tmp_path: Path, synthetic_bag: Path) -> None:
    perturbed = copy_bag(synthetic_bag, tmp_path / "perturbed", change=_perturb_z)
    comparison = compare_bags(synthetic_bag, perturbed)
    assert not comparison.passed
    failed = {f.field: f for f in comparison.fields if not f.passed}
    assert set(failed) == {"z"}
    assert failed["z"].max_abs == pytest.approx(Z_PERTURBATION_M, rel=1e-6)
    assert failed["z"].failures == comparison.matched


def test_a_tolerance_above_the_perturbation_passes(tmp_path: Path, synthetic_bag: Path) -> None:
    perturbed = copy_bag(synthetic_bag, tmp_path / "perturbed", change=_perturb_z)
    assert compare_bags(synthetic_bag, perturbed, fields=["z"], tolerance=Tolerance(absolute=2e-3)).passed
    assert not compare_bags(synthetic_bag, perturbed, fields=["z"], tolerance=Tolerance(absolute=5e-4)).passed


def test_missing_samples_fail_the_comparison(tmp_path: Path, synthetic_bag: Path) -> None:
    shorter = copy_bag(synthetic_bag, tmp_path / "shorter", keep=lambda _, t: t < 100 * 1_000_000_000)
    comparison = compare_bags(synthetic_bag, shorter, fields=["r"])
    assert comparison.only_in_a > 0
    assert comparison.only_in_b == 0
    assert all(f.passed for f in comparison.fields)
    assert not comparison.passed


def test_orbit_samples_are_matched_body_by_body(synthetic_bag: Path) -> None:
    comparison = compare_bags(synthetic_bag, synthetic_bag, topic="/tether/orbit")
    assert comparison.passed
    assert comparison.matched == read_metadata(synthetic_bag).topic("/tether/orbit").message_count  # type: ignore[union-attr]


def test_comparing_a_text_field_is_refused(synthetic_bag: Path) -> None:
    with pytest.raises(NonNumericFieldError, match="mode"):
        compare_bags(synthetic_bag, synthetic_bag, topic="/tether/command", fields=["mode"])


def test_a_negative_tolerance_is_refused() -> None:
    with pytest.raises(InvalidToleranceError, match="relative"):
        Tolerance(relative=-1.0)
