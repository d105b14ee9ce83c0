"""dynamics_node: integrates the MMET of a scenario and publishes its state, orbit, clock and markers.

Lockstep (default): after publishing the state of step ``k`` (and ``/clock``), the node waits until it
holds the controller's command for step ``k + 1``, then integrates that step. The run is deterministic.
Paced: every ``control_step / rate`` wall seconds it integrates a step with the latest command it holds.
In both modes the first step waits until every topic has the subscribers it must have and the scheduled
event requests are in, so that nothing misses the start and no scheduled event comes late.
At the end it waits until every subscriber has acknowledged every message, then exits.

Every wait is bounded (``startup_timeout``, ``command_timeout``), and the node refuses to share its topics
with another run: a second publisher of a topic it publishes, or more than one on a topic it reads, stops it.
Exit statuses (``tether_ros.runner.protocol``): 0 the scenario ran to its end, 3 the facility reached an end
stop, 4 a wait ran out, 5 another publisher in the domain, 6 an event was refused; the reason is printed on
an ``OUTCOME`` line.

Its health goes to ``/diagnostics`` every ``diagnostics.every`` steps (:mod:`tether_ros.nodes.health`): the
end-stop margin, the root stress over the material's strength (a tapered tether's), the energy-balance
residual; a stalled lockstep when it stalls, a cut of the tether (ERROR, check ``tether_cut``) in the step it
happens, and an end stop that ends the run (ERROR) before it exits.
A command is never fatal (:mod:`tether_ros.nodes.command_window`): one beyond the actuator limits is clamped
to them (WARN, check ``command``), a non-finite one refused (ERROR), one for a step passed or more than
``COMMAND_WINDOW_STEPS`` ahead dropped (WARN); each logged too.
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Callable, Sequence
from operator import itemgetter

from rclpy.clock import Clock, ClockType
from rclpy.duration import Duration
from rosgraph_msgs.msg import Clock as ClockMessage
from tether_msgs.msg import (
    OrbitElements,
    PayloadEventReport,
    PayloadEventRequest,
    ReleasedBody,
    TetherCommand,
    TetherShape,
    TetherState,
)
from visualization_msgs.msg import MarkerArray

from tether_ros import cdr, convert, topics
from tether_ros.core.constants import NANOSECONDS_PER_SECOND
from tether_ros.core.enumerations import TIME_MODES
from tether_ros.core.errors import ControlLimitError, ModelParameterError, StateValueError
from tether_ros.core.records.controls import Controls
from tether_ros.core.run.build import build_run, event_groups
from tether_ros.core.run.loop import EARLY_END_CHECKS, Run, RunStatus, StepReport, stop_description
from tether_ros.core.scenario.bounds import MAX_EVENTS
from tether_ros.core.scenario.schema import ScenarioError
from tether_ros.nodes import health
from tether_ros.nodes.command_window import CommandWindow, clamped
from tether_ros.nodes.common import (
    ACK_TIMEOUT_S,
    NodeConfigurationError,
    SimulationTimeNode,
    declare,
    run_node,
    stop_node,
)
from tether_ros.nodes.common import scenario_parameter as load_scenario_parameter
from tether_ros.nodes.graph import UNNAMED, foreign_publishers
from tether_ros.nodes.rclpy_qos import to_rclpy
from tether_ros.runner import outbox
from tether_ros.runner.protocol import (
    DEFAULT_WAIT_TIMEOUT_S,
    EXIT_END_STOP,
    EXIT_EVENT_REFUSED,
    EXIT_FOREIGN,
    EXIT_INTEGRATION_FAILED,
    EXIT_OK,
    EXIT_TIMED_OUT,
    PROGRESS_PREFIX,
    parse_subscriber_entries,
)

NODE_NAME = "dynamics_node"
STARTUP_POLL_S = 0.02
WATCH_PERIOD_S = 0.5
"""Wall seconds between checks of the graph (other publishers) and of the lockstep's progress."""
_COMMAND_CODEC = cdr.codec(topics.COMMAND.type_name)
_READ_COMMAND = itemgetter(*(_COMMAND_CODEC.index(name) for name in ("step", "motor_torque", "axial_force")))
_COMMAND_MODE = _COMMAND_CODEC.index("mode")
WAIT_REPORT_INTERVAL_S = 5.0
READ_TOPICS = {topic.name: topic.type_name for topic in (topics.COMMAND, topics.EVENT_REQUESTS)}
"""The topics this node reads, with their types."""
COMMAND_REPORT_EVERY = 100
"""Of commands clamped, refused or dropped, the first and every this-many-th is logged and on /diagnostics."""
EARLY_END_EXITS = {
    RunStatus.END_STOP: EXIT_END_STOP,
    RunStatus.EVENT_REFUSED: EXIT_EVENT_REFUSED,
    RunStatus.INTEGRATION_FAILED: EXIT_INTEGRATION_FAILED,
}

