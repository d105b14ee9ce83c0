"""foxglove_bridge: serves a run's topics live to Foxglove, through an embedded foxglove-sdk WebSocket server.

Every topic of the run (the project's for its tether ``model``, ``/diagnostics``) is subscribed raw and its
CDR bytes are handed to a :class:`tether_ros.live_view.LiveView`, which logs them unchanged with the type's
ROS 2 schema and derives the 3-D panel's frames (``/tf``) and scene (``/tether/scene``). The server binds
to ``host`` (127.0.0.1 by default) and ``port`` (0: any free port); the node prints
``FOXGLOVE ws://HOST:PORT`` on stdout once it listens, for ``tether sim --foxglove`` to tell the user.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Sequence
from typing import Any

from tether_ros import topics
from tether_ros.core.registry import DEFAULT_MODEL, MODELS
from tether_ros.live_view.server import DEFAULT_HOST, LiveView, LiveViewError
from tether_ros.nodes import health
from tether_ros.nodes.common import NodeConfigurationError, TetherNode, declare, message_class, run_node
from tether_ros.nodes.rclpy_qos import to_rclpy
from tether_ros.runner.protocol import FOXGLOVE_DEFAULT_PORT, FOXGLOVE_PREFIX

NODE_NAME = "foxglove_bridge"
DEFAULT_PORT = FOXGLOVE_DEFAULT_PORT


def served_topics(model: str) -> tuple[tuple[str, str, Any], ...]:
    """(name, type, rclpy QoS) of each topic served for a run of tether ``model``: a rigid run has no shape."""
    run = tuple((topic.name, topic.type_name, to_rclpy(topic.qos)) for topic in topics.run_topics(model))
    return (*run, (health.DIAGNOSTICS_TOPIC, "diagnostic_msgs/msg/DiagnosticArray", health.DIAGNOSTICS_QOS))


PARAMETERS = (
    ("host", "address the WebSocket server binds to (default 127.0.0.1: this machine only)"),
    ("port", f"TCP port of the WebSocket server (0: any free one; default {DEFAULT_PORT})"),
    ("model", f"the run's tether model, {' or '.join(MODELS)}: which topics it has (default {DEFAULT_MODEL})"),
)


class FoxgloveBridge(TetherNode):
    def __init__(self) -> None:
        super().__init__(NODE_NAME)
        host = declare(self, "host", DEFAULT_HOST, "address the server binds to")
        port = declare(self, "port", DEFAULT_PORT, "TCP port of the server (0: any free one)", maximum=65535)
        model = declare(self, "model", DEFAULT_MODEL, "the run's tether model")
        if model not in MODELS:
            raise NodeConfigurationError(f"parameter 'model' must be one of {', '.join(MODELS)}, got {model!r}")
        served = served_topics(model)
        try:
            self.view = LiveView(host, port, {name: type_name for name, type_name, _ in served})
        except LiveViewError as error:
            raise NodeConfigurationError(f"parameter 'port': {error}") from None
        for name, type_name, qos in served:
            self.create_subscription(message_class(type_name), name, self._forward(name), qos, raw=True)
        print(f"{FOXGLOVE_PREFIX}{self.view.url}", flush=True)

    def _forward(self, topic: str) -> Callable[[bytes], None]:
        def on_message(data: bytes) -> None:
            self.view.log(topic, data)

        return on_message

    def on_shutdown(self) -> None:
        self.view.stop()


def main(argv: Sequence[str] | None = None) -> int:
    return run_node(NODE_NAME, __doc__ or "", PARAMETERS, FoxgloveBridge, argv)


if __name__ == "__main__":
    sys.exit(main())
