"""What every tether_ros node shares: QoS from the topic table, declared parameters, a clean main(), the
generated class of a message type.

Parameters are declared with a description and, for numbers, a range, so ``ros2 param describe`` tells a
user what each one means and a ROS parameter file (``--ros-args --params-file FILE``) that sets one out of
range is refused at start-up by rclpy itself.
"""

from __future__ import annotations

import argparse
import importlib
import signal
import sys
from collections.abc import Callable, Sequence
from typing import Any

import rclpy
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult
from rclpy.exceptions import ParameterException
from rclpy.executors import Executor, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter

from tether_ros.core.errors import CoreError
from tether_ros.core.scenario.schema import Scenario, ScenarioError, load_scenario
from tether_ros.nodes.errors import NodeError
from tether_ros.runner.protocol import EXIT_OK, EXIT_USAGE, OUTCOME_PREFIX

SPIN_TIMEOUT_S = 0.1
"""Wall seconds a node's spin_once waits for work: how long a stop request may wait for the spin loop."""
ACK_TIMEOUT_S = 10.0
"""Wall seconds a node waits at its end for the subscribers to acknowledge its last messages."""


class NodeConfigurationError(NodeError, ValueError):
    """A node parameter that cannot be used; the message names the parameter."""


def declare(
    node: Node,
    name: str,
    default: Any,
    description: str,
    *,
    minimum: float | None = None,
    maximum: float | None = None,
    read_only: bool = True,
) -> Any:
    """Declare a parameter with its description and range; return its value."""
    descriptor = ParameterDescriptor(description=description, read_only=read_only)
    if isinstance(default, bool) or (minimum is None and maximum is None):
        pass
    elif isinstance(default, int):
        descriptor.integer_range = [
            IntegerRange(from_value=int(minimum or 0), to_value=int(maximum or 2**31 - 1), step=0)
        ]
    elif isinstance(default, float):
        descriptor.floating_point_range = [
            FloatingPointRange(from_value=float(minimum or 0.0), to_value=float(maximum or 1e300), step=0.0)
        ]
    return node.declare_parameter(name, default, descriptor).value


USE_SIM_TIME = "use_sim_time"


def _refuse_unnamed(parameters: list[Parameter]) -> SetParametersResult:
    # rclpy's check for undeclared names skips a falsy one: set_parameters naming '' declared it.
    if any(not parameter.name for parameter in parameters):
        return SetParametersResult(successful=False, reason="a parameter needs a name ('' is none)")
    return SetParametersResult(successful=True)


def _keep_simulation_time(parameters: list[Parameter]) -> SetParametersResult:
    for parameter in parameters:
        if parameter.name == USE_SIM_TIME and parameter.value is not True:
            return SetParametersResult(
                successful=False, reason=f"{USE_SIM_TIME} stays true: this node runs on the simulation's /clock"
            )
    return SetParametersResult(successful=True)


class TetherNode(Node):
    """A node of the package: its parameter services refuse a parameter without a name."""

    def __init__(self, node_name: str, **options: Any) -> None:
        super().__init__(node_name, **options)
        self.add_on_set_parameters_callback(_refuse_unnamed)


class SimulationTimeNode(TetherNode):
    """A node on the run's /clock: ``use_sim_time`` true, and refused if turned off at runtime (the node would
    then judge and stamp by the wall clock: capture_event_node refused a request at t = 30 s of a run at 22 s
    as past, the run being at 1.8e9 s, and stamped what it forwarded so)."""

    def __init__(self, node_name: str, **options: Any) -> None:
        super().__init__(node_name, parameter_overrides=[Parameter(USE_SIM_TIME, Parameter.Type.BOOL, True)], **options)
        self.add_on_set_parameters_callback(_keep_simulation_time)


def scenario_parameter(node: Node) -> Scenario:
    """Declare and load the ``scenario`` parameter (path of the scenario YAML every node reads)."""
    path = declare(node, "scenario", "", "path of the scenario YAML file (docs/architecture.md, Scenarios)")
    if not path:
        raise NodeConfigurationError("parameter 'scenario' is required: the path of a scenario YAML file")
    try:
        return load_scenario(path)
    except ScenarioError as error:
        raise NodeConfigurationError(f"parameter 'scenario': {error}") from None


