"""Player node: republishes a bag's messages with their recorded QoS, as ``ros2 bag play``.

Messages are published as recorded CDR bytes in log-time order, paced by their log times
divided by ``rate`` (0: as fast as possible), from ``start_offset_s`` to ``end_offset_s``
after the bag's start, optionally looping. ``/clock`` is republished from the bag; a bag
without it gets a ``/clock`` built from the log times (``publish_clock``). Before it starts
the player can wait for subscribers, and before it exits it waits until reliable
subscribers have acknowledged every message.

    ros2 run tether_ros player --ros-args -p bag:=bags/run1 -p rate:=10.0
"""

from __future__ import annotations

import signal
import sys
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import FrameType
from typing import Any

import rclpy
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor  # type: ignore[import-untyped]
from rclpy.duration import Duration
from rclpy.exceptions import ParameterUninitializedException
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from rclpy.utilities import try_shutdown

from tether_ros import topics
from tether_ros.bags.errors import BagError
from tether_ros.bags.reader import BagReader
from tether_ros.core.constants import NANOSECONDS_PER_SECOND
from tether_ros.nodes.common import ACK_TIMEOUT_S, TetherNode, message_class, parse_help
from tether_ros.nodes.errors import NodeError
from tether_ros.nodes.rclpy_qos import publisher_for_recorded
from tether_ros.runner.pacing import MAX_SLEEP_S
from tether_ros.runner.protocol import EXIT_FAILED, EXIT_USAGE, PLAYER_MAX_SECONDS

NODE_NAME = "player"
GRAPH_POLL_S = 0.05


class PlayerError(NodeError, BagError):
    """The player cannot play the bag as asked."""


class SubscriberWaitError(PlayerError):
    """``wait_for_topics`` ran out of ``wait_timeout_s`` with a topic still without a subscriber: nothing is
    played (``tether sim --wait-for`` gives up the same way)."""


@dataclass(frozen=True)
class PlaySettings:
    bag: Path
    rate: float  # playback speed factor; 0 plays as fast as possible
    start_offset_s: float
    end_offset_s: float  # 0: to the end
    topics: tuple[str, ...]  # empty: every topic of the bag
    loop: bool
    publish_clock: bool
    wait_for_topics: tuple[str, ...]  # before playing, wait until each has a subscriber
    wait_timeout_s: float
    queue_depth: int


