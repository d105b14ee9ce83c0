"""Events the schedule already makes impossible are refused before the run, naming the event and why.

Issue 23 item 19: a loss of more than an end holds, a release before any capture, a second release of one
end, two releases of one end at one instant and a capture onto a held payload without ``add_mass`` ran
until their trigger and ended with exit 1. Where the order is known before the run (time triggers, and
within a group) the core's own rules are replayed on the end bodies at load.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pytest
import yaml

from tether_ros.cli.main import main
from tether_ros.core.scenario.schema import ScenarioError, parse_scenario, read_yaml

SCENARIOS_DIR = Path(__file__).resolve().parents[2] / "scenarios"
EXIT_USAGE = 2


def _document(
    name: str, events: Sequence[dict[str, Any]] | None = None, extra: Sequence[dict[str, Any]] = ()
) -> dict[str, Any]:
    """Scenario ``name``'s document with its events replaced by ``events`` (if given), then ``extra`` appended."""
    document: dict[str, Any] = read_yaml((SCENARIOS_DIR / f"{name}.yaml").read_text(encoding="utf-8"))
    if events is not None:
        document["events"] = list(events)
    document["events"] = [*document.get("events", []), *extra]
    return document


def _refusal(document: dict[str, Any]) -> str:
    with pytest.raises(ScenarioError) as refusal:
        parse_scenario(document, "case.yaml")
    return str(refusal.value)


def _loss(event_id: str, end: int, time: float, **keys: Any) -> dict[str, Any]:
    return {"id": event_id, "kind": "loss", "end": end, "trigger": "time", "time": time, **keys}


def _release(event_id: str, end: int, time: float, **keys: Any) -> dict[str, Any]:
    return {"id": event_id, "kind": "release", "end": end, "trigger": "time", "time": time, **keys}


def _capture(event_id: str, end: int, time: float, **keys: Any) -> dict[str, Any]:
    return {"id": event_id, "kind": "capture", "end": end, "trigger": "time", "time": time, "mass": 100.0,
            "velocity": {"mode": "ideal"}, **keys}  # fmt: skip


def test_a_loss_of_more_than_the_end_holds_is_refused_naming_it() -> None:
    message = _refusal(_document("s6_loss_circular_50", [_loss("too_much", 2, 10.0, mass=1500.0)]))
    assert "case.yaml: events[too_much]: at t = 10.0 s: 1500.0 kg is more than the 1000.0 kg at end 2" in message


def test_a_release_before_any_capture_is_refused_naming_it() -> None:
    early = _release("early", 1, 0.0, fraction=1.0)
    message = _refusal(_document("s7_capture_ideal", [early, *_document("s7_capture_ideal")["events"]]))
    assert "case.yaml: events[early]: at t = 0.0 s: end 1 holds no payload to lose" in message


def test_a_release_at_the_instant_of_a_capture_listed_after_it_is_refused_since_the_list_orders_them() -> None:
    capture_later = [_release("throw", 2, 50.0, fraction=1.0), _capture("catch", 2, 50.0)]
    assert "events[throw]: at t = 50.0 s: end 2 holds no payload" in _refusal(
        _document("s7_capture_ideal", capture_later)
    )


def test_a_second_release_of_one_end_is_refused_naming_the_second() -> None:
    message = _refusal(_document("s10_hanging_release", extra=[_release("again", 1, 100.0, fraction=1.0)]))
    assert "case.yaml: events[again]: at t = 100.0 s: end 1 holds no payload to lose" in message


@pytest.mark.parametrize("trigger", ["time", "perigee"])
def test_two_releases_of_one_end_in_one_group_are_refused_whatever_the_trigger(trigger: str) -> None:
    pair = [_loss(f"half_{n}", 2, 10.0, fraction=0.5, group="both", trigger=trigger) for n in (1, 2)]
    message = _refusal(_document("s6_loss_circular_50", pair))
    assert "case.yaml: events[half_2]: group 'both': one group acts twice on the same end: [2, 2]" in message


def test_a_capture_onto_a_held_payload_without_add_mass_is_refused_and_with_it_accepted() -> None:
    onto = _capture("onto", 1, 10.0)
    message = _refusal(_document("s6_loss_circular_50", extra=[onto]))
    assert "case.yaml: events[onto]: at t = 10.0 s: end 1 already holds a 1000.0 kg payload; set add_mass" in message
    parse_scenario(_document("s6_loss_circular_50", extra=[{**onto, "add_mass": True}]), "case.yaml")


def test_a_release_after_a_capture_at_an_unknown_instant_is_not_refused() -> None:
    """A perigee-triggered capture may come before the timed release: the order is not known before the run."""
    events = [{**_capture("catch", 1, 0.0), "trigger": "perigee"}, _release("throw", 1, 5000.0, fraction=1.0)]
    parse_scenario(_document("s7_capture_ideal", events), "case.yaml")


def test_an_impossible_event_after_the_run_s_end_is_not_refused() -> None:
    """It never comes: the run ends first (s10 lasts 6000 s)."""
    parse_scenario(_document("s10_hanging_release", extra=[_release("never", 1, 7000.0, fraction=1.0)]), "case.yaml")


def test_the_order_follows_the_times_not_the_list() -> None:
    """The capture is listed after the release but comes first: nothing is impossible."""
    events = [_release("throw", 1, 100.0, fraction=1.0), _capture("catch", 1, 50.0)]
    parse_scenario(_document("s7_capture_ideal", events), "case.yaml")


