"""controller_node: turns each /tether/state into the TetherCommand for the next control step.

Modes (combinable, from the scenario's ``controller`` section): ``constant`` (open loop), ``spin_rate``
(PI on the inertial spin rate or a tip speed, within tau_max and P_max, no wind-up) and ``axial_reset``
(returns the facility to the centre of mass within F_max). On an event report it switches to the modes the
scenario's ``on_event`` names. Commands never exceed the limits. In lockstep, a state that says more events
were applied than the node has seen reports of is held until those reports arrive, so the mode switch
happens at the same step in every run.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from operator import itemgetter

from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.parameter import Parameter
from tether_msgs.msg import PayloadEventReport, TetherCommand, TetherState

from tether_ros import cdr, convert, topics
from tether_ros.bags.rclpy_qos import to_rclpy
from tether_ros.core.build import build_run
from tether_ros.core.control import Controller
from tether_ros.core.errors import ModelParameterError, StateValueError
from tether_ros.core.model import Configuration, EndBody
from tether_ros.core.rigid import STATE_FIELDS, RigidPlant
from tether_ros.core.state import MotionState
from tether_ros.nodes.common import NodeConfigurationError, declare, run_node, stop_node
from tether_ros.nodes.common import scenario_parameter as load_scenario_parameter
from tether_ros.runner.protocol import DEFAULT_WAIT_TIMEOUT_S, EXIT_TIMED_OUT

NODE_NAME = "controller_node"
RETRY_PERIOD_S = 0.01
KIND_NAMES = ("capture", "loss", "release")
"""PayloadEventRequest.KIND_* in order."""

PARAMETERS = (
    ("scenario", "path of the scenario YAML (its controller section, actuators and bodies)"),
    ("command_subscribers", "publish the first command once /tether/command has this many subscribers"),
    ("hold_timeout", f"wall s a state may wait for its command's conditions before the node gives up "
                     f"(0: no limit; {DEFAULT_WAIT_TIMEOUT_S:g})"),
)

_COORDINATES = STATE_FIELDS
_STATE_CODEC = cdr.codec(topics.STATE.type_name)
_COMMAND_CODEC = cdr.codec(topics.COMMAND.type_name)
_READ_STATE = itemgetter(
    *(
        _STATE_CODEC.index(name)
        for name in ("header.stamp.sec", "header.stamp.nanosec", "step", "event_count", "end1_mass", "end2_mass")
        + _COORDINATES
    )
)


@dataclass(frozen=True)
class StateSample:
    """What the controller reads of a TetherState."""

    time_ns: int
    step: int
    event_count: int
    end1_mass: float
    end2_mass: float
    state: MotionState


def read_state(data: bytes) -> StateSample:
    """The controller's view of a serialised TetherState (decoded with :mod:`tether_ros.cdr`, no rclpy object)."""
    sec, nanosec, step, event_count, end1_mass, end2_mass, *coordinates = _READ_STATE(_STATE_CODEC.decode(data))
    time_ns = sec * 1_000_000_000 + nanosec
    state = MotionState(time=sec + nanosec * 1e-9, **dict(zip(_COORDINATES, coordinates, strict=True)))
    return StateSample(time_ns, step, event_count, end1_mass, end2_mass, state)


def with_end_masses(configuration: Configuration, end1_mass: float, end2_mass: float) -> Configuration:
    """The controller's plant model with the end masses the state reports (after events)."""
    if configuration.end1.mass == end1_mass and configuration.end2.mass == end2_mass:
        return configuration
    return Configuration(
        configuration.model,
        EndBody(0.0, end1_mass, configuration.end1.radius),
        EndBody(0.0, end2_mass, configuration.end2.radius),
    )


class ControllerNode(Node):
    def __init__(self) -> None:
        super().__init__(NODE_NAME, parameter_overrides=[Parameter("use_sim_time", Parameter.Type.BOOL, True)])
        scenario = load_scenario_parameter(self)
        self.command_subscribers = declare(
            self, "command_subscribers", 1, "subscribers of /tether/command to wait for", minimum=0, maximum=100
        )
        self.hold_timeout = declare(
            self, "hold_timeout", DEFAULT_WAIT_TIMEOUT_S, "wall s a state may be held (0: none)", minimum=0.0
        )
        try:
            setup = build_run(scenario)
        except (ModelParameterError, StateValueError) as error:
            raise NodeConfigurationError(f"parameter 'scenario': {error}") from None
        self.control_step = scenario.control_step
        self.step_count = setup.step_count
        self.configuration = setup.configuration
        self.controller = Controller(setup.controller)
        self.reports_seen = 0
        self.exit_code: int | None = None
        self.held: StateSample | None = None
        self.held_since = 0.0
        self.publisher = self.create_publisher(TetherCommand, topics.COMMAND.name, to_rclpy(topics.COMMAND.qos))
        self.create_subscription(TetherState, topics.STATE.name, self.on_state, to_rclpy(topics.STATE.qos), raw=True)
        self.create_subscription(PayloadEventReport, topics.EVENTS.name, self.on_event, to_rclpy(topics.EVENTS.qos))
        # A wall-clock timer: simulation time stands still while the dynamics waits for this command.
        self.create_timer(RETRY_PERIOD_S, self.retry_held, clock=Clock(clock_type=ClockType.STEADY_TIME))

    def on_event(self, report: PayloadEventReport) -> None:
        self.reports_seen += 1
        kind = KIND_NAMES[report.kind] if report.kind < len(KIND_NAMES) else "unknown"
        self.controller.on_event(kind)
        self.get_logger().info(f"event {report.id!r} ({kind}): modes now {'+'.join(self.controller.modes)}")
        self.retry_held()

    def on_state(self, data: bytes) -> None:
        self.held = read_state(data)
        self.held_since = time.monotonic()
        self.retry_held()

    def waiting_for(self, message: StateSample) -> str:
        """What the command answering ``message`` still waits for ('' when it can go)."""
        if message.event_count > self.reports_seen:
            return f"event reports on {topics.EVENTS.name} {self.reports_seen}/{message.event_count}"
        subscribers = self.publisher.get_subscription_count()
        if subscribers < self.command_subscribers:
            return f"subscribers on {topics.COMMAND.name} {subscribers}/{self.command_subscribers}"
        return ""

    def retry_held(self) -> None:
        message = self.held
        if message is None or self.exit_code is not None:
            return
        missing = self.waiting_for(message)
        if missing:
            waited = time.monotonic() - self.held_since
            if self.hold_timeout and waited >= self.hold_timeout:
                stop_node(
                    self, EXIT_TIMED_OUT, f"gave up after {waited:.1f} s holding the state of step {message.step}: "
                    f"waiting for {missing}"
                )
            return
        self.held = None
        if message.step >= self.step_count:
            return  # the final state: no step follows it
        self.configuration = with_end_masses(self.configuration, message.end1_mass, message.end2_mass)
        inputs = RigidPlant(self.configuration).control_inputs(message.state)
        command = self.controller.command(inputs, self.control_step)
        fields = convert.command_fields(command, message.step + 1, message.time_ns)
        self.publisher.publish(_COMMAND_CODEC.encode(fields))


def main(argv: Sequence[str] | None = None) -> int:
    return run_node(NODE_NAME, __doc__ or "", PARAMETERS, ControllerNode, argv)


if __name__ == "__main__":
    sys.exit(main())