class Player(TetherNode):
    """The player node; :meth:`play` publishes the bag once (or until stopped when looping)."""

    def __init__(
        self, stop: threading.Event | None = None, tap: Callable[[str, bytes], None] | None = None, **node_options: Any
    ) -> None:
        super().__init__(NODE_NAME, **node_options)
        self.tap = tap
        """Also given every message published (its topic and CDR bytes): ``tether play --foxglove``."""
        self.settings = self._declare_settings()
        self.stop = stop or threading.Event()
        self.reader = BagReader(self.settings.bag)
        self.reader.require_intact()  # a damaged chunk is refused, never republished
        bag_topics = self.reader.topics
        played = self.settings.topics or tuple(bag_topics)
        for topic in played:
            self.reader.topic(topic)  # raises, naming the bag's topics
        for topic in self.settings.wait_for_topics:
            if topic not in played:
                raise PlayerError(f"wait_for_topics names {topic}, which is not played")
        self.topics = played
        self.published = 0
        self._bag_publishers: dict[str, Any] = {}
        for topic in played:
            recorded = bag_topics[topic]
            cls = message_class(recorded.type)
            if cls is None:
                raise PlayerError(f"type {recorded.type} of {topic} is not installed")
            qos = publisher_for_recorded(recorded.offered_qos_profiles, self.settings.queue_depth)
            self._bag_publishers[topic] = self.create_publisher(cls, topic, qos)
        self._clock_class: Any = message_class(topics.CLOCK.type_name)
        self._clock_publisher: Any = None
        if self.settings.publish_clock and topics.CLOCK.name not in played:
            qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10, reliability=ReliabilityPolicy.RELIABLE)
            self._clock_publisher = self.create_publisher(self._clock_class, topics.CLOCK.name, qos)

    def _declare(self, name: str, default: Any, description: str, **limits: Any) -> Any:
        descriptor = ParameterDescriptor(description=description, read_only=True, **limits)
        return self.declare_parameter(name, default, descriptor).value

    def _declare_settings(self) -> PlaySettings:
        non_negative = [FloatingPointRange(from_value=0.0, to_value=PLAYER_MAX_SECONDS)]
        bag = self._declare("bag", "", "bag directory to play (required)")
        if not bag:
            raise PlayerError("parameter bag (the bag directory to play) is required")
        topics = self._declare_list("topics", "topics to play (default: every topic)")
        wait_for_topics = self._declare_list("wait_for_topics", "before playing, wait until each has a subscriber")
        return PlaySettings(
            bag=Path(bag),
            rate=self._declare(
                "rate", 1.0, "playback speed factor (0: as fast as possible)", floating_point_range=non_negative
            ),
            start_offset_s=self._declare(
                "start_offset_s", 0.0, "start this far after the bag's start", floating_point_range=non_negative
            ),
            end_offset_s=self._declare(
                "end_offset_s",
                0.0,
                "stop this far after the bag's start (0: at the end)",
                floating_point_range=non_negative,
            ),
            topics=topics,
            loop=self._declare("loop", False, "play again from the start when the end is reached"),
            publish_clock=self._declare("publish_clock", True, "publish /clock from log times if the bag has none"),
            wait_for_topics=wait_for_topics,
            wait_timeout_s=self._declare(
                "wait_timeout_s", 10.0, "longest wait for subscribers (0: no limit)", floating_point_range=non_negative
            ),
            queue_depth=self._declare(
                "queue_depth",
                1000,
                "publisher depth (keep last): messages a slow reliable subscriber may lag behind",
                integer_range=[IntegerRange(from_value=1, to_value=1_000_000)],
            ),
        )

    def _declare_list(self, name: str, description: str) -> tuple[str, ...]:
        descriptor = ParameterDescriptor(description=description, read_only=True)
        self.declare_parameter(name, Parameter.Type.STRING_ARRAY, descriptor)
        try:
            return tuple(self.get_parameter(name).value)
        except ParameterUninitializedException:
            return ()

    def wait_for_subscribers(self) -> None:
        """Return once each of ``wait_for_topics`` has a subscriber, or a stop is requested; raise
        :class:`SubscriberWaitError` after ``wait_timeout_s`` (0: no limit, as for ``tether sim``)."""
        waiting = [self._bag_publishers[t] for t in self.settings.wait_for_topics]
        timeout_s = self.settings.wait_timeout_s
        deadline = time.monotonic() + timeout_s if timeout_s > 0 else None
        while not self.stop.is_set() and (deadline is None or time.monotonic() < deadline):
            if all(p.get_subscription_count() > 0 for p in waiting):
                return
            time.sleep(GRAPH_POLL_S)
        if self.stop.is_set():
            return
        missing = [p.topic_name for p in waiting if p.get_subscription_count() == 0]
        raise SubscriberWaitError(
            f"no subscriber on {', '.join(missing)} within {timeout_s:g} s (--wait-timeout, parameter "
            f"wait_timeout_s); nothing was played"
        )

    def _window_ns(self) -> tuple[int, int | None]:
        start = self.reader.metadata.starting_time_ns
        begin = start + round(self.settings.start_offset_s * NANOSECONDS_PER_SECOND)
        end = start + round(self.settings.end_offset_s * NANOSECONDS_PER_SECOND) + 1
        return begin, end if self.settings.end_offset_s > 0 else None

    def _pace(self, wall_start: float, first_ns: int, log_time_ns: int) -> None:
        if self.settings.rate <= 0:
            return
        target = wall_start + (log_time_ns - first_ns) / NANOSECONDS_PER_SECOND / self.settings.rate
        while not self.stop.is_set() and (delay := target - time.monotonic()) > 0:
            time.sleep(min(delay, MAX_SLEEP_S))

    def _publish_clock(self, log_time_ns: int) -> None:
        clock = self._clock_class()
        clock.clock.sec, clock.clock.nanosec = divmod(log_time_ns, NANOSECONDS_PER_SECOND)
        self._clock_publisher.publish(clock)

    def play_once(self) -> int:
        """Publish the window once; returns how many messages were published."""
        begin, end = self._window_ns()
        wall_start = time.monotonic()
        published = 0
        last_clock_ns: int | None = None
        for message in self.reader.raw_messages(self.topics, begin, end):
            if self.stop.is_set():
                break
            self._pace(wall_start, begin, message.log_time_ns)
            if self._clock_publisher is not None and message.log_time_ns != last_clock_ns:
                self._publish_clock(message.log_time_ns)
                last_clock_ns = message.log_time_ns
            self._bag_publishers[message.topic].publish(message.data)
            if self.tap is not None:
                self.tap(message.topic, message.data)
            published += 1
        self.published += published
        return published

    def play(self) -> int:
        self.wait_for_subscribers()
        while True:
            if self.play_once() == 0 and self.settings.loop and not self.stop.is_set():
                raise PlayerError(
                    f"nothing to loop over: the window {self.settings.start_offset_s:g} s to "
                    f"{self.settings.end_offset_s or 'the end'} of {self.settings.bag} holds no message played"
                )
            if not self.settings.loop or self.stop.is_set():
                break
        self.wait_for_acknowledgements()
        return self.published

    def wait_for_acknowledgements(self) -> None:
        for publisher in [*self._bag_publishers.values(), self._clock_publisher]:
            if publisher is not None and not publisher.wait_for_all_acked(Duration(seconds=ACK_TIMEOUT_S)):
                self.get_logger().warning(f"{publisher.topic_name}: not every message was acknowledged")