def stop_node(node: Node, code: int, reason: str) -> None:
    """End ``node``'s spin (:func:`run_node`) with ``code``; the reason is logged and printed on an OUTCOME line."""
    node.get_logger().error(reason)
    print(f"{OUTCOME_PREFIX}{reason}", flush=True)
    node.exit_code = code  # type: ignore[attr-defined]


def help_parser(program: str, description: str, parameters: Sequence[tuple[str, str]]) -> argparse.ArgumentParser:
    """``--help`` for a node: it names the parameters, which are set with ``--ros-args -p name:=value``."""
    epilog = "parameters (set with --ros-args -p NAME:=VALUE or --params-file FILE):\n" + "\n".join(
        f"  {name:<26} {text}" for name, text in parameters
    )
    return argparse.ArgumentParser(
        prog=program, description=description, epilog=epilog, formatter_class=argparse.RawDescriptionHelpFormatter
    )


def parse_help(
    program: str, description: str, parameters: Sequence[tuple[str, str]], argv: Sequence[str] | None = None
) -> list[str]:
    """Answer ``--help`` (and refuse unknown options) before rclpy starts; return the ``--ros-args`` part."""
    arguments = list(sys.argv[1:] if argv is None else argv)
    ros_arguments = arguments[arguments.index("--ros-args") :] if "--ros-args" in arguments else []
    help_parser(program, description, parameters).parse_args(arguments[: len(arguments) - len(ros_arguments)])
    return ros_arguments


def make_executor() -> Executor:
    """rclpy's EventsExecutor where this rclpy has it (Jazzy 7.1 and newer), else the single-threaded one."""
    try:
        from rclpy.experimental import EventsExecutor
    except ImportError:
        return SingleThreadedExecutor()
    return EventsExecutor()


def run_node(
    program: str,
    description: str,
    parameters: Sequence[tuple[str, str]],
    make_node: Callable[[], Node],
    argv: Sequence[str] | None = None,
) -> int:
    """Parse ``--help``, start rclpy, spin the node until it finishes or a signal arrives, shut down cleanly.

    A node finishes by setting ``node.exit_code`` (an int); SIGINT and SIGTERM end the spin with status 0
    after ``node.on_shutdown()`` (if defined) has run.
    """
    ros_arguments = parse_help(program, description, parameters, argv)
    rclpy.init(args=[program, *ros_arguments], signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    stop_requested = False

    def request_stop(signum: int, frame: object) -> None:
        del signum, frame
        nonlocal stop_requested
        stop_requested = True

    signal.signal(signal.SIGINT, request_stop)
    signal.signal(signal.SIGTERM, request_stop)
    node: Node | None = None
    # One executor for the whole run (rclpy.spin_once(node) would add and remove the node every call);
    # the events executor dispatches in C++, several times faster than SingleThreadedExecutor.
    executor = make_executor()
    try:
        try:
            node = make_node()
        except (ScenarioError, CoreError) as error:  # what the model refuses while the node builds it
            raise NodeConfigurationError(f"parameter 'scenario': {error}") from None
        executor.add_node(node)
        while rclpy.ok() and not stop_requested and getattr(node, "exit_code", None) is None:
            executor.spin_once(timeout_sec=SPIN_TIMEOUT_S)
        on_shutdown = getattr(node, "on_shutdown", None)
        if on_shutdown is not None:
            on_shutdown()
        code = getattr(node, "exit_code", None)
        return EXIT_OK if code is None else int(code)
    except (NodeConfigurationError, ParameterException) as error:
        # ParameterException: a value out of its declared range or of the wrong type, e.g. from a params file.
        print(f"{program}: error: {error}", file=sys.stderr)
        return EXIT_USAGE
    finally:
        executor.shutdown()
        if node is not None:
            node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()


def message_class(type_name: str) -> type | None:
    """The generated Python class of ``pkg/msg/Type``, or None if it is not installed."""
    package, _, name = type_name.partition("/msg/")
    try:
        module = importlib.import_module(f"{package}.msg")
    except ImportError:
        return None
    found = getattr(module, name, None)
    return found if isinstance(found, type) else None
