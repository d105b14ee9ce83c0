"""controller_node: turns each /tether/state into the TetherCommand for the next control step.

Modes (combinable, from the scenario's ``controller`` section): ``constant`` (open loop), ``spin_rate``
(PI on the inertial spin rate or a tip speed, within tau_max and P_max, no wind-up) and ``axial_reset``
(returns the facility to the centre of mass within F_max). On an event report it switches to the modes the
scenario's ``on_event`` names. Commands never exceed the limits. In lockstep, a state that says more events
were applied than the node has seen reports of is held until those reports arrive, so the mode switch
happens at the same step in every run.

Its modes, targets and gains are runtime parameters (``set_parameters``; :mod:`controller_tuning`): each
change is validated by the scenario schema's rules, a request is taken whole or refused whole (its
``set_parameters`` service is as atomic as ``set_parameters_atomically``: :class:`AtomicParameterService`), a
refused one keeps the old values and says why, and every change is logged (``/rosout``) and shows in the next
command's ``mode`` field when the modes change. The action ``~/spin_to``
(``tether_msgs/action/SpinTo``) spins the tether to a target spin rate or tip speed with the spin_rate loop
(within tau_max and P_max), with feedback per state; a cancel returns to the modes and targets that ran
before it, and a ``set_parameters`` change of those, an event's mode switch, or the run's last state, aborts it.
The ``modes`` parameter always says what runs: an event's ``on_event`` switch sets it too.
Every ``diagnostics.every`` commands it publishes the actuators' saturation (torque, power, force) on
``/diagnostics``, and a state held too long (a stalled lockstep) when it is.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, field

from rcl_interfaces.msg import SetParametersResult
from rcl_interfaces.srv import SetParameters
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.action.server import ServerGoalHandle
from rclpy.clock import Clock, ClockType
from rclpy.exceptions import ParameterNotDeclaredException
from rclpy.parameter import Parameter
from rclpy.parameter_service import ParameterService
from rclpy.task import Future
from tether_msgs.action import SpinTo
from tether_msgs.msg import PayloadEventReport, TetherCommand, TetherState

from tether_ros import cdr, convert, topics
from tether_ros.core import registry
from tether_ros.core.constants import NANOSECONDS_PER_SECOND
from tether_ros.core.enumerations import EVENT_KINDS
from tether_ros.core.errors import ModelParameterError, StateValueError
from tether_ros.core.physics.model import Configuration, EndBody
from tether_ros.core.run.build import build_run
from tether_ros.core.run.control import Command, Controller
from tether_ros.core.run.feedback import ControlInputs
from tether_ros.nodes import health
from tether_ros.nodes.common import NodeConfigurationError, SimulationTimeNode, declare, run_node, stop_node
from tether_ros.nodes.common import scenario_parameter as load_scenario_parameter
from tether_ros.nodes.controller_tuning import (
    DEFAULT_TOLERANCE,
    SETTERS,
    TuningRefusedError,
    apply,
    runtime_values,
    spin_goal_changes,
    spin_goal_problem,
    tuned,
)
from tether_ros.nodes.rclpy_qos import to_rclpy
from tether_ros.nodes.state_reading import StateSample, read_state
from tether_ros.runner.protocol import DEFAULT_WAIT_TIMEOUT_S, EXIT_TIMED_OUT

NODE_NAME = "controller_node"
RETRY_PERIOD_S = 0.01

PARAMETERS = (
    ("scenario", "path of the scenario YAML (its controller section, actuators and bodies)"),
    ("command_subscribers", "publish the first command once /tether/command has this many subscribers"),
    (
        "hold_timeout",
        f"wall s a state may wait for its command's conditions before the node gives up "
        f"(0: no limit; {DEFAULT_WAIT_TIMEOUT_S:g})",
    ),
    *((name, f"runtime: {setter.description}") for name, setter in SETTERS.items()),
    ("diagnostics.every", "commands between /diagnostics arrays"),
    *(
        (f"diagnostics.{name}.warn|error", f"thresholds: {health.THRESHOLDS[name].description}")
        for name in ("torque", "power", "force", "stall")
    ),
)
STALL_REPORT_PERIOD_S = 1.0
"""Wall seconds between two stall reports while a state is held."""
SPIN_TO_ACTION = "~/spin_to"
SPIN_TO_TARGETS = {SpinTo.Goal.TARGET_SPIN_RATE: "target_spin_rate", SpinTo.Goal.TARGET_TIP_SPEED: "target_tip_speed"}
"""The runtime parameter each SpinTo target kind sets."""
SPIN_GOAL_PARAMETERS = ("modes", *SPIN_TO_TARGETS.values())
"""What a running SpinTo goal sets: another change of one of them overrides the goal, which is aborted."""

_COMMAND_CODEC = cdr.codec(topics.COMMAND.type_name)


def with_end_masses(configuration: Configuration, end1_mass: float, end2_mass: float) -> Configuration:
    """The controller's plant model with the end masses the state reports (after events)."""
    if configuration.end1.mass == end1_mass and configuration.end2.mass == end2_mass:
        return configuration
    return Configuration(
        configuration.model,
        EndBody(0.0, end1_mass, configuration.end1.radius),
        EndBody(0.0, end2_mass, configuration.end2.radius),
    )


