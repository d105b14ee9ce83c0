"""Node parameters load from a ROS parameter file; a value out of its declared range is refused by name; a
node on the simulation's clock keeps it."""

from __future__ import annotations

import signal
import subprocess
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import rclpy
from rclpy.node import Node
from rclpy.parameter import Parameter, parameter_value_to_python
from rclpy.parameter_client import AsyncParameterClient
from rclpy.task import Future

from tether_ros.core.scenario.schema import load_scenario, scenario_to_yaml

ROOT = Path(__file__).resolve().parents[2]
EXECUTABLES = ROOT / "install" / "tether_ros" / "lib" / "tether_ros"
START_TIMEOUT_S = 30.0


def params_file(directory: Path, node: str, **values: object) -> Path:
    lines = [f"{node}:", "  ros__parameters:"] + [f"    {name}: {value}" for name, value in values.items()]
    path = directory / f"{node}.yaml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("node", "parameter", "value"),
    [("controller_node", "command_subscribers", 500), ("dynamics_node", "rate", -1.0)],
)
def test_a_value_out_of_range_in_a_parameter_file_is_refused_by_name(
    tmp_path: Path, ros_environment: dict[str, str], node: str, parameter: str, value: object
) -> None:
    scenario = ROOT / "scenarios" / "s1_hanging.yaml"
    path = params_file(tmp_path, node, scenario=scenario, **{parameter: value})
    result = subprocess.run(
        [str(EXECUTABLES / node), "--ros-args", "--params-file", str(path)],
        env=ros_environment, capture_output=True, text=True, timeout=START_TIMEOUT_S, check=False,
    )  # fmt: skip
    assert result.returncode == 2
    assert f"{node}: error:" in result.stderr
    assert parameter in result.stderr


def test_a_missing_scenario_parameter_is_named(ros_environment: dict[str, str]) -> None:
    result = subprocess.run(
        [str(EXECUTABLES / "capture_event_node")],
        env=ros_environment, capture_output=True, text=True, timeout=START_TIMEOUT_S, check=False,
    )  # fmt: skip
    assert result.returncode == 2
    assert "parameter 'scenario' is required" in result.stderr


def test_a_node_reads_its_scenario_from_a_parameter_file_and_stops_cleanly_on_sigint(
    tmp_path: Path, ros_environment: dict[str, str]
) -> None:
    scenario = load_scenario(ROOT / "scenarios" / "s6_loss_circular_50.yaml")
    scenario_path = tmp_path / "s6.yaml"
    scenario_path.write_text(scenario_to_yaml(scenario), encoding="utf-8")
    path = params_file(tmp_path, "capture_event_node", scenario=scenario_path)
    process = subprocess.Popen(
        [str(EXECUTABLES / "capture_event_node"), "--ros-args", "--params-file", str(path)],
        env=ros_environment, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
    )  # fmt: skip
    assert process.stdout is not None
    deadline = time.monotonic() + START_TIMEOUT_S
    line = ""
    while "scheduled event requests" not in line:
        assert time.monotonic() < deadline, "the node never said it published its schedule"
        line = process.stdout.readline()
    assert "published 1 scheduled event requests" in line
    process.send_signal(signal.SIGINT)
    assert process.wait(timeout=START_TIMEOUT_S) == 0


SIMULATION_TIME_NODES = ("capture_event_node", "controller_node", "dynamics_node")
"""The nodes that run on the simulation's /clock (use_sim_time true, set by the node)."""


@pytest.fixture
def client(ros_environment: dict[str, str]) -> Iterator[Node]:
    del ros_environment  # requested for its effect on os.environ
    rclpy.init()
    try:
        node = rclpy.create_node("operator")
        try:
            yield node
        finally:
            node.destroy_node()
    finally:
        rclpy.shutdown()


def _answer(node: Node, future: Future) -> Any:
    rclpy.spin_until_future_complete(node, future, timeout_sec=START_TIMEOUT_S)
    assert future.done(), "no answer in time"
    return future.result()


@pytest.mark.parametrize("node_name", SIMULATION_TIME_NODES)
def test_use_sim_time_cannot_be_turned_off_at_runtime_on_a_node_that_runs_on_the_simulation_s_clock(
    ros_environment: dict[str, str], client: Node, node_name: str
) -> None:
    # Turned off, capture_event_node judged and stamped requests by the wall clock: a request at t = 30 s of a
    # run at 22 s refused as past (the run at t = 1.8e9 s), others forwarded stamped 1.8e9 s into the bag.
    command = [
        str(EXECUTABLES / node_name),
        "--ros-args",
        "-p",
        f"scenario:={ROOT / 'scenarios' / 's3_motorised_circular.yaml'}",
    ]
    process = subprocess.Popen(
        command, env=ros_environment, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
    )
    try:
        parameters = AsyncParameterClient(client, node_name)
        assert parameters.wait_for_services(timeout_sec=START_TIMEOUT_S), f"no parameter services of {node_name}"
        response = _answer(client, parameters.set_parameters([Parameter("use_sim_time", value=False)]))
        values = _answer(client, parameters.get_parameters(["use_sim_time"])).values
    finally:
        process.send_signal(signal.SIGINT)
        log = process.communicate(timeout=START_TIMEOUT_S)[0]
    assert not response.results[0].successful, log
    assert "use_sim_time" in response.results[0].reason
    assert parameter_value_to_python(values[0]) is True
    assert "Traceback" not in log


@pytest.mark.parametrize(
    ("node_name", "parameter"),
    [("capture_event_node", f"scenario:={ROOT / 'scenarios' / 's3_motorised_circular.yaml'}"),
     ("recorder", "output:={bag}")],
)  # fmt: skip
def test_a_parameter_without_a_name_is_refused_and_declares_nothing(
    tmp_path: Path, ros_environment: dict[str, str], client: Node, node_name: str, parameter: str
) -> None:
    # rclpy's check for undeclared names skips a falsy one: '' was declared by any set_parameters naming it.
    command = [str(EXECUTABLES / node_name), "--ros-args", "-p", parameter.format(bag=tmp_path / "bag")]
    process = subprocess.Popen(
        command, env=ros_environment, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
    )
    try:
        parameters = AsyncParameterClient(client, node_name)
        assert parameters.wait_for_services(timeout_sec=START_TIMEOUT_S), f"no parameter services of {node_name}"
        names = _answer(client, parameters.list_parameters()).result.names
        response = _answer(client, parameters.set_parameters([Parameter("", value=1.0)]))
        names_after = _answer(client, parameters.list_parameters()).result.names
    finally:
        process.send_signal(signal.SIGINT)
        log = process.communicate(timeout=START_TIMEOUT_S)[0]
    assert not response.results[0].successful, log
    assert "name" in response.results[0].reason
    assert names_after == names
