"""The ``peak_stress`` metric: how near a case's line came to breaking, its largest segment stress over the
strength it breaks at, as the run's strength watch saw it (issue 27: a sweep whose cases do not break still
says by how much).

The cases are the flexible demo's first seconds (its captures' shock, undamped) with the line breaking at its
fibre's strength, which it does not reach. The expected values come from the runs themselves: the peak is the
threshold of the break, so the same case with a strength a little below the peak stress breaks, no later than
the peak's instant, and with a strength a little above it does not.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from tether_ros import topics
from tether_ros.core.lumped.plant import LumpedPlant
from tether_ros.core.records.controls import Controls
from tether_ros.core.run.build import build_run
from tether_ros.core.run.loop import Run, RunStatus
from tether_ros.core.scenario.schema import Scenario, parse_scenario, read_yaml
from tether_ros.runner.headless import run_headless
from tether_ros.runner.message_log import MessageLog
from tether_ros.sweep.errors import SweepError
from tether_ros.sweep.metrics import FinishedRun, Row, extract, metric_topics
from tether_ros.sweep.spec import load_sweep

from tests.sweep.helpers import REPOSITORY_ROOT, write_sweep

DEMO_FLEXIBLE = REPOSITORY_ROOT / "scenarios" / "demo_flexible.yaml"
DURATION_S = 20.0
"""s: the captures' shock and its first waves (l / c = 1.075 s a crossing)."""
FIBRE_STRENGTH_PA = 5.8e9
"""Zylon HM's fibre (the taper is sized at half of it)."""
THRESHOLD = 1e-6
"""Of the peak stress: the strengths either side of it that must and must not break the line (the peak is kept
to rounding; the runs are the same to the bit until the break)."""
METRICS = ["peak_stress", "line_cut"]


def _case(strength_pa: float) -> Scenario:
    document: dict[str, Any] = read_yaml(DEMO_FLEXIBLE.read_text(encoding="utf-8"), str(DEMO_FLEXIBLE))
    document["duration"] = DURATION_S
    document["tether"].update({"break_at_strength": True, "strength": strength_pa})
    return parse_scenario(document, "demo_flexible_short.yaml")


def _metrics(scenario: Scenario) -> Row:
    """The case's metrics as a sweep's task computes them: from its run kept in memory."""
    log = MessageLog([topic for topic in topics.ALL_TOPICS if topic.name in metric_topics(METRICS)])
    summary = run_headless(scenario, None, log=log)
    assert summary.status.value == "completed"
    return extract(FinishedRun.from_log(scenario, summary, log), METRICS)


@pytest.fixture(scope="module")
def intact() -> Row:
    return _metrics(_case(FIBRE_STRENGTH_PA))


def _largest_stress_at_the_control_steps(scenario: Scenario) -> float:
    """Pa, the largest tension over cross-section of any segment at the run's control steps."""
    run = Run(build_run(scenario, "demo_flexible_short.yaml"))
    largest = 0.0
    while run.status is RunStatus.RUNNING:
        run.advance(Controls())
        plant = run.plant
        assert isinstance(plant, LumpedPlant)
        attached = plant.chain.attached_segments
        tensions = plant.point_sums(run.state).tensions[attached]
        largest = max(largest, float(np.max(tensions / plant.chain.segment_areas[attached])))
    return largest


def test_a_line_that_does_not_break_reports_its_peak_stress_below_its_strength(intact: Row) -> None:
    assert intact["line_broke"] is False
    ratio, stress, when = intact["peak_stress_ratio"], intact["peak_stress"], intact["peak_stress_time"]
    assert isinstance(ratio, float)
    assert isinstance(stress, float)
    assert isinstance(when, float)
    assert 0.0 < ratio < 1.0
    assert stress == pytest.approx(ratio * FIBRE_STRENGTH_PA, rel=1e-15)
    assert 0.0 < when < DURATION_S
    # the solver's steps see at least what the control steps do: the largest stress there is a lower bound
    assert stress >= _largest_stress_at_the_control_steps(_case(FIBRE_STRENGTH_PA)) * (1.0 - 1e-12)


def test_the_same_case_breaks_at_a_strength_just_below_its_peak_stress_and_not_just_above(intact: Row) -> None:
    peak, when = float(intact["peak_stress"]), float(intact["peak_stress_time"])
    above = _metrics(_case(peak * (1.0 + THRESHOLD)))
    assert above["line_broke"] is False
    assert float(above["peak_stress_ratio"]) == pytest.approx(1.0 / (1.0 + THRESHOLD), rel=1e-9)
    broken = _metrics(_case(peak * (1.0 - THRESHOLD)))
    assert broken["line_broke"] is True
    assert 0.0 < float(broken["first_cut_time"]) <= when  # the stress reaches the lower strength first
    # a line that breaks reaches its strength, and no more: its peak is the strength, at the first break
    assert (broken["peak_stress_ratio"], broken["peak_stress_time"]) == (1.0, broken["first_cut_time"])


def test_a_sweep_asking_for_peak_stress_of_a_line_that_cannot_break_is_refused(tmp_path: Any) -> None:
    sweep = {
        "name": "no_break",
        "base": str(DEMO_FLEXIBLE),
        "overrides": {"duration": DURATION_S},
        "parameters": [{"path": "events[catch_p2].velocity.dv", "name": "dv", "values": [0.0]}],
        "metrics": ["peak_stress"],
    }
    with pytest.raises(SweepError, match=r"metrics: peak_stress .* tether\.break_at_strength: true"):
        load_sweep(write_sweep(tmp_path, sweep))


def test_a_line_that_does_not_break_at_its_strength_has_no_peak_stress_columns() -> None:
    document: dict[str, Any] = read_yaml(DEMO_FLEXIBLE.read_text(encoding="utf-8"), str(DEMO_FLEXIBLE))
    document["duration"] = 5.0
    assert _metrics(parse_scenario(document, "demo_flexible_short.yaml")) == {"line_cut": False, "line_broke": False}