@dataclass
class SpinGoal:
    """An accepted SpinTo goal while it runs: what it asked, what it replaced, how it goes."""

    handle: ServerGoalHandle
    value_name: str
    target: float
    tolerance: float
    previous: list[Parameter]
    done: Future = field(default_factory=Future)
    start_work: float | None = None
    last: tuple[float, float] | None = None
    """(simulation s, value) of the last state, for the time-left estimate."""
    work_done: float = 0.0
    """J, motor work from the goal's first state to the last."""

    def value(self, inputs: ControlInputs) -> float:
        """The goal's quantity in a state: the spin rate, or the tip speed the spin_rate loop targets."""
        if self.value_name == "target_spin_rate":
            return inputs.spin_rate
        return inputs.spin_rate * inputs.tip_radius

    def time_left(self, time_s: float, value: float) -> float:
        """s to the target at the rate of change since the last state (inf when not converging)."""
        last, self.last = self.last, (time_s, value)
        if last is None or time_s <= last[0]:
            return math.inf
        rate = (value - last[1]) / (time_s - last[0])
        error = self.target - value
        return error / rate if rate * error > 0.0 else math.inf


class AtomicParameterService(ParameterService):
    """The node's parameter services, whose ``set_parameters`` takes a request whole: every parameter or none.

    rclpy's sets each parameter of a request on its own, so one refused value would leave the others applied
    (a bandwidth with the target it was meant for refused); here the results all say why, when one is refused.
    """

    def _set_parameters_callback(
        self, request: SetParameters.Request, response: SetParameters.Response
    ) -> SetParameters.Response:
        node = self._get_node()
        parameters = [Parameter.from_parameter_msg(message) for message in request.parameters]
        try:
            result = node.set_parameters_atomically(parameters)
        except ParameterNotDeclaredException as error:
            result = SetParametersResult(successful=False, reason=str(error))
        if not result.successful:
            result.reason = f"none of the {len(parameters)} parameters set: {result.reason}"
        response.results = [result] * len(parameters)
        return response