PARAMETERS = (
    ("scenario", "path of the scenario YAML (bodies, orbit, duration, control step, events)"),
    ("mode", "'lockstep' (default: a step per controller command) or 'paced' (rate x wall time)"),
    ("rate", "paced mode: simulated seconds per wall second (> 0)"),
    ("subscribers", f"start once each TOPIC=N entry's topic has N subscribers (default ['{topics.STATE.name}=1'])"),
    ("publishers", "start once each TOPIC=N entry's topic (one it reads) has N publishers (an external controller)"),
    ("expected_event_requests", "scheduled event requests to hold before the first step"),
    ("startup_timeout", f"wall s to wait for subscribers and requests (0: no limit; {DEFAULT_WAIT_TIMEOUT_S:g})"),
    ("command_timeout", f"lockstep: wall s to wait for a command (0: no limit; {DEFAULT_WAIT_TIMEOUT_S:g})"),
    ("progress_interval", "wall seconds between 'PROGRESS <t> <events>' lines on stdout (0: none)"),
    ("diagnostics.every", "steps between /diagnostics arrays"),
    *(
        (f"diagnostics.{name}.warn|error", f"thresholds: {health.THRESHOLDS[name].description}")
        for name in ("end_stop", "root_stress", "energy_balance", "stall")
    ),
)


