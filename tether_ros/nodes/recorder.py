"""Recorder node: writes topics (all by default) into a rosbag2 MCAP bag, as ``ros2 bag record``.

It subscribes with ``raw=True`` and writes the CDR bytes unchanged. Topics are discovered
periodically; each is subscribed with the QoS rosbag2 would request (reliable and transient
local only when every publisher offers them, so latched messages published before the recorder
started are recorded too), and the publishers' offered profiles are stored in the bag.

Times: log time is the receive time in simulation time, i.e. the latest ``/clock`` received, or the
message's own stamp when that is later (``time_source: system`` uses the wall clock instead); publish
time is the message's header stamp, or its log time when it has none. A log line (``/rosout``) is stamped
with the wall clock whatever ``use_sim_time`` says, so its stamp is not read: it is recorded at the
simulation time it arrived (its bytes, wall stamp included, are kept unchanged). SIGINT and SIGTERM close the bag
properly after taking what is already queued.

    ros2 run tether_ros recorder --ros-args -p output:=bags/run1 -p topics:="[/clock, /tether/state]"
"""

from __future__ import annotations

import signal
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from types import FrameType
from typing import Any

import rclpy
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor  # type: ignore[import-untyped]
from rclpy.clock import Clock, ClockType
from rclpy.exceptions import ParameterUninitializedException
from rclpy.executors import Executor
from rclpy.parameter import Parameter
from rclpy.signals import SignalHandlerOptions
from rclpy.utilities import try_shutdown

from tether_ros import topics
from tether_ros.bags.errors import BagError
from tether_ros.bags.metadata import SCENARIO_KEY, SCENARIO_NAME_KEY
from tether_ros.bags.stamps import leading_time_ns, starts_with_time
from tether_ros.bags.types import project_typestore
from tether_ros.bags.writer import COMPRESSIONS, DEFAULT_CHUNK_SIZE_BYTES, BagWriter, WriterOptions
from tether_ros.core.constants import NANOSECONDS_PER_SECOND
from tether_ros.nodes.common import SPIN_TIMEOUT_S, TetherNode, make_executor, message_class, parse_help
from tether_ros.nodes.rclpy_qos import from_rclpy, subscription_for_offers

NODE_NAME = "recorder"
DEFAULT_EXCLUDED = ["/rosout", "/parameter_events"]
TIME_SOURCES = ("clock", "system")
DRAIN_STEP_S = 0.05
DRAIN_LIMIT_S = 2.0  # after a stop request, take queued messages for at most this long
WALL_CLOCK_STAMPED = frozenset({"rcl_interfaces/msg/Log"})
"""Types whose leading stamp is the wall clock in every node (rcutils stamps log lines with the system
time): their stamp would put a bag of a simulated minute 57 years long."""


def default_output() -> str:
    return f"bags/recording_{time.strftime('%Y_%m_%d-%H_%M_%S')}"


@dataclass(frozen=True)
class RecorderParameter:
    """One read-only parameter of the node, as declared and as ``--help`` and docs/bags.md list it."""

    name: str
    default: Any  # a tuple for a string array
    description: str
    shown_default: str | None = None  # what the default means, when its value does not say
    integer_range: tuple[int, int] | None = None
    floating_point_range: tuple[float, float] | None = None

    @property
    def help_text(self) -> str:
        shown = self.shown_default if self.shown_default is not None else str(self.default)
        return f"{self.description} (default: {shown})"

    def descriptor(self) -> ParameterDescriptor:
        limits: dict[str, Any] = {}
        if self.integer_range is not None:
            limits["integer_range"] = [IntegerRange(from_value=self.integer_range[0], to_value=self.integer_range[1])]
        if self.floating_point_range is not None:
            low, high = self.floating_point_range
            limits["floating_point_range"] = [FloatingPointRange(from_value=low, to_value=high)]
        return ParameterDescriptor(description=self.help_text, read_only=True, **limits)


