"""The player (node and `tether play`) republishes a bag: a subscriber receives every message in
order, paced by the rate factor, within the chosen time window, looping when asked."""

from __future__ import annotations

import json
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

from tether_ros.bags.tables import read_topic

from tests.ros.processes import start_python
from tests.support.synthetic import SyntheticRun, write_synthetic_bag

RUN = SyntheticRun(duration_s=10.0, step_s=0.05)
STEPS = RUN.step_count + 1
RATE = 5.0
PROCESS_TIMEOUT_S = 60.0
STATE_AND_EVENTS = "/tether/state,/tether/events"


@pytest.fixture(scope="module")
def bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("played") / "run"
    write_synthetic_bag(path, RUN)
    return path


def _subscriber(env: dict[str, str], expect: int) -> subprocess.Popen[str]:
    process = start_python(["-m", "tests.ros.bag_peer", "subscribe", "--expect", str(expect), "--timeout-s", "40"], env)
    assert process.stdout is not None
    assert process.stdout.readline().strip() == "subscribed"
    return process


def _received(subscriber: subprocess.Popen[str]) -> dict[str, list[object]]:
    out, err = subscriber.communicate(timeout=PROCESS_TIMEOUT_S)
    assert subscriber.returncode == 0, err
    received: dict[str, list[object]] = json.loads(out)
    return received


def _finish(process: subprocess.Popen[str]) -> tuple[int, str]:
    try:
        _, err = process.communicate(timeout=PROCESS_TIMEOUT_S)
    finally:
        if process.poll() is None:
            process.kill()
            process.communicate()
    return process.returncode, err


def test_tether_play_delivers_every_message_in_order_at_the_rate(bag: Path, ros_environment: dict[str, str]) -> None:
    subscriber = _subscriber(ros_environment, STEPS)
    started = time.monotonic()
    player = start_python(
        ["-m", "tether_ros.cli.main", "play", str(bag), "--rate", str(RATE), "--wait-for", STATE_AND_EVENTS],
        ros_environment,
    )
    status, err = _finish(player)
    elapsed_s = time.monotonic() - started
    assert status == 0, err
    received = _received(subscriber)
    state = read_topic(bag, "/tether/state", ["step"])
    assert received["steps"] == list(range(STEPS))
    assert received["stamps_ns"] == list(state.stamp_ns)
    assert received["events"] == ["capture", "release"]
    assert elapsed_s >= RUN.duration_s / RATE, "the rate factor paces the playback"


def test_the_player_node_plays_only_the_window_asked_for(bag: Path, ros_environment: dict[str, str]) -> None:
    start_s, end_s = 2.0, 4.0
    expected = [step for step in range(STEPS) if start_s <= step * RUN.step_s <= end_s + 1e-9]
    subscriber = _subscriber(ros_environment, len(expected))
    ros_args = [
        f"bag:={bag}",
        "rate:=0.0",
        "topics:=[/tether/state]",
        "wait_for_topics:=[/tether/state]",
        f"start_offset_s:={start_s}",
        f"end_offset_s:={end_s}",
    ]
    player = start_python(
        ["-m", "tether_ros.nodes.player", "--ros-args", *[item for arg in ros_args for item in ("-p", arg)]],
        ros_environment,
    )
    status, err = _finish(player)
    assert status == 0, err
    assert _received(subscriber)["steps"] == expected


def test_a_looping_player_repeats_the_window_until_stopped(bag: Path, ros_environment: dict[str, str]) -> None:
    window = [step for step in range(STEPS) if step * RUN.step_s <= 1.0 + 1e-9]
    repeats = 3
    subscriber = _subscriber(ros_environment, repeats * len(window))
    player = start_python(
        [
            "-m",
            "tether_ros.cli.main",
            "play",
            str(bag),
            "--topics",
            "/tether/state",
            "--end",
            "1.0",
            "--rate",
            "20",
            "--loop",
            "--wait-for",
            "/tether/state",
        ],
        ros_environment,
    )
    try:
        received = _received(subscriber)
    finally:
        player.send_signal(signal.SIGINT)
    status, err = _finish(player)
    assert status == 0, err
    steps = np.asarray(received["steps"][: repeats * len(window)])
    np.testing.assert_array_equal(steps, np.tile(window, repeats))


def test_a_loop_over_a_window_without_messages_stops_with_an_error(bag: Path, ros_environment: dict[str, str]) -> None:
    """Issue 16 item 11: `--loop` over an empty window spun forever; it now stops, naming the window."""
    player = start_python(
        ["-m", "tether_ros.cli.main", "play", str(bag), "--topics", "/tether/events", "--loop", "--rate", "0",
         "--start", "1", "--end", "2"],
        ros_environment,
    )  # fmt: skip
    status, err = _finish(player)
    assert status == 2, err
    assert "nothing to loop over" in err


def test_tether_play_with_no_subscriber_for_wait_for_gives_up_with_exit_1_as_tether_sim_does(
    bag: Path, ros_environment: dict[str, str]
) -> None:
    player = start_python(["-m", "tether_ros.cli.main", "play", str(bag), "--wait-for", "/tether/state",
                           "--wait-timeout", "1"], ros_environment)  # fmt: skip
    status, err = _finish(player)
    assert status == 1, err
    gave_up = "no subscriber on /tether/state within 1 s (--wait-timeout, parameter wait_timeout_s); nothing was played"
    assert gave_up in err
    assert "published" not in err
    assert "Traceback" not in err


def test_tether_play_with_wait_timeout_0_waits_for_a_subscriber_with_no_limit(
    bag: Path, ros_environment: dict[str, str]
) -> None:
    player = start_python(["-m", "tether_ros.cli.main", "play", str(bag), "--rate", "0", "--wait-for",
                           "/tether/state", "--wait-timeout", "0"], ros_environment)  # fmt: skip
    try:
        time.sleep(8.0)  # longer than a zero-second bound would have waited, with the start of rclpy
        assert player.poll() is None, player.communicate()[1]
        subscriber = _subscriber(ros_environment, STEPS)
        status, err = _finish(player)
        received = _received(subscriber)
    finally:
        if player.poll() is None:
            player.kill()
            player.communicate()
    assert status == 0, err
    assert received["steps"] == list(range(STEPS))


def test_the_player_node_answers_its_parameter_services_while_it_waits_for_a_subscriber(
    bag: Path, ros_environment: dict[str, str]
) -> None:
    # It never spun: its parameter services were offered and never answered (ros2 param get waited for ever).
    import rclpy
    from rclpy.parameter import parameter_value_to_python
    from rclpy.parameter_client import AsyncParameterClient

    parameters = [f"bag:={bag}", "rate:=2.5", "wait_for_topics:=[/tether/state]", "wait_timeout_s:=0.0"]
    arguments = [argument for parameter in parameters for argument in ("-p", parameter)]
    player = start_python(["-m", "tether_ros.nodes.player", "--ros-args", *arguments], ros_environment)
    rclpy.init()
    try:
        node = rclpy.create_node("operator")
        client = AsyncParameterClient(node, "player")
        assert client.wait_for_services(timeout_sec=PROCESS_TIMEOUT_S), "no parameter services of the player"
        future = client.get_parameters(["rate"])
        rclpy.spin_until_future_complete(node, future, timeout_sec=PROCESS_TIMEOUT_S)
        node.destroy_node()
    finally:
        rclpy.shutdown()
        player.send_signal(signal.SIGINT)
        status, err = _finish(player)
    assert future.done(), "the player never answered get_parameters"
    assert parameter_value_to_python(future.result().values[0]) == 2.5
    assert status == 0, err