class DynamicsNode(SimulationTimeNode):
    def __init__(self) -> None:
        super().__init__(NODE_NAME)
        scenario = load_scenario_parameter(self)
        names = " or ".join(repr(mode) for mode in TIME_MODES)
        self.mode = declare(self, "mode", scenario.time.mode, names)
        if self.mode not in TIME_MODES:
            raise NodeConfigurationError(f"parameter 'mode' must be {names}, not {self.mode!r}")
        self.rate = declare(self, "rate", scenario.time.rate, "paced: simulated s per wall s", minimum=1e-6)
        entries = declare(self, "subscribers", [f"{topics.STATE.name}=1"], "TOPIC=N: subscribers to wait for")
        try:
            self.required_subscribers = parse_subscriber_entries(entries)
        except ValueError as error:
            raise NodeConfigurationError(f"parameter 'subscribers': {error}") from None
        # An empty list would read as a byte array: the default is one entry that asks for nothing.
        entries = declare(self, "publishers", [f"{topics.COMMAND.name}=0"], "TOPIC=N: publishers to wait for")
        try:
            self.required_publishers = parse_subscriber_entries(entries)
        except ValueError as error:
            raise NodeConfigurationError(f"parameter 'publishers': {error}") from None
        self.expected_requests = declare(
            self, "expected_event_requests", 0, "scheduled event requests to hold first", minimum=0, maximum=100000
        )
        self.startup_timeout = declare(
            self, "startup_timeout", DEFAULT_WAIT_TIMEOUT_S, "wall s to wait for the first step (0: none)", minimum=0.0
        )
        self.command_timeout = declare(
            self, "command_timeout", DEFAULT_WAIT_TIMEOUT_S, "lockstep: wall s to wait for a command", minimum=0.0
        )
        self.progress_interval = declare(
            self, "progress_interval", 0.0, "wall s between progress lines on stdout", minimum=0.0
        )
        self.diagnostics_every, self.thresholds = health.declare_thresholds(
            self, ("end_stop", "root_stress", "energy_balance", "stall")
        )
        self.z_max = scenario.actuators.z_max
        self.strength = scenario.tether.taper.strength if scenario.tether.taper is not None else None
        self.energy_balance = health.EnergyBalance()
        self.diagnostics = health.create_publisher(self)
        self.last_progress = 0.0
        created = time.monotonic()
        self.last_wait_report = self.last_step_wall = self.waiting_since = created
        self.last_missing: list[str] = []
        self.unnamed_seen = False
        try:
            # Events come from capture_event_node as requests, not from the scenario file.
            self.run = Run(build_run(scenario), schedule_scenario_events=False)
        except (ModelParameterError, StateValueError) as error:
            raise NodeConfigurationError(f"parameter 'scenario': {error}") from None
        self.exit_code: int | None = None
        self.started = False
        self.started_wall = 0.0
        self.commands = CommandWindow()
        self.limits = scenario.actuators.core()
        self.command_problems: dict[str, int] = {}
        """Commands clamped, refused or dropped so far, by kind."""
        self.latest = Controls()
        self.latest_data: bytes | None = None
        """The last command's bytes, as received."""
        self.request_ids: set[str] = set()

        self.message_types = {
            topics.CLOCK.name: ClockMessage,
            topics.STATE.name: TetherState,
            topics.ORBIT.name: OrbitElements,
            topics.MARKERS.name: MarkerArray,
            topics.EVENTS.name: PayloadEventReport,
            topics.RELEASED.name: ReleasedBody,
            topics.SHAPE.name: TetherShape,
        }
        # A rigid tether has no shape: its run has no /tether/shape, as its headless bag has none.
        self.outputs = topics.dynamics_outputs(scenario.tether.model)
        self.publishers_by_topic = {
            topic.name: self.create_publisher(self.message_types[topic.name], topic.name, to_rclpy(topic.qos))
            for topic in self.outputs
        }
        # /tether/command's subscribers (this node, the recorder) count too: an external controller does not wait
        # for them as controller_node does, so this node does.
        unknown = sorted(set(self.required_subscribers) - set(self.publishers_by_topic) - set(READ_TOPICS))
        if unknown:
            raise NodeConfigurationError(
                f"parameter 'subscribers': this node neither publishes nor reads {', '.join(unknown)} "
                f"(it publishes {', '.join(self.publishers_by_topic)})"
            )
        unknown = sorted(set(self.required_publishers) - set(READ_TOPICS))
        if unknown:
            raise NodeConfigurationError(
                f"parameter 'publishers': this node does not read {', '.join(unknown)} "
                f"(it reads {', '.join(READ_TOPICS)})"
            )
        # Messages go out as CDR bytes packed by tether_ros.cdr: no rclpy message object on the way.
        self.encoders: dict[str, Callable[[convert.Fields], bytes]] = {
            topic.name: cdr.encoder(topic.type_name) for topic in self.outputs
        }
        self.create_subscription(
            TetherCommand, topics.COMMAND.name, self.on_command, to_rclpy(topics.COMMAND.qos), raw=True
        )
        self.create_subscription(
            PayloadEventRequest, topics.EVENT_REQUESTS.name, self.on_request, to_rclpy(topics.EVENT_REQUESTS.qos)
        )
        wall = Clock(clock_type=ClockType.STEADY_TIME)
        self.startup_timer = self.create_timer(STARTUP_POLL_S, self.try_start, clock=wall)
        self.create_timer(WATCH_PERIOD_S, self.watch, clock=wall)
        period = scenario.control_step / self.rate if self.mode == "paced" else 1.0
        self.paced_timer = self.create_timer(period, self.on_paced_tick, clock=wall, autostart=False)

    # ---------------------------------------------------------------- start-up
    def waiting_for(self) -> list[str]:
        """What start-up still waits for (empty when ready)."""
        missing = []
        for name, required in self.required_subscribers.items():
            publisher = self.publishers_by_topic.get(name)
            count = self.count_subscribers(name) if publisher is None else publisher.get_subscription_count()
            if count < required:
                missing.append(f"subscribers on {name} {count}/{required}")
        for name, required in self.required_publishers.items():
            count = self.count_publishers(name)
            if count < required:
                missing.append(f"publishers of {READ_TOPICS[name]} on {name} {count}/{required}")
        if len(self.request_ids) < self.expected_requests:
            received = f"{len(self.request_ids)}/{self.expected_requests}"
            missing.append(f"scheduled event requests on {topics.EVENT_REQUESTS.name} {received}")
        return missing

    def try_start(self) -> None:
        if self.started or self.exit_code is not None:
            return
        missing = self.waiting_for()
        now = time.monotonic()
        if missing != self.last_missing:  # something arrived: the bound is on a wait with no progress
            self.last_missing, self.waiting_since = missing, now
        if missing:
            if self.startup_timeout and now - self.waiting_since >= self.startup_timeout:
                waited = f"gave up after {self.startup_timeout:g} s with nothing new, waiting for "
                stop_node(self, EXIT_TIMED_OUT, waited + ", ".join(missing))
            elif now - self.last_wait_report >= WAIT_REPORT_INTERVAL_S:
                self.last_wait_report = now
                self.get_logger().info("waiting for " + ", ".join(missing))
            return
        if self.refuse_foreign_publishers():
            return
        self.started = True
        self.started_wall = self.last_step_wall = now
        self.startup_timer.cancel()
        self.publish_state()
        if self.mode == "paced":
            self.paced_timer.reset()

    def watch(self) -> None:
        """Stop when another run shares the domain, or when lockstep has waited too long for a command."""
        if self.exit_code is not None or self.refuse_foreign_publishers():
            return
        waited = time.monotonic() - self.last_step_wall
        if self.started and self.mode == "lockstep" and waited >= self.thresholds["stall"].warn:
            what = f"wall s without a command for step {self.run.step + 1} on {topics.COMMAND.name}:"
            self.publish_diagnostics([self.ratio("stall", waited, what)])
        if self.started and self.mode == "lockstep" and self.command_timeout and waited >= self.command_timeout:
            reason = (
                f"no command for step {self.run.step + 1} on {topics.COMMAND.name} for {waited:.1f} s "
                f"({self.count_publishers(topics.COMMAND.name)} publishers): is the controller running?"
            )
            self.publish_diagnostics([health.status(NODE_NAME, "stall", 2, reason)])
            self.diagnostics.wait_for_all_acked(Duration(seconds=ACK_TIMEOUT_S))
            stop_node(self, EXIT_TIMED_OUT, reason)

    def refuse_foreign_publishers(self) -> bool:
        """Stop (and return True) if a topic of this run has a publisher that is not of this run."""
        found = foreign_publishers(self, self.publishers_by_topic, (topics.COMMAND.name, topics.EVENT_REQUESTS.name))
        if found and UNNAMED in found and not self.unnamed_seen:
            # An endpoint is discovered before its node's name: hold everything one watch period, so that the
            # stop names the intruder (the next check stops the run, named or not).
            self.unnamed_seen = True
            return True
        if found:
            domain = os.environ.get("ROS_DOMAIN_ID", "0")
            stop_node(
                self,
                EXIT_FOREIGN,
                f"another run or program publishes in ROS domain {domain}: {found}; two runs in one domain would "
                f"mix their messages, so this run stops (let tether sim choose a free domain: unset ROS_DOMAIN_ID)",
            )
        return bool(found)

    # ---------------------------------------------------------------- inputs
    def on_command(self, data: bytes) -> None:
        step, motor_torque, axial_force = _READ_COMMAND(_COMMAND_CODEC.decode(data))
        try:
            controls = Controls(motor_torque, axial_force)
        except StateValueError as error:
            self.command_problem("refused", 2, f"a command for step {step} refused: {error}")
            return
        self.latest = controls
        self.latest_data = data  # its mode is decoded only if the run ends early (stop_description)
        if self.mode == "lockstep":
            if dropped := self.commands.offer(step, controls, self.run.step):
                self.command_problem("dropped", 1, dropped)
                return
            self.step_if_ready()

    def command_problem(self, kind: str, level: int, message: str) -> None:
        """Log and publish (/diagnostics, check ``command``) a command clamped, refused or dropped: the first
        of a kind and every :data:`COMMAND_REPORT_EVERY`-th, so that a flood of them does not flood the log."""
        count = self.command_problems[kind] = self.command_problems.get(kind, 0) + 1
        if count == 1 or count % COMMAND_REPORT_EVERY == 0:
            text = f"{message} ({count} {kind} so far)"
            # One call site per severity: rclpy refuses a call site whose severity changes between calls.
            if level == 2:
                self.get_logger().error(text)
            else:
                self.get_logger().warning(text)
            self.publish_diagnostics([health.status(NODE_NAME, "command", level, text, count=float(count))])

    def applicable(self, controls: Controls) -> Controls:
        """``controls`` clamped to the actuator limits if beyond them (an external controller's may be)."""
        try:
            self.run.plant.check_controls(self.run.state, controls)
        except ControlLimitError as error:
            within = clamped(controls, self.limits, self.run.control_inputs().motor_rate)
            self.command_problem(
                "clamped",
                1,
                f"the command for step {self.run.step + 1} ({controls.motor_torque:.6g} N m, "
                f"{controls.axial_force:.6g} N) is beyond the actuator limits ({error}): clamped to "
                f"{within.motor_torque:.6g} N m, {within.axial_force:.6g} N",
            )
            return within
        return controls

    def on_request(self, message: PayloadEventRequest) -> None:
        try:
            event = convert.event_from_request(message)
        except ScenarioError as error:
            self.get_logger().error(f"refused: {error}")
            return
        if self.refuse_foreign_publishers():
            return
        if event.id in self.request_ids:
            self.get_logger().warning(f"ignoring a second request with id {event.id!r}")
            return
        if len(self.run.pending) >= MAX_EVENTS:  # capture_event_node holds no more: a guard of the trigger cost
            self.get_logger().error(
                f"refused {event.id!r}: {MAX_EVENTS} event groups are pending, the most a run holds"
            )
            return
        self.request_ids.add(event.id)
        self.run.schedule(event_groups([event]))
        self.get_logger().info(f"event request {event.id!r} scheduled ({len(self.request_ids)} received)")

    # ---------------------------------------------------------------- stepping
    def step_if_ready(self) -> None:
        while self.started and self.exit_code is None:
            controls = self.commands.take(self.run.step + 1)
            if controls is None:
                return
            self.advance(controls)

    def on_paced_tick(self) -> None:
        if self.started and self.exit_code is None:
            self.advance(self.latest)

    def advance(self, controls: Controls) -> None:
        report = self.run.advance(self.applicable(controls))
        self.last_step_wall = time.monotonic()
        for refusal in report.refusals:
            self.get_logger().error(f"event {refusal.id!r} refused at t = {refusal.time:.6f} s: {refusal.reason}")
        self.publish_state(report)
        if cuts := health.cut_statuses(NODE_NAME, report.events):
            self.publish_diagnostics(cuts)
        if self.run.status is not RunStatus.RUNNING:
            self.finish()
        if self.progress_interval > 0.0:
            now = time.monotonic()
            if now - self.last_progress >= self.progress_interval or self.exit_code is not None:
                self.last_progress = now
                print(
                    f"{PROGRESS_PREFIX}{self.run.time_ns / NANOSECONDS_PER_SECOND:.3f} {self.run.event_count}",
                    flush=True,
                )

    def publish_state(self, report: StepReport | None = None) -> None:
        messages = outbox.boundary_messages(self.run, report)
        # The state first: the controller waits for it, and every publish before it would delay the loop.
        messages.sort(key=lambda message: message[0] is not topics.STATE)
        for topic, fields in messages:
            self.publishers_by_topic[topic.name].publish(self.encoders[topic.name](fields))
        if self.run.step % self.diagnostics_every == 0:
            self.publish_diagnostics(
                self.state_health(next(fields for topic, fields in messages if topic is topics.STATE))
            )

    # ---------------------------------------------------------------- diagnostics
    def ratio(self, check: str, value: float, what: str) -> health.Status:
        return health.ratio_status(NODE_NAME, check, self.thresholds[check], value, what)

    def state_health(self, state: convert.Fields) -> list[health.Status]:
        """The checks of a state, from the fields published with it."""
        statuses = []
        if (use := health.limit_use(state["z"], self.z_max)) is not None:
            statuses.append(self.ratio("end_stop", use, "|z| / z_max"))
        stress = max(state["end1_root_stress"], state["end2_root_stress"])
        if (use := health.limit_use(stress, self.strength)) is not None:
            statuses.append(self.ratio("root_stress", use, "root stress / strength"))
        residual = self.energy_balance.residual(
            state["total_energy"], state["motor_work"], state["axial_work"], state["event_count"]
        )
        statuses.append(self.ratio("energy_balance", residual, "relative energy-balance residual"))
        return statuses

    def publish_diagnostics(self, statuses: list[health.Status]) -> None:
        self.diagnostics.publish(health.array(self.run.time_ns, statuses))

    def last_mode(self) -> str:
        """The controller's mode of the last command received ('' before any)."""
        return "" if self.latest_data is None else str(_COMMAND_CODEC.decode(self.latest_data)[_COMMAND_MODE])

    def finish(self) -> None:
        loop_wall = time.monotonic() - self.started_wall
        reason = stop_description(self.run, self.last_mode())
        check = EARLY_END_CHECKS.get(self.run.status)
        if check is not None:
            self.publish_diagnostics([health.status(NODE_NAME, check, 2, reason)])
        self.diagnostics.wait_for_all_acked(Duration(seconds=ACK_TIMEOUT_S))
        for name, publisher in self.publishers_by_topic.items():
            if not publisher.wait_for_all_acked(Duration(seconds=ACK_TIMEOUT_S)):
                self.get_logger().warning(f"{name}: not every subscriber acknowledged the last messages")
        # Fast DDS acknowledges on its heartbeat period, so the wait is about a second whatever the run's
        # length: it is reported apart from the loop's rate.
        ack_wall = time.monotonic() - self.started_wall - loop_wall
        status = self.run.status
        self.get_logger().info(
            f"run {status.value} at step {self.run.step}, t = {self.run.time_ns / NANOSECONDS_PER_SECOND:.3f} s; "
            f"{self.run.step} steps in {loop_wall:.3f} s wall ({self.run.step / loop_wall:.1f} steps/s), "
            f"then {ack_wall:.3f} s for every subscriber to acknowledge the last messages"
        )
        if status is RunStatus.COMPLETED:
            self.exit_code = EXIT_OK
        else:
            stop_node(self, EARLY_END_EXITS[status], reason)


def main(argv: Sequence[str] | None = None) -> int:
    return run_node(NODE_NAME, __doc__ or "", PARAMETERS, DynamicsNode, argv)


if __name__ == "__main__":
    sys.exit(main())