NON_NEGATIVE_S = (0.0, 1e9)
PARAMETERS: dict[str, RecorderParameter] = {
    parameter.name: parameter
    for parameter in (
        RecorderParameter(
            "output", "", "bag directory to create; never overwritten", shown_default="bags/recording_<date-time>"
        ),
        RecorderParameter("topics", (), "topics to record", shown_default="every topic"),
        RecorderParameter(
            "exclude", tuple(DEFAULT_EXCLUDED), "topics never recorded", shown_default=", ".join(DEFAULT_EXCLUDED)
        ),
        RecorderParameter(
            "time_source", "clock", "log time: clock (the latest /clock received) or system (the wall clock)"
        ),
        RecorderParameter("compression", "none", f"chunk compression: {' or '.join(COMPRESSIONS)}"),
        RecorderParameter(
            "chunk_size_bytes",
            DEFAULT_CHUNK_SIZE_BYTES,
            "MCAP chunk size; at most one chunk is lost if the recorder is killed",
            integer_range=(1, 2**31 - 1),
        ),
        RecorderParameter(
            "max_file_size_bytes",
            0,
            "split the bag into files of about this size, 0 for one file",
            integer_range=(0, 2**62),
        ),
        RecorderParameter(
            "max_file_duration_s",
            0.0,
            "split the bag into files of this much log time, 0 for one file",
            floating_point_range=NON_NEGATIVE_S,
        ),
        RecorderParameter(
            "queue_depth",
            1000,
            "subscription depth (keep last): messages held while the recorder is busy",
            integer_range=(1, 1_000_000),
        ),
        RecorderParameter(
            "flush_period_s",
            1.0,
            "write the chunk in progress at least this often (the most a killed recorder loses), 0 for when full",
            floating_point_range=NON_NEGATIVE_S,
        ),
        RecorderParameter(
            "discovery_period_s", 0.2, "how often to look for new topics", floating_point_range=(0.01, 60.0)
        ),
        RecorderParameter(
            "scenario_name", "", "name of the scenario, stored in the bag's custom_data", shown_default="none"
        ),
        RecorderParameter(
            "scenario_file",
            "",
            "scenario YAML file whose text is stored in the bag's custom_data",
            shown_default="none",
        ),
    )
}
"""Every parameter of the recorder: the node declares these, and ``--help`` lists them."""
HELP_PARAMETERS = tuple((parameter.name, parameter.help_text) for parameter in PARAMETERS.values())


@dataclass(frozen=True)
class RecorderSettings:
    output: Path
    topics: tuple[str, ...]  # empty: every topic
    exclude: tuple[str, ...]
    time_source: str
    queue_depth: int
    discovery_period_s: float
    flush_period_s: float
    writer: WriterOptions

    def wants(self, topic: str) -> bool:
        return topic not in self.exclude and (not self.topics or topic in self.topics)


