"""The table of event kinds and the plants' one entry point: typed events, one kind a group, refusals early."""

from __future__ import annotations

from pathlib import Path

import pytest

from tether_ros.core.enumerations import EVENT_KINDS
from tether_ros.core.errors import EventRefusedError
from tether_ros.core.lumped import events as lumped_events
from tether_ros.core.physics.event_specs import EVENT_KIND_TABLE, Capture, EventKind, PayloadEvent, Release, handler_of
from tether_ros.core.physics.velocities import IdealCapture
from tether_ros.core.run.build import build_run
from tether_ros.core.scenario.schema import ScenarioError, load_scenario
from tether_ros.core.scenario.sections import Event

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
KEYS: dict[str, dict[str, object]] = {
    "capture": {"mass": 10.0, "velocity": {"mode": "ideal"}},
    "loss": {"mass": 1.0},
    "release": {"fraction": 1.0},
    "sever": {"at": 0.5},
}
"""The keys each kind needs, for a scenario event of every kind."""


def test_the_table_lists_every_kind_in_the_order_of_its_code() -> None:
    assert tuple(EVENT_KIND_TABLE) == EVENT_KINDS
    assert [spec.code for spec in EVENT_KIND_TABLE.values()] == list(EventKind)
    assert [spec.code.name.lower() for spec in EVENT_KIND_TABLE.values()] == list(EVENT_KINDS)


@pytest.mark.parametrize("kind", EVENT_KINDS)
def test_a_scenario_event_becomes_the_typed_event_of_its_kind_carrying_its_code(kind: str) -> None:
    event = Event.model_validate({"id": "e", "kind": kind, "end": 2, **KEYS[kind]})
    core = event.core()
    assert type(core) is EVENT_KIND_TABLE[event.kind].event
    assert core.kind is EVENT_KIND_TABLE[event.kind].code
    assert core.end == 2


def test_the_rigid_and_the_lumped_model_apply_every_kind() -> None:
    rigid = build_run(load_scenario(SCENARIOS / "s7_capture_ideal.yaml")).plant
    lumped = build_run(load_scenario(SCENARIOS / "f6_capture_shock.yaml")).plant
    assert rigid.event_kinds == EVENT_KINDS
    assert lumped.event_kinds == EVENT_KINDS


def test_a_plant_without_an_impulse_for_a_kind_refuses_it_naming_the_event_and_the_model() -> None:
    with pytest.raises(
        EventRefusedError, match=r"the toy model cannot apply the capture event 'catch' \(only loss, release\)"
    ):
        handler_of({Release: "release"}, [Capture(1, 10.0, IdealCapture())], "catch", "toy")


def test_a_group_that_mixes_kinds_is_refused_before_any_impulse() -> None:
    events: list[PayloadEvent] = [Capture(1, 10.0, IdealCapture()), Release(2, fraction=1.0)]
    with pytest.raises(EventRefusedError, match=r"group 'g' mixes capture and release events"):
        handler_of({Capture: "capture", Release: "release"}, events, "g", "rigid")
    with pytest.raises(EventRefusedError, match=r"group 'g' mixes loss and release events"):
        handler_of(
            {Release: "release"}, [Release(1, mass=1.0, kind=EventKind.LOSS), Release(2, mass=1.0)], "g", "rigid"
        )


def test_a_scenario_with_an_event_its_model_cannot_apply_is_refused_when_its_run_is_built(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Refused at load naming the event and the model, not when its trigger comes mid-run."""
    monkeypatch.delitem(lumped_events.LUMPED_EVENTS, Capture)
    scenario = load_scenario(SCENARIOS / "f6_capture_shock.yaml")
    first = next(event for event in scenario.events if event.kind == "capture")
    with pytest.raises(ScenarioError) as refused:
        build_run(scenario, "f6.yaml")
    assert str(refused.value) == (
        f"f6.yaml: events[{first.id}].kind: the lumped model cannot apply a capture event (it applies loss, release, "
        "sever)"
    )


def test_a_lumped_scenario_with_a_sever_builds_its_run() -> None:
    """The lumped model's cut (a free chain, issue 27) is applied like the rigid one's, no longer refused."""
    scenario = load_scenario(SCENARIOS / "f6_capture_shock.yaml")
    cut = Event.model_validate({"id": "cut", "kind": "sever", "end": 1, "at": 0.5, "time": 1.0})
    assert [group.id for group in build_run(scenario.model_copy(update={"events": [cut]}), "f6.yaml").events] == ["cut"]
