"""capture_event_node: turns the scenario's event schedule into PayloadEventRequests, and forwards ad hoc ones.

At start it publishes one request per scheduled event of the scenario (captures, losses and releases, at a
time or on a trigger: perigee, end 1 up, end 1 down) on /tether/event_requests, reliable and transient
local, so that a dynamics node started later still receives them; the dynamics node locates the exact
instant. At run time, a request published on ``~/request`` is checked (kind, end, trigger, masses, finite
velocities) and forwarded stamped with the current simulation time, or refused with the reason in the log.
It logs every applied event reported on /tether/events.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence

from rclpy.node import Node
from rclpy.parameter import Parameter
from tether_msgs.msg import PayloadEventReport, PayloadEventRequest

from tether_ros import convert, topics
from tether_ros.bags.rclpy_qos import to_rclpy
from tether_ros.core.scenario import ScenarioError
from tether_ros.nodes.common import declare, run_node
from tether_ros.nodes.common import scenario_parameter as load_scenario_parameter

NODE_NAME = "capture_event_node"

PARAMETERS = (
    ("scenario", "path of the scenario YAML whose `events` are the schedule"),
    ("publish_schedule", "publish the scenario's scheduled events at start (default true)"),
)


class CaptureEventNode(Node):
    def __init__(self) -> None:
        super().__init__(NODE_NAME, parameter_overrides=[Parameter("use_sim_time", Parameter.Type.BOOL, True)])
        scenario = load_scenario_parameter(self)
        publish_schedule = declare(self, "publish_schedule", True, "publish the scenario's events at start")
        self.publisher = self.create_publisher(
            PayloadEventRequest, topics.EVENT_REQUESTS.name, to_rclpy(topics.EVENT_REQUESTS.qos)
        )
        self.create_subscription(PayloadEventRequest, "~/request", self.on_ad_hoc, to_rclpy(topics.COMMAND.qos))
        self.create_subscription(PayloadEventReport, topics.EVENTS.name, self.on_report, to_rclpy(topics.EVENTS.qos))
        if publish_schedule:
            for event in scenario.events:
                fields = convert.event_request_fields(event, 0)
                self.publisher.publish(convert.fill_rclpy(PayloadEventRequest(), fields))
            self.get_logger().info(f"published {len(scenario.events)} scheduled event requests")

    def on_ad_hoc(self, message: PayloadEventRequest) -> None:
        try:
            event = convert.event_from_request(message)
        except ScenarioError as error:
            self.get_logger().error(f"refused: {error}")
            return
        fields = convert.event_request_fields(event, self.get_clock().now().nanoseconds)
        self.publisher.publish(convert.fill_rclpy(PayloadEventRequest(), fields))
        self.get_logger().info(f"forwarded ad hoc request {event.id!r} ({event.kind} at end {event.end})")

    def on_report(self, report: PayloadEventReport) -> None:
        self.get_logger().info(
            f"applied {report.id!r} at t = {report.time:.6f} s: spin {report.spin_rate_before:.7f} -> "
            f"{report.spin_rate_after:.7f} rad/s, dissipated {report.energy_dissipated:.3e} J"
        )


def main(argv: Sequence[str] | None = None) -> int:
    return run_node(NODE_NAME, __doc__ or "", PARAMETERS, CaptureEventNode, argv)


if __name__ == "__main__":
    sys.exit(main())
