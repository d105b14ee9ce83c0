"""A bare rclpy round trip, the baseline of bench_nodes.py: `ping N` times N echoes of `pong`.

Run as two processes: `python benchmarks/pingpong_peer.py pong` and `python benchmarks/pingpong_peer.py ping N`.
Both use TetherCommand messages, reliable, on /bench/ping and /bench/pong, and the executor the nodes use.
"""

from __future__ import annotations

import sys
import time

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from tether_msgs.msg import TetherCommand

from tether_ros.nodes.common import make_executor

QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
WARM_UP = 500
"""Round trips before the timed ones (the first ones pay for discovery and page faults)."""


def pong() -> None:
    node = Node("bench_pong")
    publisher = node.create_publisher(TetherCommand, "/bench/pong", QOS)
    node.create_subscription(TetherCommand, "/bench/ping", publisher.publish, QOS)
    executor = make_executor()
    executor.add_node(node)
    while rclpy.ok():
        executor.spin_once(timeout_sec=0.1)


def ping(count: int) -> None:
    node = Node("bench_ping")
    publisher = node.create_publisher(TetherCommand, "/bench/ping", QOS)
    received: list[int] = []

    def on_pong(message: TetherCommand) -> None:
        received.append(message.step)

    node.create_subscription(TetherCommand, "/bench/pong", on_pong, QOS)
    executor = make_executor()
    executor.add_node(node)
    while publisher.get_subscription_count() < 1 or node.count_publishers("/bench/pong") < 1:
        executor.spin_once(timeout_sec=0.05)
    time.sleep(0.5)  # let discovery settle in both directions
    message = TetherCommand()

    def round_trip(step: int) -> None:
        message.step = step
        publisher.publish(message)
        while not received or received[-1] != step:
            executor.spin_once(timeout_sec=1.0)

    for step in range(WARM_UP):
        round_trip(step)
    started = time.monotonic()
    for step in range(WARM_UP, WARM_UP + count):
        round_trip(step)
    elapsed = time.monotonic() - started
    print(f"ROUNDTRIPS {count} {elapsed:.6f}", flush=True)


def main() -> None:
    rclpy.init()
    try:
        if sys.argv[1] == "pong":
            pong()
        else:
            ping(int(sys.argv[2]))
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if rclpy.ok():
            rclpy.shutdown()


if __name__ == "__main__":
    main()