class Recorder(TetherNode):
    """The recorder node; :meth:`close` must be called to finish the bag."""

    def __init__(self, **node_options: Any) -> None:
        super().__init__(NODE_NAME, **node_options)
        self.settings = self._declare_settings()
        self._writer = BagWriter(self.settings.output, self.settings.writer)
        self._store_scenario()
        self._writer.open()
        self._subscribed: dict[str, Any] = {}
        self._ignored: set[str] = set()
        self._clock_ns = 0
        self._discover()
        # Wall periods whatever use_sim_time says: on simulation time they stood still until the first /clock,
        # and a publisher waiting for the recorder's subscription before its first /clock waited for ever.
        wall = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(self.settings.discovery_period_s, self._discover, clock=wall)
        if self.settings.flush_period_s > 0:
            self.create_timer(self.settings.flush_period_s, self._writer.flush, clock=wall)
        self.get_logger().info(f"recording into {self.settings.output}")

    # ------------------------------------------------------------------ parameters
    def _declare(self, name: str) -> Any:
        """Declare parameter `name` of PARAMETERS and return its value (a tuple for a string array)."""
        parameter = PARAMETERS[name]
        descriptor = parameter.descriptor()
        if not isinstance(parameter.default, tuple):
            return self.declare_parameter(name, parameter.default, descriptor).value
        if parameter.default:
            return tuple(self.declare_parameter(name, list(parameter.default), descriptor).value)
        # An empty list has no type of its own: declare the type, and read "not set" as empty.
        self.declare_parameter(name, Parameter.Type.STRING_ARRAY, descriptor)
        try:
            return tuple(self.get_parameter(name).value)
        except ParameterUninitializedException:
            return ()

    def _declare_settings(self) -> RecorderSettings:
        output = self._declare("output")
        topics = self._declare("topics")
        exclude = self._declare("exclude")
        time_source = self._declare("time_source")
        if time_source not in TIME_SOURCES:
            raise BagError(f"parameter time_source must be one of {', '.join(TIME_SOURCES)}, got {time_source!r}")
        writer = WriterOptions(
            chunk_size_bytes=self._declare("chunk_size_bytes"),
            compression=self._declare("compression"),
            max_file_size_bytes=self._declare("max_file_size_bytes"),
            max_file_duration_ns=round(self._declare("max_file_duration_s") * NANOSECONDS_PER_SECOND),
        )
        return RecorderSettings(
            output=Path(output or default_output()),
            topics=topics,
            exclude=exclude,
            time_source=time_source,
            queue_depth=self._declare("queue_depth"),
            discovery_period_s=self._declare("discovery_period_s"),
            flush_period_s=self._declare("flush_period_s"),
            writer=writer,
        )

    def _store_scenario(self) -> None:
        name = self._declare("scenario_name")
        path = self._declare("scenario_file")
        if name:
            self._writer.set_custom_data(SCENARIO_NAME_KEY, name)
        if path:
            self._writer.set_custom_data(SCENARIO_KEY, Path(path).read_text("utf-8"))

    # ------------------------------------------------------------------ recording
    @property
    def message_count(self) -> int:
        return self._writer.message_count

    def _ignore(self, topic: str, reason: str) -> None:
        self._ignored.add(topic)
        self.get_logger().warning(f"not recording {topic}: {reason}")

    def _discover(self) -> None:
        store = project_typestore()
        for topic, type_names in self.get_topic_names_and_types():
            record = self.settings.wants(topic)
            if topic in self._subscribed or topic in self._ignored or not (record or topic == topics.CLOCK.name):
                continue
            if len(type_names) != 1:
                self._ignore(topic, f"published with several types {', '.join(type_names)}")
                continue
            type_name = type_names[0]
            cls = message_class(type_name)
            if type_name not in store.fielddefs or cls is None:
                self._ignore(topic, f"type {type_name} is unknown here")
                continue
            offers = [from_rclpy(info.qos_profile) for info in self.get_publishers_info_by_topic(topic)]
            if not offers:
                continue  # only subscribers so far: wait for a publisher to know its QoS
            if record:
                self._writer.add_topic(topic, type_name, offers)
            qos = subscription_for_offers(offers, self.settings.queue_depth)
            callback = self._callback(topic, type_name, record)
            self._subscribed[topic] = self.create_subscription(cls, topic, callback, qos, raw=True)
            if record:
                self.get_logger().info(f"recording {topic} ({type_name})")

    def _callback(self, topic: str, type_name: str, record: bool) -> Callable[[bytes], None]:
        is_clock = topic == topics.CLOCK.name
        stamped = starts_with_time(type_name) and type_name not in WALL_CLOCK_STAMPED
        system_time = self.settings.time_source == "system"
        writer = self._writer

        def on_message(data: bytes) -> None:
            stamp = leading_time_ns(data) if stamped else None
            if is_clock and stamp is not None:
                self._clock_ns = max(stamp, 0)
            if record:
                if system_time:
                    log_time = time.time_ns()
                else:
                    # A stamp ahead of the clock: the message's /clock is still on its way (the dynamics
                    # node publishes a step's state before that step's /clock, to spare the controller).
                    log_time = self._clock_ns if stamp is None else max(self._clock_ns, stamp)
                writer.write(topic, data, log_time, log_time if stamp is None or stamp < 0 else stamp)

        return on_message

    def drain(self, executor: Executor) -> None:
        """Take messages already queued, until none arrives for one step (or a time limit)."""
        deadline = time.monotonic() + DRAIN_LIMIT_S
        while time.monotonic() < deadline:
            before = self.message_count
            executor.spin_once(timeout_sec=DRAIN_STEP_S)
            if self.message_count == before:
                break

    def close(self) -> None:
        metadata = self._writer.close()
        self.get_logger().info(f"closed {self.settings.output}: {metadata.message_count} messages")


def main(args: list[str] | None = None) -> int:
    """Entry point of ``ros2 run tether_ros recorder``."""
    ros_arguments = parse_help("recorder", __doc__ or "", HELP_PARAMETERS, args)
    rclpy.init(args=["recorder", *ros_arguments], signal_handler_options=SignalHandlerOptions.NO)
    stop = threading.Event()

    def request_stop(signum: int, frame: FrameType | None) -> None:
        del signum, frame
        stop.set()

    signal.signal(signal.SIGINT, request_stop)
    signal.signal(signal.SIGTERM, request_stop)
    recorder: Recorder | None = None
    try:
        recorder = Recorder()
        executor = make_executor()
        executor.add_node(recorder)
        while not stop.is_set():
            executor.spin_once(timeout_sec=SPIN_TIMEOUT_S)
        recorder.drain(executor)
    except (BagError, OSError) as error:
        print(f"recorder: error: {error}", flush=True)
        return 1
    finally:
        if recorder is not None:
            recorder.close()
            recorder.destroy_node()
        try_shutdown()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
