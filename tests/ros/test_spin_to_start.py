"""controller_node's SpinTo goals between their acceptance and their start, with the node in this process.

rclpy answers an accepted goal before its execute callback runs, and an executor may run other callbacks in
between (the node's EventsExecutor does: found by scripts/fuzz_nodes.py, a goal accepted just before the run's
last state was never answered). An accepted-goal callback of the test's places them there, as such an executor
may: the node must still answer every goal.
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import rclpy
from action_msgs.msg import GoalStatus
from rclpy.action import ActionClient
from rclpy.action.server import ServerGoalHandle
from rclpy.executors import SingleThreadedExecutor
from rclpy.task import Future
from tether_msgs.action import SpinTo

from tether_ros import cdr, convert, topics
from tether_ros.core.run.build import build_run
from tether_ros.core.run.loop import Run
from tether_ros.core.scenario.schema import load_scenario
from tether_ros.nodes.controller_node import ControllerNode

from tests.ros.sim_runs import short_scenario

WAIT_S = 30.0
GOAL = SpinTo.Goal(target_kind=SpinTo.Goal.TARGET_SPIN_RATE, target=0.0013, tolerance=2e-5)


class Rig:
    """controller_node (S3, 100 s, no command subscriber to wait for) and an action client, on one executor."""

    def __init__(self, scenario: Path) -> None:
        self.controller = ControllerNode()
        self.client_node = rclpy.create_node("spin_to_client")
        self.executor = SingleThreadedExecutor()
        self.executor.add_node(self.controller)
        self.executor.add_node(self.client_node)
        self.spin_to = ActionClient(self.client_node, SpinTo, "/controller_node/spin_to")
        run = Run(build_run(load_scenario(scenario)), schedule_scenario_events=False)
        fields = convert.state_fields(run.outputs(), run.step_count, run.step_end_ns(run.step_count), 0)
        self.last_state = cdr.encode_message(topics.STATE.type_name, fields)
        deadline = time.monotonic() + WAIT_S
        while not self.spin_to.server_is_ready():
            assert time.monotonic() < deadline, "no server /controller_node/spin_to"
            self.executor.spin_once(timeout_sec=0.05)

    def done(self, future: Future, what: str) -> Any:
        self.executor.spin_until_future_complete(future, timeout_sec=WAIT_S)
        assert future.done(), f"{what}: no answer in {WAIT_S:g} s"
        return future.result()

    def close(self) -> None:
        self.executor.shutdown()
        self.spin_to.destroy()
        self.client_node.destroy_node()
        self.controller.destroy_node()


@pytest.fixture
def rig(tmp_path: Path, ros_domain_id: int) -> Iterator[Rig]:
    del ros_domain_id  # requested for its effect on os.environ
    scenario = short_scenario(tmp_path, "s3_motorised_circular", duration_s=100.0)
    rclpy.init(args=["--ros-args", "-p", f"scenario:={scenario}", "-p", "command_subscribers:=0"])
    try:
        rig = Rig(scenario)
        try:
            yield rig
        finally:
            rig.close()
    finally:
        rclpy.shutdown()


def test_a_spin_to_goal_the_run_s_last_state_overtakes_before_it_starts_is_aborted_not_left_waiting(
    rig: Rig,
) -> None:
    def last_state_first(handle: ServerGoalHandle) -> None:
        rig.controller.on_state(rig.last_state)  # the state's callback, run by the executor before the goal's
        handle.execute()

    rig.controller.spin_to.register_handle_accepted_callback(last_state_first)
    handle = rig.done(rig.spin_to.send_goal_async(GOAL), "the goal")
    assert handle.accepted
    result = rig.done(handle.get_result_async(), "the goal accepted before the run's last state")
    assert result.status == GoalStatus.STATUS_ABORTED


def test_two_spin_to_goals_accepted_before_either_starts_are_both_answered_one_running_the_other_aborted(
    rig: Rig,
) -> None:
    accepted: list[ServerGoalHandle] = []
    rig.controller.spin_to.register_handle_accepted_callback(accepted.append)  # started below, both at once
    handles = [rig.done(rig.spin_to.send_goal_async(GOAL), f"goal {index}") for index in range(2)]
    assert [handle.accepted for handle in handles] == [True, True]
    for handle in accepted:
        handle.execute()
    for handle in handles:
        rig.done(handle.cancel_goal_async(), "a cancel")
    statuses = sorted(rig.done(handle.get_result_async(), "a goal").status for handle in handles)
    assert statuses == sorted((GoalStatus.STATUS_CANCELED, GoalStatus.STATUS_ABORTED))