class ControllerNode(SimulationTimeNode):
    def __init__(self) -> None:
        super().__init__(NODE_NAME, start_parameter_services=False)
        self.parameter_service = AtomicParameterService(self)
        scenario = self.scenario = load_scenario_parameter(self)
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
        # The run's tether model measures from the state's fields, as its plant does in a headless run.
        self.model = registry.MODELS[scenario.tether.model]
        self.controller = Controller(setup.controller)
        initial = runtime_values(self.controller)
        declared = {
            name: declare(self, name, value, SETTERS[name].description, read_only=False)
            for name, value in initial.items()
        }
        # A parameter file may set them at start-up too: taken with the same checks as a later change.
        changed = [(name, value) for name, value in declared.items() if str(value) != str(initial[name])]
        try:
            apply(self.controller, tuned(self.controller, changed, scenario))
        except TuningRefusedError as error:
            raise NodeConfigurationError(f"parameter {error}") from None
        self.syncing = False
        """True while the node sets a parameter to what already runs (an event's mode switch)."""
        self.add_on_set_parameters_callback(self.on_set_parameters)
        self.diagnostics_every, self.thresholds = health.declare_thresholds(self, ("torque", "power", "force", "stall"))
        self.diagnostics = health.create_publisher(self)
        self.last_stall_report = 0.0
        self.spin_goal: SpinGoal | None = None
        self.spin_to = ActionServer(
            self,
            SpinTo,
            SPIN_TO_ACTION,
            execute_callback=self.execute_spin_to,
            goal_callback=self.on_spin_goal,
            cancel_callback=lambda goal_handle: CancelResponse.ACCEPT,
        )
        self.reports_seen = 0
        self.final: StateSample | None = None
        """The run's last state, once it has come: no goal can be reached after it."""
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
        kind = EVENT_KINDS[report.kind] if report.kind < len(EVENT_KINDS) else "unknown"
        before = self.controller.modes
        self.controller.on_event(kind)
        modes = "+".join(self.controller.modes)
        self.get_logger().info(f"event {report.id!r} ({kind}): modes now {modes}")
        if self.controller.modes != before:
            self.show_modes()
            if self.spin_goal is not None:
                self.get_logger().warning(f"SpinTo aborted: event {report.id!r} switched the modes to {modes}")
                self.abort_overridden_goal()
        self.retry_held()

    def show_modes(self) -> None:
        """Set the ``modes`` parameter to the modes that run (after an event's switch), so that it never
        says other modes than the controller runs, and a SpinTo cancel restores these."""
        self.syncing = True
        try:
            self.set_parameters([Parameter("modes", value=list(self.controller.modes))])
        finally:
            self.syncing = False

    def on_state(self, data: bytes) -> None:
        try:
            message = read_state(data)
            # The model's measurement is what refuses a state it cannot read (r = 0, a NaN): here, not mid-command.
            configuration = with_end_masses(self.configuration, message.end1_mass, message.end2_mass)
            self.model.measure(configuration, message.fields)
        except (StateValueError, ModelParameterError) as error:
            # Not the dynamics node's (whose states always read): never fatal, and never a command.
            self.get_logger().error(f"ignoring a state that is no state of a run: {error}")
            return
        self.held = message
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

    # ---------------------------------------------------------------- runtime parameters
    def on_set_parameters(self, parameters: list[Parameter]) -> SetParametersResult:
        changes = [(parameter.name, parameter.value) for parameter in parameters if parameter.name in SETTERS]
        if not changes or self.syncing:
            return SetParametersResult(successful=True)
        described = ", ".join(f"{name} = {value!r}" for name, value in changes)
        try:
            tuning = tuned(self.controller, changes, self.scenario)
        except TuningRefusedError as error:
            self.get_logger().warning(f"refused {described}: {error}; the old values stay")
            return SetParametersResult(successful=False, reason=f"refused {described}: {error}")
        apply(self.controller, tuning)
        self.get_logger().info(f"set {described}: modes now {'+'.join(self.controller.modes)}")
        if self.spin_goal is not None and any(name in SPIN_GOAL_PARAMETERS for name, _ in changes):
            self.get_logger().warning(f"SpinTo aborted: {described} overrides the goal")
            self.abort_overridden_goal()
        return SetParametersResult(successful=True)

    def abort_overridden_goal(self) -> None:
        """Abort the running SpinTo goal, which a change of the modes or its target overrode (nothing restored)."""
        goal = self.spin_goal
        assert goal is not None
        value = math.nan if goal.last is None else goal.last[1]
        self.finish_spin_goal(SpinTo.Result(value=value, work_done=goal.work_done), "abort")

    # ---------------------------------------------------------------- SpinTo action
    def on_spin_goal(self, goal: SpinTo.Goal) -> GoalResponse:
        problem = self.occupied() or spin_goal_problem(
            self.controller, self.scenario, SPIN_TO_TARGETS, goal.target_kind, goal.target, goal.tolerance
        )
        if problem:
            self.get_logger().warning(f"SpinTo goal rejected: {problem}")
            return GoalResponse.REJECT
        return GoalResponse.ACCEPT

    async def execute_spin_to(self, handle: ServerGoalHandle) -> SpinTo.Result:
        # rclpy answers an accepted goal before it runs this: the run's last state, or another goal's start,
        # may come in between, and the goal would then wait for states that never come, or be lost.
        if problem := self.occupied():
            self.get_logger().warning(f"SpinTo aborted before it started: {problem}")
            handle.abort()
            return SpinTo.Result(value=math.nan)
        goal: SpinTo.Goal = handle.request
        value_name = SPIN_TO_TARGETS[goal.target_kind]
        # What runs, not what was last set: an event's on_event switch may have changed the modes since.
        running = runtime_values(self.controller)
        previous = [Parameter(name, value=running[name]) for name in SPIN_GOAL_PARAMETERS]
        changes = spin_goal_changes(self.controller, value_name, goal.target)
        outcome = self.set_parameters_atomically([Parameter(name, value=value) for name, value in changes])
        if not outcome.successful:
            handle.abort()
            return SpinTo.Result()
        tolerance = goal.tolerance or DEFAULT_TOLERANCE * abs(goal.target)
        self.spin_goal = SpinGoal(handle, value_name, goal.target, tolerance, previous)
        self.get_logger().info(f"SpinTo: {value_name} {goal.target:g} within {tolerance:g}")
        result: SpinTo.Result = await self.spin_goal.done
        return result

    def occupied(self) -> str:
        """Why no goal can run now ('' when one can): the run has ended, or another goal runs."""
        if self.final is not None:
            final = self.final
            return f"the run has ended (its last state, step {final.step}, at t = {final.time:.3f} s)"
        if self.spin_goal is not None:
            return "another SpinTo goal is running (cancel it first)"
        return ""

    def finish_spin_goal(self, result: SpinTo.Result, how: str, restore: bool = False) -> None:
        """End the running goal (``how``: its handle's succeed, abort or canceled); ``restore``: with the
        modes and targets it replaced (set once it no longer runs, so not taken as an override of it)."""
        goal = self.spin_goal
        assert goal is not None
        self.spin_goal = None
        if restore and not (outcome := self.set_parameters_atomically(goal.previous)).successful:
            self.get_logger().error(f"SpinTo: the modes and targets before the goal not restored: {outcome.reason}")
        getattr(goal.handle, how)()
        goal.done.set_result(result)

    def check_spin_cancel(self) -> None:
        """A cancelled SpinTo goal puts back the modes and targets it replaced."""
        goal = self.spin_goal
        if goal is not None and goal.handle.is_cancel_requested:
            self.finish_spin_goal(SpinTo.Result(), "canceled", restore=True)
            self.get_logger().info(f"SpinTo cancelled: modes back to {'+'.join(self.controller.modes)}")

    def spin_goal_progress(self, message: StateSample, inputs: ControlInputs, command: Command) -> None:
        goal = self.spin_goal
        if goal is None:
            return
        if goal.start_work is None:
            goal.start_work = message.motor_work
        goal.work_done = message.motor_work - goal.start_work
        value = goal.value(inputs)
        feedback = SpinTo.Feedback(
            spin_rate=inputs.spin_rate,
            value=value,
            motor_torque=command.motor_torque,
            time_left=goal.time_left(message.time, value),
        )
        goal.handle.publish_feedback(feedback)
        if abs(goal.target - value) <= goal.tolerance:
            result = SpinTo.Result(value=value, work_done=goal.work_done)
            result.time_reached.sec, result.time_reached.nanosec = divmod(message.time_ns, NANOSECONDS_PER_SECOND)
            self.get_logger().info(f"SpinTo reached {value:g} at t = {message.time:.3f} s")
            self.finish_spin_goal(result, "succeed")

    def abort_spin_goal(self, final: StateSample) -> None:
        """The run's last state came before a SpinTo goal's target: the goal is aborted, not left waiting."""
        if self.spin_goal is None:
            return
        inputs = self.control_inputs(final)
        value = self.spin_goal.value(inputs)
        self.get_logger().warning(
            f"SpinTo aborted: the run ended at t = {final.time:.3f} s with {value:g}, "
            f"not within {self.spin_goal.tolerance:g} of {self.spin_goal.target:g}"
        )
        start_work = final.motor_work if self.spin_goal.start_work is None else self.spin_goal.start_work
        self.finish_spin_goal(SpinTo.Result(value=value, work_done=final.motor_work - start_work), "abort")

    # ---------------------------------------------------------------- commands
    def retry_held(self) -> None:
        self.check_spin_cancel()
        message = self.held
        if message is None or self.exit_code is not None:
            return
        missing = self.waiting_for(message)
        if missing:
            waited = time.monotonic() - self.held_since
            if (
                waited >= self.thresholds["stall"].warn
                and time.monotonic() - self.last_stall_report >= STALL_REPORT_PERIOD_S
            ):
                self.last_stall_report = time.monotonic()
                what = f"wall s holding the state of step {message.step}, waiting for {missing}:"
                stall = health.ratio_status(NODE_NAME, "stall", self.thresholds["stall"], waited, what)
                self.diagnostics.publish(health.array(message.time_ns, [stall]))
            if self.hold_timeout and waited >= self.hold_timeout:
                stop_node(
                    self,
                    EXIT_TIMED_OUT,
                    f"gave up after {waited:.1f} s holding the state of step {message.step}: waiting for {missing}",
                )
            return
        self.held = None
        self.configuration = with_end_masses(self.configuration, message.end1_mass, message.end2_mass)
        if message.step >= self.step_count:
            self.final = message
            self.abort_spin_goal(message)
            return  # the final state: no step follows it
        inputs = self.control_inputs(message)
        command = self.controller.command(inputs, self.control_step)
        fields = convert.command_fields(command, message.step + 1, message.time_ns)
        self.publisher.publish(_COMMAND_CODEC.encode(fields))
        self.spin_goal_progress(message, inputs, command)
        if message.step % self.diagnostics_every == 0 and (statuses := self.saturation(inputs, command)):
            self.diagnostics.publish(health.array(message.time_ns, statuses))

    def control_inputs(self, message: StateSample) -> ControlInputs:
        """What the controller measures of ``message``, as the run's plant measures it in a headless run."""
        return self.model.measure(self.configuration, message.fields)

    def saturation(self, inputs: ControlInputs, command: Command) -> list[health.Status]:
        """How much of each finite actuator limit the command uses."""
        uses = health.saturation_uses(
            command.motor_torque, command.axial_force, inputs.motor_rate, self.controller.config.limits
        )
        return [
            health.ratio_status(NODE_NAME, name, self.thresholds[name], use, f"{name} / its limit")
            for name, use in uses.items()
        ]


def main(argv: Sequence[str] | None = None) -> int:
    return run_node(NODE_NAME, __doc__ or "", PARAMETERS, ControllerNode, argv)


if __name__ == "__main__":
    sys.exit(main())
