"""V6: TSS-1R's break as a rigid cut at the Shuttle end, through real bags, judged by the report's evaluation.

The case's cut is at the apogee of the Shuttle's flown orbit (the phase is assumed; the report says why); what is
checked here is what the case claims: every check passes, the other phases miss the flown apsides while keeping
the semi-major axis, and the trailing tether lowers the apogee against the single-body release.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from tether_ros.validation import beyond_break
from tether_ros.validation.checks import CaseResult, Status
from tether_ros.validation.data import RunData
from tether_ros.validation.runs import run_all

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
TRAILING_TETHER_LOWERS_APOGEE_KM = 10.0
"""The tether's 161.5 kg pulls the rod's centre 2.3 km below the satellite: about 7 x 2.3 = 16 km off the apogee."""
SHUTTLE_SPREAD_KM = 4.0
"""Half the Shuttle's flown apsis spread (299 - 291) / 2: what the phase adds to or takes from the cut's."""
SEMI_MAJOR_AXIS_KM = 0.5
"""The phase moves the released body's semi-major axis by second-order terms only (the cut's energy is the same)."""


V6Runs = tuple[dict[str, RunData], CaseResult, Path]
"""The case's runs, its result, and its figures' directory."""


@pytest.fixture(scope="module")
def v6(tmp_path_factory: pytest.TempPathFactory) -> V6Runs:
    root = tmp_path_factory.mktemp("v6")
    records = run_all(beyond_break.v6_specs(SCENARIOS), root / "bags", 2)
    runs = {key: RunData(record) for key, record in records.items()}
    return runs, beyond_break.evaluate_v6(runs, root / "figures"), root / "figures"


def test_tss1r_cut_at_the_shuttles_apogee_passes_every_check_of_the_flown_orbits(
    v6: V6Runs,
) -> None:
    _, result, figures = v6
    failing = [check.quantity for check in result.checks if check.status is not Status.PASS]
    assert failing == []
    assert len(result.checks) == 8
    assert result.outside
    assert (figures / "v6_tss1r.png").is_file()


def test_tss1r_the_other_phases_miss_the_flown_spread_by_the_shuttles_and_keep_the_semi_major_axis(
    v6: V6Runs,
) -> None:
    runs, _, _ = v6
    case = beyond_break.released_orbit(runs[beyond_break.CUT])
    perigee_phase = beyond_break.released_orbit(runs["v6_tss1r_cut_at_000deg"])
    assert case is not None
    assert perigee_phase is not None
    spread = [orbit[1] - orbit[0] for orbit in (case, perigee_phase)]
    # At perigee the Shuttle's spread adds to the cut's, at apogee it subtracts: 2 x 2 x 4 km between them.
    assert spread[1] - spread[0] == pytest.approx(4.0 * SHUTTLE_SPREAD_KM, abs=1.0)
    for key in ("v6_tss1r_cut_at_000deg", "v6_tss1r_cut_at_090deg", "v6_tss1r_cut_at_270deg"):
        orbit = beyond_break.released_orbit(runs[key])
        assert orbit is not None
        assert 0.5 * (orbit[0] + orbit[1]) == pytest.approx(0.5 * (case[0] + case[1]), abs=SEMI_MAJOR_AXIS_KM)
        assert max(abs(orbit[0] - 316.0), abs(orbit[1] - 413.0)) > beyond_break.QUOTED.bound


def test_tss1r_the_trailing_tether_lowers_the_apogee_against_the_satellite_alone(
    v6: V6Runs,
) -> None:
    runs, _, _ = v6
    cut = beyond_break.released_orbit(runs[beyond_break.CIRCULAR_CUT])
    alone = beyond_break.released_orbit(runs[beyond_break.RELEASE])
    assert cut is not None
    assert alone is not None
    assert alone[1] - cut[1] > TRAILING_TETHER_LOWERS_APOGEE_KM
    assert cut[2] == pytest.approx(518.0 + 19_695.0 * 8.2e-3, rel=1e-9)
    separation = beyond_break.separation_per_orbit_miles(runs[beyond_break.CUT])
    assert separation is not None
    # Hill's drift of a body 17.4 km up: 12 pi d per orbit (656 km, 408 miles); the press figure is 420.
    assert separation == pytest.approx(12.0 * 3.141592653589793 * 17.4e3 / 1609.344, rel=0.03)
