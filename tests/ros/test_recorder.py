"""The recorder node records every message published, and leaves a readable bag when stopped
by SIGINT or SIGTERM, or (after `tether bag repair`) when killed."""

from __future__ import annotations

import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

from tether_ros.bags.errors import NotABagError
from tether_ros.bags.metadata import read_metadata
from tether_ros.bags.reader import BagReader
from tether_ros.bags.repair import repair_bag
from tether_ros.bags.tables import read_topic

from tests.ros.bag_peer import STEP_NS
from tests.ros.processes import start_python

MESSAGES = 200
LATCHED = 3
BASE_RATE_HZ = 100.0
PROCESS_TIMEOUT_S = 60.0
RECORDED_TIMEOUT_S = 30.0
TOPICS = "[/clock, /tether/state, /tether/events]"


def _recorder(bag: Path, env: dict[str, str], *parameters: str, every_topic: bool = False) -> subprocess.Popen[str]:
    """A recorder of TOPICS, or of every topic (then /rosout and /parameter_events are excluded)."""
    ros_args = ["-p", f"output:={bag}", "-p", "flush_period_s:=0.2"]
    if not every_topic:
        ros_args += ["-p", f"topics:={TOPICS}"]
    for parameter in parameters:
        ros_args += ["-p", parameter]
    return start_python(["-m", "tether_ros.nodes.recorder", "--ros-args", *ros_args], env)


def _publisher(env: dict[str, str], rate_hz: float) -> subprocess.Popen[str]:
    publisher = start_python(
        [
            "-m",
            "tests.ros.bag_peer",
            "publish",
            "--count",
            str(MESSAGES),
            "--rate-hz",
            str(rate_hz),
            "--latched",
            str(LATCHED),
        ],
        env,
    )
    assert publisher.stdout is not None
    assert publisher.stdout.readline().strip() == "latched"  # published before the recorder starts
    return publisher


def _wait_until_recorded(bag: Path, expected: int) -> int:
    """Poll metadata.yaml (rewritten while recording) until it counts ``expected`` messages."""
    deadline = time.monotonic() + RECORDED_TIMEOUT_S
    count = -1
    while time.monotonic() < deadline:
        try:
            count = read_metadata(bag).message_count
        except NotABagError:
            count = -1
        if count >= expected:
            return count
        time.sleep(0.2)
    return count


def _record(tmp_path: Path, env: dict[str, str], rate_hz: float, stop: signal.Signals, every_topic: bool) -> Path:
    bag = tmp_path / "recorded"
    publisher = _publisher(env, rate_hz)
    recorder = _recorder(bag, env, every_topic=every_topic)
    try:
        out, err = publisher.communicate(timeout=PROCESS_TIMEOUT_S)
        assert publisher.returncode == 0, err
        _wait_until_recorded(bag, 2 * MESSAGES + LATCHED)
        recorder.send_signal(stop)
        _, recorder_err = recorder.communicate(timeout=PROCESS_TIMEOUT_S)
        assert recorder.returncode == 0, recorder_err
    finally:
        for process in (publisher, recorder):
            if process.poll() is None:
                process.kill()
                process.communicate()
    return bag


def _assert_every_message_once_in_order(bag: Path) -> None:
    metadata = read_metadata(bag)
    counts = {topic.name: topic.message_count for topic in metadata.topics}
    assert counts == {"/tether/events": LATCHED, "/clock": MESSAGES, "/tether/state": MESSAGES}
    state = read_topic(bag, "/tether/state", ["step"])
    np.testing.assert_array_equal(state.column("step"), np.arange(MESSAGES))
    publish_times = [raw.publish_time_ns for raw in BagReader(bag).raw_messages(["/tether/state"])]
    assert publish_times == [step * STEP_NS for step in range(MESSAGES)], "publish time is the header stamp"
    assert np.all(np.diff(state.log_time_ns) >= 0), "log times follow /clock"
    assert state.log_time_ns[-1] == pytest.approx((MESSAGES - 1) * STEP_NS, abs=10 * STEP_NS)


@pytest.mark.parametrize(
    ("rate_hz", "stop", "every_topic"),
    [(BASE_RATE_HZ, signal.SIGINT, True), (10 * BASE_RATE_HZ, signal.SIGTERM, False)],
    ids=["100Hz-SIGINT-every-topic", "1000Hz-SIGTERM-listed-topics"],
)
def test_the_bag_holds_exactly_the_messages_published(
    tmp_path: Path, ros_environment: dict[str, str], rate_hz: float, stop: signal.Signals, every_topic: bool
) -> None:
    bag = _record(tmp_path, ros_environment, rate_hz, stop, every_topic)
    _assert_every_message_once_in_order(bag)
    topics = BagReader(bag).topics
    latched = topics["/tether/events"].offered_qos_profiles
    assert [p.durability for p in latched] == ["transient_local"], "the publishers' offered QoS is stored"


def test_a_killed_recorder_leaves_a_bag_that_repair_makes_whole(
    tmp_path: Path, ros_environment: dict[str, str]
) -> None:
    bag = tmp_path / "killed"
    publisher = _publisher(ros_environment, 10 * BASE_RATE_HZ)
    recorder = _recorder(bag, ros_environment, "chunk_size_bytes:=4096")
    try:
        _, err = publisher.communicate(timeout=PROCESS_TIMEOUT_S)
        assert publisher.returncode == 0, err
        assert _wait_until_recorded(bag, 2 * MESSAGES + LATCHED) == 2 * MESSAGES + LATCHED
        time.sleep(0.5)  # a few flush periods: everything received is on disk
        recorder.kill()
        recorder.communicate(timeout=PROCESS_TIMEOUT_S)
    finally:
        for process in (publisher, recorder):
            if process.poll() is None:
                process.kill()
                process.communicate()
    result = repair_bag(bag)
    assert result.repaired_files == 1
    _assert_every_message_once_in_order(bag)


def test_an_existing_output_directory_is_refused(tmp_path: Path, ros_environment: dict[str, str]) -> None:
    (tmp_path / "taken").mkdir()
    recorder = _recorder(tmp_path / "taken", ros_environment)
    out, _ = recorder.communicate(timeout=PROCESS_TIMEOUT_S)
    assert recorder.returncode == 1
    assert "exists already" in out


def test_a_recorder_on_simulation_time_still_finds_the_topics_that_appear_before_the_first_clock(
    tmp_path: Path, ros_environment: dict[str, str]
) -> None:
    # Its discovery ran on the node's clock: with use_sim_time true, frozen at 0 until a /clock came, and the
    # publisher, waiting for its subscribers before its first /clock, waited in vain: nothing recorded.
    bag = tmp_path / "sim_time"
    recorder = _recorder(bag, ros_environment, "use_sim_time:=true")
    processes = [recorder]
    try:
        assert recorder.stderr is not None
        while "recording into" not in (line := recorder.stderr.readline()):  # up before the topics appear
            assert line, f"the recorder ended: {recorder.communicate(timeout=PROCESS_TIMEOUT_S)}"
        publisher = _publisher(ros_environment, BASE_RATE_HZ)
        processes.append(publisher)
        _, err = publisher.communicate(timeout=PROCESS_TIMEOUT_S)
        assert publisher.returncode == 0, err
        _wait_until_recorded(bag, 2 * MESSAGES + LATCHED)
        recorder.send_signal(signal.SIGINT)
        _, recorder_err = recorder.communicate(timeout=PROCESS_TIMEOUT_S)
        assert recorder.returncode == 0, recorder_err
    finally:
        for process in processes:
            if process.poll() is None:
                process.kill()
                process.communicate()
    _assert_every_message_once_in_order(bag)
