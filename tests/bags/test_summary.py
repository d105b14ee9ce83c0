"""`tether bag summary` of the demo: ends in words, the group's name as the event id, bodies by their event."""

from __future__ import annotations

from pathlib import Path

from tether_ros.bags.analysis import read_topic
from tether_ros.bags.summary import summarise

from tests.bags.helpers import REPO_ROOT

REPORT_MSG = REPO_ROOT / "msg_defs" / "msg" / "PayloadEventReport.msg"


def _event_lines(text: str) -> list[str]:
    return [line for line in text.splitlines() if line.strip().startswith("t =")]


def test_a_group_acting_on_both_ends_is_printed_as_both_ends(demo_bag: Path) -> None:
    lines = _event_lines(summarise(demo_bag))
    assert len(lines) == 2
    assert all("both ends" in line for line in lines)
    assert not any("end 3" in line for line in lines)


def test_an_event_on_one_end_is_printed_with_its_end(s6_bag: Path) -> None:
    (line,) = _event_lines(summarise(s6_bag))
    assert "end 2" in line


def test_a_group_reports_the_groups_name_as_the_message_definition_says(demo_bag: Path) -> None:
    ids = list(read_topic(demo_bag, "/tether/events", ["id"])["id"])
    assert ids == ["catch", "throw"], "the scenario's group names"
    id_line = next(line for line in REPORT_MSG.read_text("utf-8").splitlines() if line.startswith("string id "))
    assert "group's name" in id_line
    assert "joined" not in id_line


def test_released_bodies_are_named_by_the_scenario_event_that_released_them(demo_bag: Path) -> None:
    text = summarise(demo_bag)
    body_lines = [line.split()[0] for line in text.split("released bodies")[1].splitlines()[1:]]
    assert body_lines == ["throw_p2", "throw_p1"]
    assert "throw.end" not in text
