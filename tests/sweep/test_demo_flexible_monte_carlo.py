"""The shipped flexible Monte Carlo, its first 2 cases on a shortened run: its columns and summary are there
and physical.

The spec is the shipped file with two changes (a test copy): the duration cut to :data:`SHORT_DURATION_S`
by its overrides, and the release timing's mean moved from 7,856 s to :data:`EARLY_THROW_S`, within it (a
few rotations after the captures, near an alignment with end 1 down: P2 is thrown up). Everything else (the
base, the capture errors, the rigid twin and its shift, the metrics, the fractions) is the shipped file's.
"""

from __future__ import annotations

import copy
import math
import re
from pathlib import Path
from typing import Any

import pandas as pd
import pytest

from tether_ros.core.scenario.schema import read_yaml
from tether_ros.sweep.api import run_sweep
from tether_ros.sweep.spec import load_sweep

from tests.sweep.helpers import REPOSITORY_ROOT, write_sweep

SWEEP = REPOSITORY_ROOT / "sweeps" / "demo_flexible_monte_carlo.yaml"
SHORT_DURATION_S = 60.0
EARLY_THROW_S = 41.0
"""s: about one and a half rotations after the captures at t = 0 (0.2308 rad/s), end 1 down, end 2 (P2) up."""
CASES = 2
EARTH_RADIUS_M = 6.371e6
INITIAL_PERIGEE_M = 6.728e6
"""The tether's centre of mass's perigee at the captures: P2, thrown up from its top, rises above it."""
FAR_M = 1.0e10
"""Far beyond any bound orbit here: 26 times the Moon's distance."""
P2 = "throw.end2"
FRACTION_LINE = re.compile(r"- (?P<name>.+): (?P<inside>\d+) of (?P<of>\d+) cases with a result \((?P<share>[\d.]+)%\)")


def _shortened_copy(directory: Path) -> Path:
    document: dict[str, Any] = read_yaml(SWEEP.read_text(encoding="utf-8"), str(SWEEP))
    shortened = copy.deepcopy(document)
    shortened["base"] = str((SWEEP.parent / document["base"]).resolve())
    shortened["overrides"]["duration"] = SHORT_DURATION_S
    (release,) = [parameter for parameter in shortened["parameters"] if parameter["name"] == "release_time"]
    release["normal"]["mean"] = EARLY_THROW_S
    return write_sweep(directory, shortened, "demo_flexible_monte_carlo.yaml")


@pytest.fixture(scope="module")
def finished(tmp_path_factory: pytest.TempPathFactory, dask_client: Any) -> tuple[pd.DataFrame, str, Any]:
    directory = tmp_path_factory.mktemp("flexible_monte_carlo")
    sweep = load_sweep(_shortened_copy(directory))
    outcome = run_sweep(sweep, directory / "out", client=dask_client, samples=CASES, progress=False, plots=False)
    table = pd.read_parquet(outcome.table)
    return table, outcome.summary.read_text(encoding="utf-8"), sweep


def test_both_cases_complete_with_the_flexible_and_the_rigid_orbits_of_p2(finished: tuple[Any, str, Any]) -> None:
    table, _, _ = finished
    assert len(table) == CASES
    assert list(table["status"]) == ["completed"] * CASES, list(table["error"])
    for prefix in ("released", "rigid_released"):
        for element in ("perigee_radius", "apogee_radius", "c3", "escape"):
            assert f"{prefix}[{P2}].{element}" in table
    for column in ("dv", "alpha", "release_time", "energy_balance", "ended_early", "com_after[catch].apogee_radius"):
        assert column in table
    assert not table["ended_early"].any()


@pytest.mark.parametrize("prefix", ["released", "rigid_released"])
def test_p2_s_orbit_is_physical_on_either_line(finished: tuple[Any, str, Any], prefix: str) -> None:
    table, _, _ = finished
    for _, row in table.iterrows():
        perigee, apogee = row[f"{prefix}[{P2}].perigee_radius"], row[f"{prefix}[{P2}].apogee_radius"]
        assert 0.0 < perigee < FAR_M
        if row[f"{prefix}[{P2}].escape"]:
            assert row[f"{prefix}[{P2}].c3"] >= 0.0
        else:
            assert row[f"{prefix}[{P2}].c3"] < 0.0
            assert max(perigee, EARTH_RADIUS_M, INITIAL_PERIGEE_M) <= apogee < FAR_M


def test_the_stretched_line_and_the_rigid_twin_throw_p2_differently(finished: tuple[Any, str, Any]) -> None:
    table, _, _ = finished
    flexible, rigid = table[f"released[{P2}].c3"], table[f"rigid_released[{P2}].c3"]
    assert all(math.isfinite(value) for value in [*flexible, *rigid])
    assert all(abs(f - r) > 1e-6 * abs(r) for f, r in zip(flexible, rigid, strict=True))


def test_the_summary_s_fractions_are_the_rows_in_the_moon_s_band(finished: tuple[Any, str, Any]) -> None:
    table, summary, sweep = finished
    found = {match["name"]: match for match in FRACTION_LINE.finditer(summary)}
    assert len(sweep.spec.fractions) == 2
    for fraction in sweep.spec.fractions:
        line = found[fraction.name]
        values = table[fraction.column].astype(float)
        inside = int(((values >= fraction.min) & (values <= fraction.max)).sum())
        assert int(line["inside"]) == inside
        assert int(line["of"]) == CASES
        assert 0.0 <= float(line["share"]) / 100 <= 1.0
        assert float(line["share"]) == pytest.approx(100 * inside / CASES, abs=0.05)


def test_the_summary_has_p2_s_apogee_on_both_lines(finished: tuple[Any, str, Any]) -> None:
    _, summary, _ = finished
    for column in (f"released[{P2}].apogee_radius", f"rigid_released[{P2}].apogee_radius"):
        assert re.search(rf"\| `{re.escape(column)}` \| m \| {CASES} \|", summary), column
