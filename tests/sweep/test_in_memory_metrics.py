"""A case's metrics read from its messages kept in memory are exactly those read back from its bag.

One run writes its bag and keeps its messages in memory at once; every metric a sweep may ask for is
computed from each, rigid (the demo's captures and throws; S6's loss and reset) and lumped (the small
lumped capture, thrown 10 s later), and compared with ``==``, not to a tolerance. A case run through the
task with and without ``--keep-bags`` writes the same row.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tether_ros import topics
from tether_ros.bags.tables import read_topic
from tether_ros.core.scenario.schema import Scenario, load_scenario, parse_scenario
from tether_ros.runner.headless import run_headless
from tether_ros.runner.message_log import MessageLog, UnloggedTopicError
from tether_ros.sweep.metrics import METRIC_TOPICS, METRICS, FinishedRun, extract, metric_topics
from tether_ros.sweep.task import BAGS_DIRECTORY, CaseJob, run_case

from tests.lumped_scenario import s7_document, small_lumped_capture
from tests.sweep.helpers import REPOSITORY_ROOT

THROW_TIME_S = 20.0
"""When the small lumped capture throws both payloads (10 s after catching them)."""
KEPT_TOPICS = [topic for topic in topics.ALL_TOPICS if topic.name in metric_topics(list(METRICS))]
EVERY_METRIC = list(METRICS)


def _lumped_capture_and_throw() -> dict[str, Any]:
    document = s7_document()
    small_lumped_capture(document)
    document["events"] += [
        {"id": f"throw_p{end}", "kind": "release", "end": end, "group": "throw", "trigger": "time",
         "time": THROW_TIME_S, "fraction": 1.0}
        for end in (1, 2)
    ]  # fmt: skip
    return document


def _scenario(name: str) -> Scenario:
    if name == "lumped_capture_and_throw":
        return parse_scenario(_lumped_capture_and_throw(), f"{name}.yaml")
    return load_scenario(REPOSITORY_ROOT / "scenarios" / f"{name}.yaml")


CASES = {
    "demo": ("com_after[throw].apogee_radius", "released[throw.end2].apogee_radius"),
    "s6_loss_circular_50": ("reset_time", "com_after[loss_end2].perigee_radius"),
    "lumped_capture_and_throw": ("released[throw.end1].c3", "com_after[catch].c3"),
    "v6_tss1r_cut": ("line_cut", "first_cut_time", "released[break.end1].c3"),
}
"""Scenario to columns its rows must have (so that the comparison is not of empty rows)."""


@pytest.mark.parametrize("name", CASES)
def test_every_metric_from_memory_is_exactly_the_metric_from_the_bag(tmp_path: Path, name: str) -> None:
    scenario = _scenario(name)
    log = MessageLog(KEPT_TOPICS)
    summary = run_headless(scenario, tmp_path / "bag", log=log)
    from_bag = extract(FinishedRun.from_bag(scenario, summary, tmp_path / "bag"), EVERY_METRIC)
    from_memory = extract(FinishedRun.from_log(scenario, summary, log), EVERY_METRIC)
    assert list(from_memory.items()) == list(from_bag.items())  # the same values, columns in the same order
    for column in CASES[name]:
        assert column in from_memory
    assert all(type(from_memory[key]) is type(value) for key, value in from_bag.items())


@pytest.mark.parametrize("name", ["demo", "lumped_capture_and_throw"])
def test_the_tables_kept_in_memory_are_the_bags_column_for_column(tmp_path: Path, name: str) -> None:
    scenario = _scenario(name)
    log = MessageLog(KEPT_TOPICS)
    run_headless(scenario, tmp_path / "bag", log=log)
    for topic in KEPT_TOPICS:
        bag, memory = read_topic(tmp_path / "bag", topic.name), log.table(topic.name)
        assert len(bag) > 0
        assert list(memory.columns) == list(bag.columns)
        assert np.array_equal(memory.log_time_ns, bag.log_time_ns)
        for column in bag.columns:
            assert memory[column].dtype == bag[column].dtype, column
            assert np.array_equal(memory[column], bag[column]), column


def test_a_run_without_a_bag_writes_nothing_and_keeps_the_same_messages(tmp_path: Path) -> None:
    scenario = _scenario("lumped_capture_and_throw")
    with_bag, without = MessageLog(KEPT_TOPICS), MessageLog(KEPT_TOPICS)
    run_headless(scenario, tmp_path / "bag", log=with_bag)
    summary = run_headless(scenario, None, log=without)
    assert list(tmp_path.iterdir()) == [tmp_path / "bag"]
    assert summary.bag_dir is None
    assert summary.message_count == 0
    for topic in KEPT_TOPICS:
        kept, other = with_bag.table(topic.name), without.table(topic.name)
        assert all(np.array_equal(kept[column], other[column]) for column in kept.columns), topic.name


def test_a_case_writes_the_same_row_with_and_without_keeping_its_bag(tmp_path: Path) -> None:
    document = _lumped_capture_and_throw()
    rows = {}
    for keep in (False, True):
        directory = tmp_path / f"keep_{keep}"
        (directory / "cases").mkdir(parents=True)
        job = CaseJob(0, "c0", {}, document, tuple(EVERY_METRIC), directory, keep_bags=keep)
        rows[keep] = {key: value for key, value in run_case(job).items() if key != "wall_s"}
        assert (directory / BAGS_DIRECTORY / "c0").is_dir() is keep
        assert not (directory / "scratch").exists()
    assert rows[False]["status"] == "completed"
    assert rows[False] == rows[True]


def test_a_topic_no_metric_reads_is_not_kept_and_saying_so_names_it(tmp_path: Path) -> None:
    log = MessageLog([topics.STATE])
    run_headless(_scenario("lumped_capture_and_throw"), None, log=log)
    assert len(log.table(topics.STATE.name)) > 0
    with pytest.raises(UnloggedTopicError, match="/tether/shape"):
        log.table(topics.SHAPE.name)


def test_every_metric_says_which_topics_it_reads() -> None:
    assert set(METRIC_TOPICS) == set(METRICS)
