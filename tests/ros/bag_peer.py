"""Publisher and subscriber processes for the recorder and player tests.

    python -m tests.ros.bag_peer publish --count N --rate-hz R [--latched K] [--timeout-s T]
    python -m tests.ros.bag_peer subscribe --expect N [--timeout-s T]

`publish` first offers K latched /tether/events (reliable, transient local) and prints
"latched", waits until /tether/state and /clock have a subscriber, then publishes N /clock and N
/tether/state messages (state step i, stamp i * 10 ms) at R Hz, waits until they are
acknowledged and prints "published N". `subscribe` receives /tether/state until it has N
messages (or the timeout) and prints {"steps": [...], "stamps_ns": [...], "events": [...]} as JSON.
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import rclpy
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from tether_msgs.msg import PayloadEventReport, TetherState

STEP_NS = 10_000_000
NANOSECONDS_PER_SECOND = 1_000_000_000
SPIN_S = 0.01


def _qos(depth: int, latched: bool = False) -> QoSProfile:
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=depth,
        reliability=ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE,
    )


def _stamp(message: object, time_ns: int) -> None:
    stamp = message.header.stamp  # type: ignore[attr-defined]
    stamp.sec, stamp.nanosec = divmod(time_ns, NANOSECONDS_PER_SECOND)


def publish(node: Node, count: int, rate_hz: float, latched: int, timeout_s: float) -> int:
    events = node.create_publisher(PayloadEventReport, "/tether/events", _qos(max(latched, 1), latched=True))
    for index in range(latched):
        event = PayloadEventReport(id=f"event{index}")
        _stamp(event, index)
        events.publish(event)
    print("latched", flush=True)
    clock = node.create_publisher(Clock, "/clock", _qos(max(count, 1)))
    states = node.create_publisher(TetherState, "/tether/state", _qos(max(count, 1)))
    deadline = time.monotonic() + timeout_s
    while states.get_subscription_count() == 0 or clock.get_subscription_count() == 0:
        if time.monotonic() > deadline:
            print("no subscriber", file=sys.stderr)
            return 1
        rclpy.spin_once(node, timeout_sec=SPIN_S)
    period_s = 1.0 / rate_hz
    start = time.monotonic()
    for step in range(count):
        time_ns = step * STEP_NS
        tick = Clock()
        tick.clock.sec, tick.clock.nanosec = divmod(time_ns, NANOSECONDS_PER_SECOND)
        clock.publish(tick)
        state = TetherState(step=step, r=7.0e6 + step)
        _stamp(state, time_ns)
        states.publish(state)
        if (delay := start + (step + 1) * period_s - time.monotonic()) > 0:
            time.sleep(delay)
    acknowledged = all(p.wait_for_all_acked(Duration(seconds=timeout_s)) for p in (clock, states, events))
    print(f"published {count}", flush=True)
    return 0 if acknowledged else 1


def subscribe(node: Node, expect: int, timeout_s: float) -> int:
    steps: list[int] = []
    stamps: list[int] = []
    events: list[str] = []

    def on_state(message: TetherState) -> None:
        steps.append(int(message.step))
        stamps.append(message.header.stamp.sec * NANOSECONDS_PER_SECOND + message.header.stamp.nanosec)

    node.create_subscription(TetherState, "/tether/state", on_state, _qos(10_000))

    def on_event(message: PayloadEventReport) -> None:
        events.append(message.id)

    node.create_subscription(PayloadEventReport, "/tether/events", on_event, _qos(100, True))
    print("subscribed", flush=True)
    deadline = time.monotonic() + timeout_s
    while len(steps) < expect and time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=SPIN_S)
    for _ in range(20):  # anything beyond the expected count would be a duplicate
        rclpy.spin_once(node, timeout_sec=SPIN_S)
    json.dump({"steps": steps, "stamps_ns": stamps, "events": events}, sys.stdout)
    return 0 if len(steps) >= expect else 1


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("role", choices=("publish", "subscribe"))
    parser.add_argument("--count", type=int, default=0)
    parser.add_argument("--rate-hz", type=float, default=100.0)
    parser.add_argument("--latched", type=int, default=0)
    parser.add_argument("--expect", type=int, default=0)
    parser.add_argument("--timeout-s", type=float, default=30.0)
    args = parser.parse_args()
    rclpy.init()
    node = rclpy.create_node(f"bag_peer_{args.role}")
    try:
        if args.role == "publish":
            return publish(node, args.count, args.rate_hz, args.latched, args.timeout_s)
        return subscribe(node, args.expect, args.timeout_s)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    sys.exit(main())
