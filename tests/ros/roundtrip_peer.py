"""One side of the message round-trip test, run as its own process.

    python -m tests.ros.roundtrip_peer publish   --timeout-s T [--type NAME ...] [--topic-prefix P]
    python -m tests.ros.roundtrip_peer subscribe --timeout-s T [--type NAME ...] [--topic-prefix P]

`publish` offers one sample of every selected tether_msgs type (all by default) (reliable, transient local, so a late
subscriber still gets it) and republishes it until the timeout. `subscribe` waits for one message
of every selected type, prints {type: {field path: value}} as JSON on stdout and exits 0, or exits 1 naming
the missing types when the timeout passes first.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from typing import Any

import rclpy
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.utilities import try_shutdown

from tests.ros.message_samples import flatten, message_class, message_type_names, sample_message

QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
REPUBLISH_PERIOD_S = 0.2
SPIN_PERIOD_S = 0.05


def _topic(prefix: str, type_name: str) -> str:
    return f"{prefix}/{type_name}"


def publish(node: Node, type_names: list[str], prefix: str, timeout_s: float) -> int:
    publishers = [
        (node.create_publisher(message_class(name), _topic(prefix, name), QOS), sample_message(name))
        for name in type_names
    ]
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        for publisher, message in publishers:
            publisher.publish(message)
        rclpy.spin_once(node, timeout_sec=REPUBLISH_PERIOD_S)
    return 0


def subscribe(node: Node, type_names: list[str], prefix: str, timeout_s: float) -> int:
    received: dict[str, dict[str, Any]] = {}

    def keep(type_name: str) -> Any:
        return lambda message: received.setdefault(type_name, flatten(message))

    for name in type_names:
        node.create_subscription(message_class(name), _topic(prefix, name), keep(name), QOS)
    expected = set(type_names)
    deadline = time.monotonic() + timeout_s
    while set(received) != expected and time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=SPIN_PERIOD_S)
    missing = sorted(expected - set(received))
    if missing:
        print(f"no message received within {timeout_s} s for: {', '.join(missing)}", file=sys.stderr)
        return 1
    json.dump(received, sys.stdout)
    return 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("role", choices=("publish", "subscribe"))
    parser.add_argument("--type", dest="type_names", action="append", choices=message_type_names())
    parser.add_argument("--topic-prefix", default="/roundtrip")
    parser.add_argument("--timeout-s", type=float, required=True)
    args = parser.parse_args()
    rclpy.init()
    node = rclpy.create_node(f"roundtrip_{args.role}")
    try:
        role = publish if args.role == "publish" else subscribe
        return role(node, args.type_names or message_type_names(), args.topic_prefix, args.timeout_s)
    finally:
        node.destroy_node()
        try_shutdown()


if __name__ == "__main__":
    sys.exit(main())
