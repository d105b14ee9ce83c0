"""dynamics_node: integrates the MMET of a scenario and publishes its state, orbit, clock and markers.

Lockstep (default): after publishing the state of step ``k`` (and ``/clock``), the node waits until it
holds the controller's command for step ``k + 1``, then integrates that step. The run is deterministic.
Paced: every ``control_step / rate`` wall seconds it integrates a step with the latest command it holds.
At the end it waits until every subscriber has acknowledged every message, then exits (0 if the scenario
ran to its end, 1 if the facility reached an end stop).
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable, Sequence
from operator import itemgetter

from rclpy.clock import Clock, ClockType
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock as ClockMessage
from tether_msgs.msg import (
    OrbitElements,
    PayloadEventReport,
    PayloadEventRequest,
    ReleasedBody,
    TetherCommand,
    TetherState,
)
from visualization_msgs.msg import MarkerArray

from tether_ros import cdr, convert, topics
from tether_ros.bags.rclpy_qos import to_rclpy
from tether_ros.core.build import build_run
from tether_ros.core.errors import ModelParameterError, StateValueError
from tether_ros.core.run import Run, RunStatus, StepReport
from tether_ros.core.scenario import ScenarioError
from tether_ros.core.state import Controls
from tether_ros.nodes.common import EXIT_FAILED, EXIT_OK, NodeConfigurationError, declare, run_node
from tether_ros.nodes.common import scenario_parameter as load_scenario_parameter
from tether_ros.runner import outbox

NODE_NAME = "dynamics_node"
ACK_TIMEOUT_S = 10.0
"""Wall seconds to wait at the end for subscribers to acknowledge the last messages."""
STARTUP_POLL_S = 0.02
_COMMAND_CODEC = cdr.codec(topics.COMMAND.type_name)
_READ_COMMAND = itemgetter(*(_COMMAND_CODEC.index(name) for name in ("step", "motor_torque", "axial_force")))
WAIT_REPORT_INTERVAL_S = 5.0

PARAMETERS = (
    ("scenario", "path of the scenario YAML (bodies, orbit, duration, control step, events)"),
    ("mode", "'lockstep' (default: a step per controller command) or 'paced' (rate x wall time)"),
    ("rate", "paced mode: simulated seconds per wall second (> 0)"),
    ("state_subscribers", "start once /tether/state has this many subscribers (controller, recorder, ...)"),
    ("wait_for_recorder", "also wait until every published topic has a subscriber (the runner sets it)"),
    ("expected_event_requests", "lockstep: scheduled event requests to hold before the first step"),
    ("progress_interval", "wall seconds between 'PROGRESS <t> <events>' lines on stdout (0: none)"),
)


class DynamicsNode(Node):
    def __init__(self) -> None:
        super().__init__(NODE_NAME, parameter_overrides=[Parameter("use_sim_time", Parameter.Type.BOOL, True)])
        scenario = load_scenario_parameter(self)
        self.mode = declare(self, "mode", scenario.time.mode, "'lockstep' or 'paced'")
        if self.mode not in ("lockstep", "paced"):
            raise NodeConfigurationError(f"parameter 'mode' must be 'lockstep' or 'paced', not {self.mode!r}")
        self.rate = declare(self, "rate", scenario.time.rate, "paced: simulated s per wall s", minimum=1e-6)
        self.state_subscribers = declare(
            self, "state_subscribers", 1, "subscribers of /tether/state to wait for", minimum=0, maximum=100
        )
        self.wait_for_recorder = declare(self, "wait_for_recorder", False, "wait for a subscriber on every topic")
        self.expected_requests = declare(
            self, "expected_event_requests", 0, "scheduled event requests to hold first", minimum=0, maximum=100000
        )
        self.progress_interval = declare(
            self, "progress_interval", 0.0, "wall s between progress lines on stdout", minimum=0.0
        )
        self.last_progress = 0.0
        self.last_wait_report = time.monotonic()
        try:
            # Events come from capture_event_node as requests, not from the scenario file.
            self.run = Run(build_run(scenario), schedule_scenario_events=False)
        except (ModelParameterError, StateValueError) as error:
            raise NodeConfigurationError(f"parameter 'scenario': {error}") from None
        self.exit_code: int | None = None
        self.started = False
        self.started_wall = 0.0
        self.commands: dict[int, Controls] = {}
        self.latest = Controls()
        self.request_ids: set[str] = set()

        self.message_types = {
            topics.CLOCK.name: ClockMessage,
            topics.STATE.name: TetherState,
            topics.ORBIT.name: OrbitElements,
            topics.MARKERS.name: MarkerArray,
            topics.EVENTS.name: PayloadEventReport,
            topics.RELEASED.name: ReleasedBody,
        }
        self.publishers_by_topic = {
            topic.name: self.create_publisher(self.message_types[topic.name], topic.name, to_rclpy(topic.qos))
            for topic in topics.ALL_TOPICS
            if topic.name in self.message_types
        }
        # Messages go out as CDR bytes packed by tether_ros.cdr: no rclpy message object on the way.
        self.encoders: dict[str, Callable[[convert.Fields], bytes]] = {
            topic.name: cdr.encoder(topic.type_name) for topic in topics.ALL_TOPICS if topic.name in self.message_types
        }
        self.create_subscription(
            TetherCommand, topics.COMMAND.name, self.on_command, to_rclpy(topics.COMMAND.qos), raw=True
        )
        self.create_subscription(
            PayloadEventRequest, topics.EVENT_REQUESTS.name, self.on_request, to_rclpy(topics.EVENT_REQUESTS.qos)
        )
        wall = Clock(clock_type=ClockType.STEADY_TIME)
        self.startup_timer = self.create_timer(STARTUP_POLL_S, self.try_start, clock=wall)
        period = scenario.control_step / self.rate if self.mode == "paced" else 1.0
        self.paced_timer = self.create_timer(period, self.on_paced_tick, clock=wall, autostart=False)

    # ---------------------------------------------------------------- start-up
    def waiting_for(self) -> list[str]:
        """What start-up still waits for (empty when ready)."""
        counts = {name: publisher.get_subscription_count() for name, publisher in self.publishers_by_topic.items()}
        missing = []
        if counts[topics.STATE.name] < self.state_subscribers:
            missing.append(f"{topics.STATE.name} subscribers {counts[topics.STATE.name]}/{self.state_subscribers}")
        if self.wait_for_recorder:
            missing += [f"a subscriber on {name}" for name, count in counts.items() if count < 1]
        if self.mode == "lockstep" and len(self.request_ids) < self.expected_requests:
            missing.append(f"event requests {len(self.request_ids)}/{self.expected_requests}")
        return missing

    def try_start(self) -> None:
        if self.started:
            return
        missing = self.waiting_for()
        if missing:
            now = time.monotonic()
            if now - self.last_wait_report >= WAIT_REPORT_INTERVAL_S:
                self.last_wait_report = now
                self.get_logger().info("waiting for " + ", ".join(missing))
            return
        self.started = True
        self.started_wall = time.monotonic()
        self.startup_timer.cancel()
        self.publish_state()
        if self.mode == "paced":
            self.paced_timer.reset()

    # ---------------------------------------------------------------- inputs
    def on_command(self, data: bytes) -> None:
        step, motor_torque, axial_force = _READ_COMMAND(_COMMAND_CODEC.decode(data))
        try:
            controls = Controls(motor_torque, axial_force)
        except StateValueError as error:
            self.get_logger().error(f"ignoring command for step {step}: {error}")
            return
        self.latest = controls
        if self.mode == "lockstep":
            self.commands[step] = controls
            self.step_if_ready()

    def on_request(self, message: PayloadEventRequest) -> None:
        try:
            event = convert.event_from_request(message)
        except ScenarioError as error:
            self.get_logger().error(f"refused: {error}")
            return
        if event.id in self.request_ids:
            self.get_logger().warning(f"ignoring a second request with id {event.id!r}")
            return
        self.request_ids.add(event.id)
        self.run.request([event])
        self.get_logger().info(f"event request {event.id!r} scheduled ({len(self.request_ids)} received)")

    # ---------------------------------------------------------------- stepping
    def step_if_ready(self) -> None:
        while self.started and self.exit_code is None and (self.run.step + 1) in self.commands:
            self.advance(self.commands.pop(self.run.step + 1))

    def on_paced_tick(self) -> None:
        if self.started and self.exit_code is None:
            self.advance(self.latest)

    def advance(self, controls: Controls) -> None:
        report = self.run.advance(controls)
        for refusal in report.refusals:
            self.get_logger().error(f"event {refusal.id!r} refused at t = {refusal.time:.6f} s: {refusal.reason}")
        self.publish_state(report)
        if self.run.status is not RunStatus.RUNNING:
            self.finish()
        if self.progress_interval > 0.0:
            now = time.monotonic()
            if now - self.last_progress >= self.progress_interval or self.exit_code is not None:
                self.last_progress = now
                print(f"PROGRESS {self.run.time_ns / 1e9:.3f} {self.run.event_count}", flush=True)

    def publish_state(self, report: StepReport | None = None) -> None:
        messages = outbox.boundary_messages(self.run, report)
        # The state first: the controller waits for it, and every publish before it would delay the loop.
        messages.sort(key=lambda message: message[0] is not topics.STATE)
        for topic, fields in messages:
            self.publishers_by_topic[topic.name].publish(self.encoders[topic.name](fields))

    def finish(self) -> None:
        loop_wall = time.monotonic() - self.started_wall
        for name, publisher in self.publishers_by_topic.items():
            if not publisher.wait_for_all_acked(Duration(seconds=ACK_TIMEOUT_S)):
                self.get_logger().warning(f"{name}: not every subscriber acknowledged the last messages")
        # Fast DDS acknowledges on its heartbeat period, so the wait is about a second whatever the run's
        # length: it is reported apart from the loop's rate.
        ack_wall = time.monotonic() - self.started_wall - loop_wall
        status = self.run.status
        self.get_logger().info(
            f"run {status.value} at step {self.run.step}, t = {self.run.time_ns / 1e9:.3f} s; "
            f"{self.run.step} steps in {loop_wall:.3f} s wall ({self.run.step / loop_wall:.1f} steps/s), "
            f"then {ack_wall:.3f} s for every subscriber to acknowledge the last messages"
        )
        self.exit_code = EXIT_OK if status is RunStatus.COMPLETED else EXIT_FAILED


def main(argv: Sequence[str] | None = None) -> int:
    return run_node(NODE_NAME, __doc__ or "", PARAMETERS, DynamicsNode, argv)


if __name__ == "__main__":
    sys.exit(main())
