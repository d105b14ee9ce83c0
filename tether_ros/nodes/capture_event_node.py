"""capture_event_node: turns the scenario's event schedule into PayloadEventRequests, and forwards ad hoc ones.

At start it publishes one request per scheduled event of the scenario (captures, losses and releases, at a
time or on a trigger: perigee, end 1 up, end 1 down) on /tether/event_requests, reliable and transient
local, so that a dynamics node started later still receives them; the dynamics node locates the exact
instant. At run time, a request published on ``~/request`` is checked (kind, end, trigger, masses, finite
velocities, an id of at most ``MAX_EVENT_ID_CHARS`` characters not requested before, only the fields its
kind and velocity mode read, a time trigger not in the past) and forwarded stamped with the current
simulation time, or refused with the reason in the log. The service ``~/request_event``
(``tether_msgs/srv/RequestPayloadEvent``) does the same and answers whether the request was accepted, why
not, and its id. At most ``max_pending_requests`` requests (scheduled and ad hoc; default and at most
``MAX_EVENTS``, 1000) may be pending, forwarded and not yet applied (:mod:`tether_ros.nodes.pending_requests`).
It logs every applied event reported on /tether/events.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence

from tether_msgs.msg import PayloadEventReport, PayloadEventRequest
from tether_msgs.srv import RequestPayloadEvent

from tether_ros import convert, topics
from tether_ros.core.constants import NANOSECONDS_PER_SECOND
from tether_ros.core.scenario.bounds import MAX_EVENTS
from tether_ros.core.scenario.schema import ScenarioError
from tether_ros.nodes.common import SimulationTimeNode, declare, run_node
from tether_ros.nodes.common import scenario_parameter as load_scenario_parameter
from tether_ros.nodes.errors import NodeError
from tether_ros.nodes.pending_requests import PendingRequests
from tether_ros.nodes.rclpy_qos import to_rclpy

NODE_NAME = "capture_event_node"
REQUEST_TOPIC = "~/request"
REQUEST_SERVICE = "~/request_event"


class RequestRefusedError(NodeError, ValueError):
    """An ad hoc event request that is not forwarded; the message says why."""


PARAMETERS = (
    ("scenario", "path of the scenario YAML whose `events` are the schedule"),
    ("publish_schedule", "publish the scenario's scheduled events at start (default true)"),
    ("max_pending_requests", f"event requests pending (not yet applied) at most (default and at most {MAX_EVENTS})"),
)


class CaptureEventNode(SimulationTimeNode):
    def __init__(self) -> None:
        super().__init__(NODE_NAME)
        scenario = load_scenario_parameter(self)
        publish_schedule = declare(self, "publish_schedule", True, "publish the scenario's events at start")
        limit = declare(
            self, "max_pending_requests", MAX_EVENTS, "requests pending at most", minimum=1, maximum=MAX_EVENTS
        )
        self.pending = PendingRequests(limit)
        self.publisher = self.create_publisher(
            PayloadEventRequest, topics.EVENT_REQUESTS.name, to_rclpy(topics.EVENT_REQUESTS.qos)
        )
        self.create_subscription(PayloadEventRequest, REQUEST_TOPIC, self.on_ad_hoc, to_rclpy(topics.COMMAND.qos))
        self.create_service(RequestPayloadEvent, REQUEST_SERVICE, self.on_request_service)
        # The dynamics node ignores a second request with an id it holds: refused here with the reason instead.
        self.requested_ids = {event.id for event in scenario.events} if publish_schedule else set()
        self.create_subscription(PayloadEventReport, topics.EVENTS.name, self.on_report, to_rclpy(topics.EVENTS.qos))
        if publish_schedule:
            for event in scenario.events:
                self.pending.add(event.id, event.group)
                fields = convert.event_request_fields(event, 0)
                self.publisher.publish(convert.fill_rclpy(PayloadEventRequest(), fields))
            self.get_logger().info(f"published {len(scenario.events)} scheduled event requests")

    def forward(self, message: PayloadEventRequest) -> str:
        """Check and forward an ad hoc request; its id. Raises RequestRefusedError saying why it is refused."""
        try:
            event = convert.event_from_request(message)
        except ScenarioError as error:
            raise RequestRefusedError(str(error)) from None
        if event.id in self.requested_ids:
            raise RequestRefusedError(f"event request {event.id!r}: id: already requested (ids must be unique)")
        now_ns = self.get_clock().now().nanoseconds
        if event.trigger == "time" and round(event.time * NANOSECONDS_PER_SECOND) < now_ns:
            # The dynamics node would apply it at once, later than asked, without a word.
            raise RequestRefusedError(
                f"event request {event.id!r}: time: {event.time:.6g} s has passed (the run is at t = "
                f"{now_ns / NANOSECONDS_PER_SECOND:.3f} s): a time trigger must be at or after the present time"
            )
        if refusal := self.pending.refusal():
            raise RequestRefusedError(f"event request {event.id!r}: {refusal}")
        self.requested_ids.add(event.id)
        self.pending.add(event.id, event.group)
        fields = convert.event_request_fields(event, now_ns)
        self.publisher.publish(convert.fill_rclpy(PayloadEventRequest(), fields))
        self.get_logger().info(f"forwarded ad hoc request {event.id!r} ({event.kind} at end {event.end})")
        return event.id

    def on_ad_hoc(self, message: PayloadEventRequest) -> None:
        try:
            self.forward(message)
        except RequestRefusedError as error:
            self.get_logger().error(f"refused: {error}")

    def on_request_service(
        self, request: RequestPayloadEvent.Request, response: RequestPayloadEvent.Response
    ) -> RequestPayloadEvent.Response:
        response.id = request.request.id
        try:
            response.id = self.forward(request.request)
        except RequestRefusedError as error:
            self.get_logger().error(f"refused: {error}")
            response.accepted, response.reason = False, str(error)
        else:
            response.accepted, response.reason = True, ""
        return response

    def on_report(self, report: PayloadEventReport) -> None:
        self.pending.applied(report.id)
        self.get_logger().info(
            f"applied {report.id!r} at t = {report.time:.6f} s: spin {report.spin_rate_before:.7f} -> "
            f"{report.spin_rate_after:.7f} rad/s, dissipated {report.energy_dissipated:.3e} J"
        )


def main(argv: Sequence[str] | None = None) -> int:
    return run_node(NODE_NAME, __doc__ or "", PARAMETERS, CaptureEventNode, argv)


if __name__ == "__main__":
    sys.exit(main())
