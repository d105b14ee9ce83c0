"""The shipped capture_break sweep (issue 27's "How we will know"): a sweep over the capture's speed error tells
the fraction of cases whose line breaks at its strength, each case's break decided independently: by its
largest segment stress over a run of the same case that does not break (``break_at_strength`` off) against the
line's strength.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from tether_ros.core.lumped.plant import LumpedPlant
from tether_ros.core.lumped.spec import LumpedTether
from tether_ros.core.records.controls import Controls
from tether_ros.core.run.breaking import STRENGTH_BREAK_ID
from tether_ros.core.run.build import build_run
from tether_ros.core.run.loop import Run, RunStatus
from tether_ros.core.scenario.schema import Scenario
from tether_ros.sweep.api import run_sweep
from tether_ros.sweep.cases import case_scenario, expand
from tether_ros.sweep.spec import load_sweep

from tests.sweep.helpers import REPOSITORY_ROOT

SWEEP = REPOSITORY_ROOT / "sweeps" / "capture_break.yaml"
SAMPLED = 1e-3
"""Of the strength: how far the largest stress at the control steps may fall below the peak between them
(measured 7.4e-5 at 0.01 s against 0.001 s); a case this close to its strength is not decided by it."""


def _unbreakable(scenario: Scenario) -> Scenario:
    tether = scenario.tether
    assert isinstance(tether, LumpedTether)
    unbreakable = tether.model_copy(update={"break_at_strength": False, "strength": None})
    return scenario.model_copy(update={"tether": unbreakable})


def _peak_stress(scenario: Scenario) -> tuple[float, float]:
    """Pa, the largest tension over cross-section of any segment at any control step, and its time (s)."""
    run = Run(build_run(scenario, "unbreakable.yaml"))
    peak, when = 0.0, 0.0
    while run.status is RunStatus.RUNNING:
        run.advance(Controls())
        plant = run.plant
        assert isinstance(plant, LumpedPlant)
        attached = plant.chain.attached_segments
        stress = float(np.max(plant.point_sums(run.state).tensions[attached] / plant.chain.segment_areas[attached]))
        if stress > peak:
            peak, when = stress, run.state.time
    assert run.status is RunStatus.COMPLETED
    return peak, when


def test_the_sweep_reports_as_broken_exactly_the_cases_whose_stress_reaches_the_strength(
    tmp_path: Path, dask_client: Any
) -> None:
    sweep = load_sweep(SWEEP)
    tether = sweep.base.tether
    assert isinstance(tether, LumpedTether)
    strength = tether.settings().breaking_stress
    assert strength is not None
    expected: dict[float, bool] = {}
    peak_times: dict[float, float] = {}
    for case in expand(sweep):
        peak, when = _peak_stress(_unbreakable(case_scenario(sweep, case)))
        assert abs(peak / strength - 1.0) > SAMPLED, f"dv = {case.values['dv']}: too close to the strength to tell"
        expected[case.values["dv"]] = peak > strength
        peak_times[case.values["dv"]] = when
    assert any(expected.values())  # the sweep shows both
    assert not all(expected.values())
    outcome = run_sweep(sweep, tmp_path / "out", client=dask_client, progress=False, plots=False)
    table = pd.read_parquet(outcome.table).set_index("dv")
    assert (table["status"] == "completed").all()
    assert {dv: bool(table.loc[dv, "line_broke"]) for dv in expected} == expected
    assert table["line_cut"].astype(bool).equals(table["line_broke"].astype(bool))  # the sweep schedules no cut
    broken = [dv for dv, breaks in expected.items() if breaks]
    for dv in broken:  # the break comes no later than the unbroken run's peak, when the stress first reaches it
        assert 0.0 < table.loc[dv, "first_cut_time"] <= peak_times[dv]
        assert np.isfinite(table.loc[dv, f"released[{STRENGTH_BREAK_ID}.end1].perigee_radius"])
    assert table.loc[[dv for dv in expected if not expected[dv]], "first_cut_time"].isna().all()
    summary = (tmp_path / "out" / "summary.md").read_text(encoding="utf-8")
    share = len(broken) / len(expected)
    assert f"| `line_broke` | {len(expected)} | {len(broken)} | {share:.1%} |" in summary
