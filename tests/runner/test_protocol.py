"""What the runner asks of the nodes: subscriber counts per topic, and their TOPIC=N parameter entries."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from tether_ros.core.scenario.schema import load_scenario
from tether_ros.core.scenario.sections import Record
from tether_ros.runner.processes import LIVE_VIEW_NICENESS, NodeProcess, subscriber_counts
from tether_ros.runner.protocol import parse_subscriber_entries, subscriber_entries

SCENARIO = load_scenario(Path(__file__).resolve().parents[2] / "scenarios" / "s3_motorised_circular.yaml")


def test_each_recorded_topic_waits_for_the_recorder_the_state_for_the_controller_the_clock_for_every_node() -> None:
    counts, command = subscriber_counts(SCENARIO, ())
    assert counts == {
        "/clock": 4, "/tether/state": 2, "/tether/orbit": 1, "/tether/events": 1, "/tether/released": 1,
        "/tether/markers": 1,
    }  # fmt: skip
    assert command == 2


def test_a_topic_left_out_of_the_recording_waits_for_no_recorder() -> None:
    scenario = SCENARIO.model_copy(update={"record": Record(topics=["/tether/state", "/tether/events"])})
    counts, command = subscriber_counts(scenario, ())
    assert subscriber_entries(counts) == ["/clock=3", "/tether/state=2", "/tether/events=1"]
    assert command == 1


def test_each_wait_for_adds_one_subscriber_to_its_topic() -> None:
    counts, command = subscriber_counts(SCENARIO, ("/tether/state", "/tether/state", "/tether/command"))
    assert counts["/tether/state"] == 4
    assert command == 3


def test_the_live_view_adds_one_subscriber_to_every_topic_it_serves_so_that_it_never_stands_in_for_the_recorder() -> (
    None
):
    counts, command = subscriber_counts(SCENARIO, (), live_view=True)
    assert counts == {
        "/clock": 5, "/tether/state": 3, "/tether/orbit": 2, "/tether/events": 2, "/tether/released": 2,
        "/tether/markers": 2,
    }  # fmt: skip
    assert command == 3


def test_subscriber_entries_read_back_as_they_were_written() -> None:
    counts = {"/tether/state": 2, "/tether/orbit": 1}
    assert parse_subscriber_entries(subscriber_entries(counts)) == counts


@pytest.mark.parametrize("entry", ["/tether/state", "tether/state=1", "/tether/state=two", "/tether/state=-1"])
def test_a_malformed_subscriber_entry_is_refused_and_named(entry: str) -> None:
    with pytest.raises(ValueError, match=f"'{entry}' is not TOPIC=COUNT"):
        parse_subscriber_entries([entry])


def test_a_node_process_started_with_a_niceness_runs_at_it_and_one_without_at_the_runner_s(tmp_path: Path) -> None:
    def nice_of(pid: int) -> int:
        return int(Path(f"/proc/{pid}/stat").read_text(encoding="utf-8").rpartition(")")[2].split()[16])

    own = os.nice(0)
    processes = [NodeProcess(name, ["sleep", "30"], tmp_path / f"{name}.log", niceness)
                 for name, niceness in (("view", LIVE_VIEW_NICENESS), ("plain", 0))]  # fmt: skip
    try:
        for process in processes:
            process.start(dict(os.environ))
        view, plain = (process.process for process in processes)
        assert view is not None
        assert plain is not None
        assert nice_of(view.pid) == min(own + LIVE_VIEW_NICENESS, 19)
        assert nice_of(plain.pid) == own
    finally:
        for process in processes:
            process.stop()


def test_every_way_a_run_ends_early_has_its_own_exit_status_diagnostic_check_and_words_in_the_bag_summary() -> None:
    from tether_ros.analysis.recorded import EARLY_END_WORDS
    from tether_ros.core.run.loop import EARLY_END_CHECKS, RunStatus
    from tether_ros.nodes.dynamics_node import EARLY_END_EXITS
    from tether_ros.runner.protocol import EARLY_END_STATUSES

    early = set(RunStatus) - {RunStatus.RUNNING, RunStatus.COMPLETED}
    assert set(EARLY_END_EXITS) == early
    assert sorted(EARLY_END_EXITS.values()) == sorted(EARLY_END_STATUSES)  # one exit status each
    assert len(set(EARLY_END_STATUSES)) == len(early)
    assert set(EARLY_END_CHECKS) == early
    assert len(set(EARLY_END_CHECKS.values())) == len(early)
    assert set(EARLY_END_WORDS) == {status.value for status in early}
