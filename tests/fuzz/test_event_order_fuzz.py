"""Generated schedules of timed cuts, releases, losses and captures on one tether: what the schedule makes
impossible is refused at load, naming the event (exit 2 at the command line), so a schedule that loads runs
to its end without an event refused mid-run (exit 1, which a load-time check should have spared)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from hypothesis import given
from hypothesis import strategies as st

from tether_ros.core.run.loop import RunStatus
from tether_ros.core.scenario.schema import ScenarioError, parse_scenario, read_yaml
from tether_ros.runner.headless import run_headless

from tests.fuzz.profiles import examples

TSS1R_CUT = Path(__file__).resolve().parents[2] / "scenarios" / "v6_tss1r_cut.yaml"
DURATION_S = 40.0
TIMES_S = (0.0, 10.0, 20.0, 40.0, 50.0)
"""On the 10 s step grid; the last is after the run's end (never applied)."""

ats = st.one_of(st.sampled_from([0.0, 1e-20, 0.5]), st.floats(0.0, 1.0, exclude_max=True, allow_nan=False))
"""The root, a cut within rounding of it (nothing left either), the middle, and anything in [0, 1)."""
fractions = st.floats(0.05, 1.0, allow_nan=False)


def _event(kind: str, end: int, time: float, number: int, data: st.DataObject) -> dict[str, Any]:
    event: dict[str, Any] = {"id": f"e{number}", "kind": kind, "end": end, "trigger": "time", "time": time}
    if kind == "sever":
        event["at"] = data.draw(ats)
    elif kind == "capture":
        event.update(mass=data.draw(st.floats(1.0, 500.0)), velocity={"mode": "ideal"},
                     add_mass=data.draw(st.booleans()))  # fmt: skip
    else:
        event["fraction"] = data.draw(fractions)
    return event


@examples(25, 500)
@given(st.data())
def test_a_timed_schedule_is_refused_at_load_naming_an_event_or_runs_without_a_refusal(data: st.DataObject) -> None:
    count = data.draw(st.integers(1, 4))
    events = [
        _event(
            data.draw(st.sampled_from(["sever", "sever", "release", "loss", "capture"])),
            data.draw(st.sampled_from([1, 2])),
            data.draw(st.sampled_from(TIMES_S)),
            number,
            data,
        )
        for number in range(count)
    ]
    document = read_yaml(TSS1R_CUT.read_text(encoding="utf-8"))
    document.update(duration=DURATION_S, events=events, axial_drive=data.draw(st.booleans()))
    try:
        scenario = parse_scenario(document, "case.yaml")
    except ScenarioError as error:
        refusal = str(error)
    else:
        summary = run_headless(scenario, None)
        assert summary.status is RunStatus.COMPLETED, (events, summary.stop_reason)
        return
    assert "case.yaml: events[e" in refusal, refusal


F8_CUT = Path(__file__).resolve().parents[2] / "scenarios" / "f8_spinning_cut.yaml"
LUMPED_SEGMENTS = 3
"""Per sub-span: a cut below 1/3 of what is left breaks the root segment."""
LUMPED_DURATION_S = 0.2
LUMPED_TIMES_S = (0.0, 0.05, 0.1, 0.2, 0.3)
"""On the 0.01 s step grid; the last is after the run's end (never applied)."""
lumped_ats = st.one_of(
    st.sampled_from([0.0, 0.1, 1.0 / 3.0, 0.5, 0.9]), st.floats(0.0, 1.0, exclude_max=True, allow_nan=False)
)
"""The root, a root segment's cut, the step to the second segment, the middle, the tip segment, anything."""


@examples(15, 300)
@given(st.data())
def test_a_timed_schedule_on_the_lumped_tether_is_refused_at_load_naming_an_event_or_runs_without_a_refusal(
    data: st.DataObject,
) -> None:
    """The lumped model cuts whole segments (an ``at`` below 1/n of what is left is a root cut, after which the
    end takes no event): the load's replay follows its rule (its ``cut_rule``), not the rigid line's."""
    count = data.draw(st.integers(1, 4))
    events = []
    for number in range(count):
        kind = data.draw(st.sampled_from(["sever", "sever", "release", "loss", "capture"]))
        event = _event(
            kind, data.draw(st.sampled_from([1, 2])), data.draw(st.sampled_from(LUMPED_TIMES_S)), number, data
        )
        if kind == "sever":
            event["at"] = data.draw(lumped_ats)
        events.append(event)
    document = read_yaml(F8_CUT.read_text(encoding="utf-8"))
    document["tether"]["segments"] = LUMPED_SEGMENTS
    document.update(duration=LUMPED_DURATION_S, events=events)
    try:
        scenario = parse_scenario(document, "case.yaml")
    except ScenarioError as error:
        refusal = str(error)
    else:
        summary = run_headless(scenario, None)
        assert summary.status is RunStatus.COMPLETED, (events, summary.stop_reason)
        return
    assert "case.yaml: events[e" in refusal, refusal
