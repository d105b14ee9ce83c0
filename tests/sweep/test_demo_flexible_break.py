"""The shipped sweep of the flexible demo breaking at its strength (sweeps/demo_flexible_break.yaml, issue 27):
it is the flexible Monte Carlo's draws (alpha's widened) on a line that breaks at its fibre's strength, and its
first case runs, here cut to the captures' first seconds, with its break columns and the fraction in summary.md.
"""

from __future__ import annotations

import copy
import itertools
from pathlib import Path
from typing import Any

import pandas as pd
import pytest

from tether_ros.core.lumped.spec import LumpedTether
from tether_ros.core.scenario.schema import read_yaml
from tether_ros.sweep.api import run_sweep
from tether_ros.sweep.cases import expand
from tether_ros.sweep.spec import load_sweep

from tests.sweep.helpers import REPOSITORY_ROOT, write_sweep

SWEEP = REPOSITORY_ROOT / "sweeps" / "demo_flexible_break.yaml"
MONTE_CARLO = REPOSITORY_ROOT / "sweeps" / "demo_flexible_monte_carlo.yaml"
FIBRE_STRENGTH_PA = 5.8e9
"""Zylon HM's fibre: twice the taper's 2.9 GPa."""
WIDENED = 40.0
"""The angle error's standard deviation over the demo's."""
SHORT_DURATION_S = 20.0
"""s: the captures' shock and its first waves, long before the throws."""
COMPARED = 5
"""Draws compared with the flexible Monte Carlo's."""


def test_the_sweep_breaks_the_line_at_its_fibre_strength_twice_the_taper_s() -> None:
    sweep = load_sweep(SWEEP)
    tether = sweep.base.tether
    assert isinstance(tether, LumpedTether)
    assert tether.taper is not None
    assert tether.breaking_stress == FIBRE_STRENGTH_PA == 2.0 * tether.taper.strength
    assert {"line_cut", "peak_stress"} <= set(sweep.spec.metrics)


def test_its_draws_are_the_flexible_monte_carlo_s_with_the_angle_error_widened() -> None:
    ours, theirs = load_sweep(SWEEP), load_sweep(MONTE_CARLO)
    assert ours.spec.seed == theirs.spec.seed
    assert [p.paths for p in ours.spec.parameters] == [p.paths for p in theirs.spec.parameters]
    assert ours.base.duration == theirs.base.duration  # the whole carry and the throws: the line may break late
    for mine, demo in itertools.islice(zip(expand(ours), expand(theirs), strict=True), COMPARED):
        assert mine.values["dv"] == demo.values["dv"]
        assert mine.values["release_time"] == demo.values["release_time"]
        assert mine.values["alpha"] == pytest.approx(WIDENED * demo.values["alpha"], rel=1e-12)


def _shortened_copy(directory: Path) -> Path:
    document: dict[str, Any] = read_yaml(SWEEP.read_text(encoding="utf-8"), str(SWEEP))
    shortened = copy.deepcopy(document)
    shortened["base"] = str((SWEEP.parent / document["base"]).resolve())
    shortened["overrides"]["duration"] = SHORT_DURATION_S
    return write_sweep(directory, shortened, "demo_flexible_break.yaml")


def test_its_first_case_runs_and_reports_its_peak_stress_and_the_fraction_broken(
    tmp_path: Path, dask_client: Any
) -> None:
    sweep = load_sweep(_shortened_copy(tmp_path))
    outcome = run_sweep(sweep, tmp_path / "out", client=dask_client, samples=1, progress=False, plots=False)
    (row,) = pd.read_parquet(outcome.table).to_dict("records")
    assert row["status"] == "completed", row["error"]
    assert 0.0 < row["peak_stress_ratio"] <= 1.0
    assert row["peak_stress"] == pytest.approx(row["peak_stress_ratio"] * FIBRE_STRENGTH_PA, rel=1e-15)
    assert 0.0 < row["peak_stress_time"] <= SHORT_DURATION_S
    assert row["line_broke"] == (row["peak_stress_ratio"] == 1.0)
    broken = int(row["line_broke"])
    summary = outcome.summary.read_text(encoding="utf-8")
    assert f"| `line_broke` | 1 | {broken} | {broken:.1%} |" in summary
    assert f"- the line breaks at its fibre's strength (5.8 GPa): {broken} of 1 completed cases" in summary