def _spun_while(node: Node, work: Callable[[], int]) -> int:
    """``work()`` while an executor thread answers ``node``'s services (its parameters: ``ros2 param get``)."""
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    spinner = threading.Thread(target=executor.spin, name="player services", daemon=True)
    spinner.start()
    try:
        return work()
    finally:
        executor.shutdown()
        spinner.join()


def run(
    args: list[str] | None = None,
    parameter_overrides: Sequence[Parameter] = (),
    tap: Callable[[str, bytes], None] | None = None,
) -> int:
    """Play a bag in this process; SIGINT and SIGTERM stop it cleanly. Returns an exit status."""
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    stop = threading.Event()

    def request_stop(signum: int, frame: FrameType | None) -> None:
        del signum, frame
        stop.set()

    previous = {sig: signal.signal(sig, request_stop) for sig in (signal.SIGINT, signal.SIGTERM)}
    player: Player | None = None
    try:
        player = Player(stop, tap, parameter_overrides=list(parameter_overrides))
        published = _spun_while(player, player.play)
        player.get_logger().info(f"published {published} messages from {player.settings.bag}")
    except SubscriberWaitError as error:
        print(f"player: {error}", file=sys.stderr, flush=True)
        return EXIT_FAILED
    except BagError as error:
        print(f"player: error: {error}", file=sys.stderr, flush=True)
        return EXIT_USAGE
    finally:
        if player is not None:
            player.destroy_node()
        try_shutdown()
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    return 0


HELP_PARAMETERS = (
    ("bag", "bag directory to play"),
    ("rate", "playback rate factor (0: as fast as possible)"),
    ("start_offset_s", "start this far after the bag's start"),
    ("end_offset_s", "stop this far after the bag's start (0: at the end)"),
    ("topics", "topics to play (default: all)"),
    ("loop", "play again from the start when the end is reached"),
    ("publish_clock", "publish /clock from log times if the bag has none"),
    ("wait_for_topics", "before playing, wait until each has a subscriber (none in time: exit 1, nothing played)"),
    ("wait_timeout_s", "longest wait for subscribers, 0 for no limit"),
    ("queue_depth", "publisher depth (keep last)"),
)


def main(args: list[str] | None = None) -> int:
    """Entry point of ``ros2 run tether_ros player``."""
    ros_arguments = parse_help("player", __doc__ or "", HELP_PARAMETERS, args)
    return run(["player", *ros_arguments])


if __name__ == "__main__":
    raise SystemExit(main())