def test_an_impossible_order_ends_the_cli_with_exit_2_before_any_bag(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "case.yaml"
    document = _document("s10_hanging_release", extra=[_release("again", 1, 100.0, fraction=1.0)])
    path.write_text(yaml.safe_dump(document, sort_keys=False), encoding="utf-8")
    bag = tmp_path / "bag"
    status = main(["sim", str(path), "--headless", "--quiet", "-o", str(bag)])
    err = capsys.readouterr().err
    assert status == EXIT_USAGE, err
    assert f"{path}: events[again]: at t = 100.0 s: end 1 holds no payload to lose" in err
    assert "Traceback" not in err
    assert not bag.exists()


def _sever(event_id: str, end: int, time: float, at: float, **keys: Any) -> dict[str, Any]:
    return {"id": event_id, "kind": "sever", "end": end, "trigger": "time", "time": time, "at": at, **keys}


def test_a_second_sever_of_an_end_cut_at_its_root_is_refused_at_load_naming_it() -> None:
    """v6_tss1r_cut cuts end 1's sub-span at its root at t = 0: nothing of it is left to cut again."""
    message = _refusal(_document("v6_tss1r_cut", extra=[_sever("again", 1, 100.0, 0.5)]))
    assert (
        "case.yaml: events[again]: at t = 100.0 s: nothing lies beyond the cut of end 1's sub-span "
        "(its sub-span and body left with 'break')"
    ) in message


def test_a_second_sever_after_a_cut_within_rounding_of_the_root_is_refused_at_load_as_the_run_would() -> None:
    """At u = 1e-20 the cut falls on the facility's coordinate to the last bit: nothing of the sub-span is left,
    as the run finds (before, the load took it, reckoning 2e-16 m left, and the run refused it with exit 1)."""
    events = [_sever("first", 1, 0.0, 1e-20), _sever("second", 1, 10.0, 0.5)]
    message = _refusal({**_document("v6_tss1r_cut", events), "duration": 40.0})
    assert "case.yaml: events[second]: at t = 10.0 s: nothing lies beyond the cut of end 1's sub-span" in message


def test_a_second_sever_of_an_end_cut_beyond_its_root_is_taken() -> None:
    """A cut at u = 0.5 leaves half the sub-span at the facility: cutting that again cuts off a bare piece of line."""
    events = [_sever("first", 1, 0.0, 0.5), _sever("second", 1, 100.0, 0.5)]
    parse_scenario(_document("v6_tss1r_cut", events), "case.yaml")


@pytest.mark.parametrize("trigger", ["time", "perigee"])
def test_cuts_of_both_roots_in_one_group_are_refused_at_load_whatever_the_trigger(trigger: str) -> None:
    pair = [_sever(f"root_{end}", end, 0.0, 0.0, group="both", trigger=trigger) for end in (1, 2)]
    message = _refusal(_document("v6_tss1r_cut", pair))
    assert "case.yaml: events[root_2]: group 'both': the cuts leave no tether" in message


def test_a_cut_of_the_other_root_after_one_root_was_cut_is_refused_at_load() -> None:
    message = _refusal(_document("v6_tss1r_cut", extra=[_sever("other", 2, 100.0, 0.0)]))
    assert "case.yaml: events[other]: at t = 100.0 s: the cuts leave no tether" in message


def test_a_release_of_an_end_after_its_sever_is_refused_saying_its_body_left_with_the_cut() -> None:
    message = _refusal(_document("v6_tss1r_cut", extra=[_release("throw", 1, 100.0, fraction=1.0)]))
    assert (
        "case.yaml: events[throw]: at t = 100.0 s: end 1 holds no payload to lose (its body left with 'break')"
    ) in message


def test_a_sever_of_an_end_after_its_payload_was_released_is_taken() -> None:
    """The bare line is cut: what lies beyond is tether alone."""
    events = [_release("throw", 1, 0.0, fraction=1.0), _sever("cut", 1, 100.0, 0.5)]
    parse_scenario(_document("v6_tss1r_cut", events), "case.yaml")


def test_a_sever_with_the_axial_drive_is_refused_at_load_and_after_the_run_s_end_is_not() -> None:
    document = {**_document("v6_tss1r_cut"), "axial_drive": True}
    message = _refusal(document)
    assert "case.yaml: events[break]: a sever needs the facility held on the tether (no axial drive)" in message
    parse_scenario({**document, "events": [_sever("never", 1, 1e6, 0.5)]}, "case.yaml")


def test_a_second_sever_of_a_root_cut_ends_the_cli_with_exit_2_before_any_bag(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "case.yaml"
    document = _document("v6_tss1r_cut", extra=[_sever("again", 1, 100.0, 0.0)])
    path.write_text(yaml.safe_dump(document, sort_keys=False), encoding="utf-8")
    bag = tmp_path / "bag"
    status = main(["sim", str(path), "--headless", "--quiet", "-o", str(bag)])
    err = capsys.readouterr().err
    assert status == EXIT_USAGE, err
    assert f"{path}: events[again]: at t = 100.0 s: nothing lies beyond the cut of end 1's sub-span" in err
    assert "Traceback" not in err
    assert not bag.exists()


def test_a_second_release_after_a_capture_at_a_cut_end_does_not_blame_the_cut() -> None:
    """The payload caught at the cut end after the cut, then thrown, is what is missing: not the cut's doing."""
    events = [
        _sever("cut", 1, 0.0, 0.5),
        _capture("catch", 1, 10.0),
        _release("throw", 1, 20.0, fraction=1.0),
        _release("again", 1, 30.0, fraction=1.0),
    ]
    message = _refusal(_document("v6_tss1r_cut", events))
    assert message.endswith("case.yaml: events[again]: at t = 30.0 s: end 1 holds no payload to lose")
