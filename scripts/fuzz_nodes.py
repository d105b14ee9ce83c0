"""Fuzz campaign over the nodes' runtime surfaces, real processes over DDS, counted per surface (issue 23).

Each surface gets generated inputs (seeded) sent to a running node, and each input's outcome is counted:

    runtime parameters   set_parameters on controller_node (S6) with generated names and values, one to three
                         at a time, each followed by a state whose command must come: refused or taken as the
                         in-process validation says (else wrong); a refused request changes no value and a
                         taken one sets them all (else wrong)
    service              capture_event_node's request_event with generated requests at t = 22 s (a /clock
                         of this script's): refused or taken as the in-process checks say (else wrong); every
                         taken one forwarded on /tether/event_requests (else loss)
    action               SpinTo goals on controller_node (S6) with generated kinds, targets and tolerances:
                         rejected or accepted as the in-process checks say (else wrong); an accepted one is
                         cancelled and must answer, with the modes before it restored (else wrong); at the
                         end, pairs of goals sent at once (one per five): at most one runs, every accepted
                         one is answered; then a goal running at the run's last state must be aborted, one
                         after it rejected
    external controller  `tether sim --controller external` runs of S3 (tau_max 25 MN m, 20 steps) answered by
                         this script with generated commands (huge, non-finite, for past and far-future
                         steps, then the step's own): the run must end with exit 0 and every state, each
                         applied torque within tau_max (else wrong or loss); one input per run
    node parameters      set_parameters on each node of the package started alone (capture_event_node,
                         controller_node, its tuning only with values of other types, dynamics_node,
                         recorder, foxglove_bridge, player), --count requests each of one to three
                         parameters, declared or not, with values of every type: taken only if declared,
                         writable, of its type and not use_sim_time off on a node on /clock, reading back
                         as set or as it was, and no parameter coming or going (else wrong); each node
                         ends with exit 0 on SIGINT (its first request is asked again if not answered)

    traceback   a Python traceback in the node's output;   hang   no answer within --timeout
    wrong       an answer other than the in-process check's, or a value not as it must be;   loss   lost data

controller_node gets S6's initial state at each step, serialised as its dynamics node sends it (a state its
model cannot measure, such as one without the sub-span lengths, is ignored, rightly, and never answered).

Per surface one line, ``SURFACE: tried N  clean N  traceback N  hang N  wrong N  loss N``; exit status 1 if any
column but tried and clean is not 0. Run inside the environment (`source scripts/env.bash`):

    python scripts/fuzz_nodes.py [--count N] [--runs N] [--seed S] [--timeout S] [--surface NAME]...
"""

from __future__ import annotations

import argparse
import math
import os
import random
import subprocess
import sys
import tempfile
import time
from collections import Counter
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

REPOSITORY_ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPOSITORY_ROOT))

SURFACES = ("runtime parameters", "service", "action", "external controller", "node parameters")
COLUMNS = ("clean", "traceback", "hang", "wrong", "loss")
EXAMPLES_SHOWN = 3
PAIR_EVERY = 5
"""The action surface sends one pair of goals at once per this many single goals."""
FIRST_REQUEST_TRIES = 3
SCENARIOS = REPOSITORY_ROOT / "scenarios"
TAU_MAX = 25.0e6
CLOCK_S = 22
"""The simulation time the service surface runs at (a /clock of the script's)."""
HOSTILE = (1e308, -1e308, 1e30, -1e30, 1e10, 1e6, -1.0, 0.0, 0.5, 1.0, 2.0, 5e-324, 1e-300, math.nan, math.inf,
           -math.inf, 0.001, 0.0013, 0.002, 0.05, 0.16, 0.17, 0.5, 0.9, 100.0, 150.0)  # fmt: skip


@dataclass
class Tally:
    surface: str
    counts: Counter[str] = field(default_factory=Counter)
    examples: list[str] = field(default_factory=list)

    def add(self, outcome: str, what: str = "") -> None:
        self.counts[outcome] += 1
        if outcome != "clean" and len(self.examples) < EXAMPLES_SHOWN:
            self.examples.append(f"  {outcome}: {what[:300]}")

    def line(self) -> str:
        tried = sum(self.counts.values())
        return f"{self.surface}: tried {tried}  " + "  ".join(f"{name} {self.counts[name]}" for name in COLUMNS)

    def bad(self) -> bool:
        return any(self.counts[name] for name in COLUMNS[1:])


class NodeProcess:
    """A node (or the tool) as a subprocess whose merged output goes to a file (no pipe to fill)."""

    def __init__(self, command: list[str], log: Path) -> None:
        self.log = log
        self._file = log.open("w")
        self.process = subprocess.Popen(command, stdout=self._file, stderr=subprocess.STDOUT, cwd=REPOSITORY_ROOT)

    def output(self) -> str:
        return self.log.read_text(errors="replace")

    def ended(self) -> bool:
        return self.process.poll() is not None

    def failure(self) -> str:
        """'traceback' or 'loss' (it ended) with its output, or '' while it runs without a traceback."""
        text = self.output()
        if "Traceback (most recent call last)" in text:
            return "traceback"
        return "loss" if self.process.poll() is not None else ""

    def stop(self) -> None:
        if self.process.poll() is None:
            self.process.send_signal(2)
            try:
                self.process.wait(timeout=15)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        self._file.close()


def _node(name: str, scenario: Path, log: Path, *parameters: str) -> NodeProcess:
    from tether_ros.runner.processes import executable

    arguments = [arg for parameter in parameters for arg in ("-p", parameter)]
    return NodeProcess([str(executable(name)), "--ros-args", "-p", f"scenario:={scenario}", *arguments], log)


def _wait(node: Any, condition: Callable[[], bool], timeout_s: float) -> bool:
    import rclpy

    deadline = time.monotonic() + timeout_s
    while not condition():
        if time.monotonic() > deadline:
            return False
        rclpy.spin_once(node, timeout_sec=0.02)
    return True


def _answer(node: Any, future: Any, timeout_s: float) -> Any:
    """The future's result, or None if it did not come in time."""
    return future.result() if _wait(node, future.done, timeout_s) else None


def _first_answer(node: Any, call: Callable[[], Any], timeout_s: float) -> Any:
    """The answer to a node's first request, asked again if it does not come: a server may answer before it
    has discovered the client's reader, and its DDS drops the response ('client will not receive response')."""
    for _ in range(FIRST_REQUEST_TRIES):
        if (answer := _answer(node, call(), timeout_s)) is not None:
            return answer
    return None


def _same(a: Any, b: Any) -> bool:
    return str(a) == str(b)  # NaN-safe, and lists of names compare by their text


class StateSource:
    """Publishes S6's initial state (a rigid tether in orbit, as its dynamics node would) to controller_node,
    one step each: a state the node's model can measure, or the node ignores it (rightly) and never answers."""

    def __init__(self, node: Any, scenario: Path) -> None:
        from tether_msgs.msg import TetherCommand, TetherState

        from tether_ros import convert, topics
        from tether_ros.core.run.build import build_run
        from tether_ros.core.run.loop import Run
        from tether_ros.core.scenario.schema import load_scenario
        from tether_ros.nodes.rclpy_qos import to_rclpy

        run = Run(build_run(load_scenario(scenario)), schedule_scenario_events=False)
        self.node, self.step, self.commands = node, 0, 0
        self.step_count, self._step_ns = run.step_count, run.control_step_ns
        self._outputs, self._fields = run.outputs(), convert.state_fields
        self.publisher = node.create_publisher(TetherState, topics.STATE.name, to_rclpy(topics.STATE.qos))
        self.subscription = node.create_subscription(
            TetherCommand, topics.COMMAND.name, self._on_command, to_rclpy(topics.COMMAND.qos)
        )

    def _on_command(self, message: Any) -> None:
        self.commands += 1

    def matched(self, timeout_s: float) -> bool:
        """True once the node reads our states and we read its commands (a command before that is lost)."""
        return _wait(
            self.node,
            lambda: self.publisher.get_subscription_count() > 0 and self.subscription.get_publisher_count() > 0,
            timeout_s,
        )

    def first_problem(self, timeout_s: float) -> str:
        """'' once the first state is answered, else what is missing (with the node's matches, for a hang)."""
        if self.answered(timeout_s):
            return ""
        return (
            f"no command for the first state ({self.publisher.get_subscription_count()} readers of our states, "
            f"{self.subscription.get_publisher_count()} writers of commands)"
        )

    def answered(self, timeout_s: float, last: bool = False) -> bool:
        """Publish the next state (``last``: the run's last); True once its command came (the last has none)."""
        from tether_ros import cdr, topics

        if not self.matched(timeout_s):
            return False
        self.step = self.step_count if last else self.step + 1
        fields = self._fields(self._outputs, self.step, self.step * self._step_ns, 0)
        before = self.commands
        self.publisher.publish(cdr.encode_message(topics.STATE.type_name, fields))
        return last or _wait(self.node, lambda: self.commands > before, timeout_s)


def _parameter_values(rng: random.Random) -> Any:
    kind = rng.random()
    if kind < 0.6:
        return float(rng.choice(HOSTILE)) * (rng.choice((1.0, -1.0)) if kind < 0.2 else 1.0)
    if kind < 0.8:
        return rng.sample(["constant", "spin_rate", "axial_reset", "warp"], rng.randint(1, 3))
    return rng.choice(["", "spin_rate", "x" * 300, True])


def fuzz_parameters(node: Any, directory: Path, count: int, rng: random.Random, timeout_s: float) -> Tally:
    from rclpy.parameter import Parameter, parameter_value_to_python
    from rclpy.parameter_client import AsyncParameterClient

    from tether_ros.core.run.build import build_run
    from tether_ros.core.run.control import Controller
    from tether_ros.core.scenario.schema import load_scenario
    from tether_ros.nodes.controller_tuning import SETTERS, TuningRefusedError, apply, tuned

    tally = Tally("runtime parameters")
    scenario_path = SCENARIOS / "s6_loss_circular_50.yaml"
    scenario = load_scenario(scenario_path)
    model = Controller(build_run(scenario).controller)
    process = _node("controller_node", scenario_path, directory / "parameters.log", "command_subscribers:=0")
    try:
        client = AsyncParameterClient(node, "controller_node")
        states = StateSource(node, scenario_path)
        problem = "no parameter services" if not client.wait_for_services(timeout_sec=timeout_s * 3) else ""
        if not problem and _first_answer(node, lambda: client.get_parameters(list(SETTERS)), timeout_s) is None:
            problem = "no answer to get_parameters"
        if problem := problem or states.first_problem(timeout_s * 3):
            tally.add(process.failure() or "hang", f"controller_node: {problem}: {process.output()[-200:]}")
            return tally
        names = list(SETTERS)
        for _ in range(count):
            change = [(rng.choice(names), _parameter_values(rng)) for _ in range(rng.randint(1, 3))]
            change = list(dict(change).items())  # one value per name, as a request sets them
            what = ", ".join(f"{name} = {value!r:.40}" for name, value in change)
            try:
                expected_tuning = tuned(model, change, scenario)
            except TuningRefusedError:
                expected_tuning = None
            before = _answer(node, client.get_parameters(names), timeout_s)
            response = _answer(node, client.set_parameters([Parameter(n, value=v) for n, v in change]), timeout_s)
            after = _answer(node, client.get_parameters(names), timeout_s)
            if response is None or before is None or after is None:
                tally.add(process.failure() or "hang", what)
                break
            taken = [result.successful for result in response.results]
            old = dict(zip(names, (parameter_value_to_python(v) for v in before.values), strict=True))
            new = dict(zip(names, (parameter_value_to_python(v) for v in after.values), strict=True))
            if expected_tuning is not None:
                apply(model, expected_tuning)
            if taken != [expected_tuning is not None] * len(change):
                tally.add("wrong", f"{what}: taken {taken}, the in-process check says {expected_tuning is not None}")
            elif not all(taken) and new != old and not _same(new, old):
                tally.add("wrong", f"{what}: refused, yet the values changed")
            elif all(taken) and not all(_same(new[name], value) for name, value in change):
                tally.add("wrong", f"{what}: taken, yet the values are {[new[name] for name, _ in change]}")
            elif not states.answered(timeout_s):
                tally.add(process.failure() or "hang", f"{what}: no command for the next state")
                break
            else:
                tally.add("clean")
    finally:
        process.stop()
    if process.failure() == "traceback":
        tally.add("traceback", process.output()[-300:])
    return tally


def _request(rng: random.Random, index: int) -> Any:
    from geometry_msgs.msg import Vector3
    from tether_msgs.msg import PayloadEventRequest

    def number() -> float:
        return float(rng.choice(HOSTILE + (30.0, 100.0, 500.0, 1.0e7, 22.0)))

    request = PayloadEventRequest(
        id=rng.choice([f"e{index}", f"e{index}", "", "a b", "x" * rng.choice((100, 101, 200_000)), "dup"]),
        group=rng.choice(["", "", "g", "x" * 101]), kind=rng.choice((0, 1, 2, 2, 7)), end=rng.choice((1, 2, 0, 3)),
        trigger=rng.choice((0, 0, 1, 2, 3, 9)), time=number(), mass=number(), fraction=number(),
        add_mass=rng.random() < 0.3, velocity_mode=rng.choice((0, 1, 2, 3, 5)), dv=number(), alpha=number(),
        arrival_apogee=number(),
    )  # fmt: skip
    request.velocity = Vector3(x=number(), y=number(), z=0.0)
    request.separation_velocity = Vector3(x=number(), y=number(), z=0.0)
    return request


def fuzz_service(node: Any, directory: Path, count: int, rng: random.Random, timeout_s: float) -> Tally:
    from builtin_interfaces.msg import Time
    from rosgraph_msgs.msg import Clock
    from tether_msgs.msg import PayloadEventRequest
    from tether_msgs.srv import RequestPayloadEvent

    from tether_ros import convert, topics
    from tether_ros.core.enumerations import EVENT_KINDS
    from tether_ros.core.scenario.schema import ScenarioError
    from tether_ros.nodes.rclpy_qos import to_rclpy

    tally = Tally("service")
    forwarded: list[str] = []
    clock = node.create_publisher(Clock, topics.CLOCK.name, to_rclpy(topics.CLOCK.qos))
    timer = node.create_timer(0.05, lambda: clock.publish(Clock(clock=Time(sec=CLOCK_S))))
    node.create_subscription(PayloadEventRequest, topics.EVENT_REQUESTS.name, lambda m: forwarded.append(m.id),
                             to_rclpy(topics.EVENT_REQUESTS.qos))  # fmt: skip
    process = _node("capture_event_node", SCENARIOS / "s3_motorised_circular.yaml", directory / "service.log")
    requested: set[str] = set()
    accepted: list[str] = []
    try:
        client = node.create_client(RequestPayloadEvent, "/capture_event_node/request_event")
        started = time.monotonic()
        refused = RequestPayloadEvent.Request(request=PayloadEventRequest(id="warm-up", kind=len(EVENT_KINDS)))
        if not client.wait_for_service(timeout_sec=timeout_s * 3) or not _wait(
            node, lambda: node.count_subscribers(topics.CLOCK.name) > 0 and time.monotonic() - started > 1.0,
            timeout_s * 3,
        ) or _first_answer(node, lambda: client.call_async(refused), timeout_s) is None:  # fmt: skip
            tally.add(process.failure() or "hang", f"capture_event_node never answered: {process.output()[-200:]}")
            return tally
        for index in range(count):
            request = _request(rng, index)
            try:
                event = convert.event_from_request(request)
            except ScenarioError:
                expected = False
            else:
                expected = event.id not in requested and not (event.trigger == "time" and event.time < CLOCK_S)
            what = f"{request.id[:30]!r} kind {request.kind} trigger {request.trigger} time {request.time:g}"
            answer = _answer(node, client.call_async(RequestPayloadEvent.Request(request=request)), timeout_s)
            if answer is None:
                tally.add(process.failure() or "hang", what)
                break
            if answer.accepted:
                requested.add(answer.id)
                accepted.append(answer.id)
            if answer.accepted != expected:
                tally.add("wrong", f"{what}: accepted {answer.accepted} ({answer.reason[:100]}), expected {expected}")
            elif not answer.accepted and not answer.reason:
                tally.add("wrong", f"{what}: refused without a reason")
            else:
                tally.add("clean")
        if not _wait(node, lambda: len(forwarded) >= len(accepted), timeout_s):
            missing = sorted(set(accepted) - set(forwarded))
            tally.add("loss", f"{len(missing)} accepted requests never forwarded: {missing[:5]}")
    finally:
        timer.cancel()
        process.stop()
    if process.failure() == "traceback":
        tally.add("traceback", process.output()[-300:])
    return tally


def _spin_goal(rng: random.Random, goal_type: Any) -> Any:
    tolerance = float(rng.choice((0.0, 0.0, 1e-5, 1.0, -1.0, math.nan, math.inf)))
    target = float(rng.choice((*HOSTILE, 500.0)))
    return goal_type(target_kind=rng.choice((0, 1, 1, 2)), target=target, tolerance=tolerance)


def _goal_pair(node: Any, spin_to: Any, parameters: Any, states: StateSource, pair: list[Any], model: Any,
               scenario: Any, tally: Tally, process: NodeProcess, timeout_s: float) -> bool:  # fmt: skip
    """Two goals sent at once (two operators): each refused by the in-process checks is rejected, at most one
    runs, and every accepted one is answered, the modes restored after the cancel of the one that ran (else
    wrong or hang). False once the node no longer answers."""
    from action_msgs.msg import GoalStatus
    from rclpy.parameter import parameter_value_to_python

    from tether_ros.nodes.controller_node import SPIN_TO_TARGETS
    from tether_ros.nodes.controller_tuning import apply, spin_goal_changes, spin_goal_problem, tuned

    what = " and ".join(f"kind {g.target_kind} target {g.target:g} tolerance {g.tolerance:g}" for g in pair)
    what = f"{what}, at once"
    handles = [_answer(node, future, timeout_s) for future in [spin_to.send_goal_async(goal) for goal in pair]]
    if any(handle is None for handle in handles):
        tally.add(process.failure() or "hang", f"{what}: no goal response")
        return False
    allowed = [not spin_goal_problem(model, scenario, SPIN_TO_TARGETS, g.target_kind, g.target, g.tolerance)
               for g in pair]  # fmt: skip
    accepted = [(goal, handle) for goal, handle in zip(pair, handles, strict=True) if handle.accepted]
    states.answered(timeout_s)
    for _, handle in accepted:
        _answer(node, handle.cancel_goal_async(), timeout_s)
    results = [_answer(node, handle.get_result_async(), timeout_s) for _, handle in accepted]
    modes = _answer(node, parameters.get_parameters(["modes"]), timeout_s)
    if any(result is None for result in results) or modes is None:
        tally.add(process.failure() or "hang", f"{what}: an accepted goal never answered")
        return False
    statuses = [result.status for result in results]
    ran = [(goal, status) for (goal, _), status in zip(accepted, statuses, strict=True)
           if status != GoalStatus.STATUS_ABORTED]  # fmt: skip
    restored = list(parameter_value_to_python(modes.values[0]))
    if any(handle.accepted and not ok for handle, ok in zip(handles, allowed, strict=True)):
        tally.add("wrong", f"{what}: accepted {[h.accepted for h in handles]}, the in-process checks say {allowed}")
    elif len(ran) > 1 or any(s not in (GoalStatus.STATUS_CANCELED, GoalStatus.STATUS_SUCCEEDED) for _, s in ran):
        tally.add("wrong", f"{what}: statuses {statuses} after the cancels (at most one may run)")
    elif not any(s == GoalStatus.STATUS_SUCCEEDED for _, s in ran) and restored != list(model.modes):
        tally.add("wrong", f"{what}: modes {restored} after the cancels, {list(model.modes)} before")
    else:
        tally.add("clean")
    for goal, status in ran:
        if status == GoalStatus.STATUS_SUCCEEDED:  # the loop holds the target: the model too
            changes = spin_goal_changes(model, SPIN_TO_TARGETS[goal.target_kind], goal.target)
            apply(model, tuned(model, changes, scenario))
    return True


def _end_run(node: Any, spin_to: Any, states: StateSource, goal: Any, tally: Tally, process: NodeProcess,
             timeout_s: float) -> bool:  # fmt: skip
    """Publish the run's last state while ``goal`` runs: True once the node has taken it (the goal aborted, as
    the last state aborts a running goal), so that a goal sent next comes after it; else tallied, False."""
    from action_msgs.msg import GoalStatus

    what = "a goal running at the run's last state"
    handle = _answer(node, spin_to.send_goal_async(goal), timeout_s)
    if handle is None or not handle.accepted:
        tally.add(process.failure() or ("hang" if handle is None else "wrong"), f"{what}: not accepted")
        return False
    states.answered(timeout_s, last=True)
    result = _answer(node, handle.get_result_async(), timeout_s)
    if result is None:
        tally.add(process.failure() or "hang", f"{what}: never aborted")
        return False
    if result.status != GoalStatus.STATUS_ABORTED:
        tally.add("wrong", f"{what}: status {result.status}, not aborted")
        return False
    return True


def fuzz_action(node: Any, directory: Path, count: int, rng: random.Random, timeout_s: float) -> Tally:
    from action_msgs.msg import GoalStatus
    from rclpy.action import ActionClient
    from rclpy.parameter import parameter_value_to_python
    from rclpy.parameter_client import AsyncParameterClient
    from tether_msgs.action import SpinTo

    from tether_ros.core.run.build import build_run
    from tether_ros.core.run.control import Controller
    from tether_ros.core.scenario.schema import load_scenario
    from tether_ros.nodes.controller_tuning import apply, spin_goal_changes, spin_goal_problem, tuned

    tally = Tally("action")
    scenario_path = SCENARIOS / "s6_loss_circular_50.yaml"
    scenario = load_scenario(scenario_path)
    model = Controller(build_run(scenario).controller)
    targets = {SpinTo.Goal.TARGET_SPIN_RATE: "target_spin_rate", SpinTo.Goal.TARGET_TIP_SPEED: "target_tip_speed"}
    process = _node("controller_node", scenario_path, directory / "action.log", "command_subscribers:=0")
    try:
        spin_to = ActionClient(node, SpinTo, "/controller_node/spin_to")
        parameters = AsyncParameterClient(node, "controller_node")
        states = StateSource(node, scenario_path)
        problem = "no action server" if not spin_to.wait_for_server(timeout_sec=timeout_s * 3) else ""
        rejected = SpinTo.Goal(target_kind=len(targets))  # no target kind: rejected, whenever it comes
        if not problem and _first_answer(node, lambda: spin_to.send_goal_async(rejected), timeout_s) is None:
            problem = "no answer to a goal"
        if not problem and _first_answer(node, lambda: parameters.get_parameters(["modes"]), timeout_s) is None:
            problem = "no answer to get_parameters"
        if problem := problem or states.first_problem(timeout_s * 3):
            tally.add(process.failure() or "hang", f"controller_node: {problem}: {process.output()[-200:]}")
            return tally
        for index in range(count + 1):
            last = index == count  # the last goal comes after the run's last state
            goal = _spin_goal(rng, SpinTo.Goal)
            if last:
                pairs = ([_spin_goal(rng, SpinTo.Goal) for _ in range(2)] for _ in range(max(1, count // PAIR_EVERY)))
                if not all(_goal_pair(node, spin_to, parameters, states, pair, model, scenario, tally, process,
                                      timeout_s) for pair in pairs):  # fmt: skip
                    break
                goal = SpinTo.Goal(target_kind=0, target=0.0013, tolerance=1e-5)
                if not _end_run(node, spin_to, states, goal, tally, process, timeout_s):
                    break
            what = f"kind {goal.target_kind} target {goal.target:g} tolerance {goal.tolerance:g}" + (
                " after the last state" if last else ""
            )
            expected = not last and not spin_goal_problem(
                model, scenario, targets, goal.target_kind, goal.target, goal.tolerance
            )
            handle = _answer(node, spin_to.send_goal_async(goal), timeout_s)
            if handle is None:
                tally.add(process.failure() or "hang", what)
                break
            if handle.accepted != expected:
                tally.add("wrong", f"{what}: accepted {handle.accepted}, expected {expected}")
                if not handle.accepted:
                    continue
            if not handle.accepted:
                tally.add("clean")
                continue
            states.answered(timeout_s)
            _answer(node, handle.cancel_goal_async(), timeout_s)
            result = _answer(node, handle.get_result_async(), timeout_s)
            modes = _answer(node, parameters.get_parameters(["modes"]), timeout_s)
            if result is None or modes is None:
                tally.add(process.failure() or "hang", f"{what}: no answer to the cancel")
                break
            restored = parameter_value_to_python(modes.values[0])
            if result.status not in (GoalStatus.STATUS_CANCELED, GoalStatus.STATUS_SUCCEEDED):
                tally.add("wrong", f"{what}: status {result.status} after a cancel")
            elif result.status == GoalStatus.STATUS_CANCELED and list(restored) != list(model.modes):
                tally.add("wrong", f"{what}: modes {restored} after the cancel, {list(model.modes)} before")
            else:
                tally.add("clean")
            if result.status == GoalStatus.STATUS_SUCCEEDED:  # the loop holds the target: the model too
                apply(model, tuned(model, spin_goal_changes(model, targets[goal.target_kind], goal.target), scenario))
    finally:
        process.stop()
    if process.failure() == "traceback":
        tally.add("traceback", process.output()[-300:])
    return tally


def fuzz_external(node: Any, directory: Path, runs: int, rng: random.Random, timeout_s: float) -> Tally:
    from tether_msgs.msg import TetherCommand, TetherState

    from tether_ros import topics
    from tether_ros.bags.tables import read_topic
    from tether_ros.nodes.rclpy_qos import to_rclpy

    from tests.ros.sim_runs import scenario_variant

    tally = Tally("external controller")

    def edit(document: dict[str, Any]) -> None:
        document["duration"] = 100.0
        document["actuators"]["tau_max"] = TAU_MAX

    scenario = scenario_variant(directory, "s3_motorised_circular", "external.yaml", edit)
    publisher = node.create_publisher(TetherCommand, topics.COMMAND.name, to_rclpy(topics.COMMAND.qos))

    def on_state(state: Any) -> None:
        for _ in range(rng.randint(0, 3)):  # junk: past, far-future and absurd steps with hostile values
            step = rng.choice((0, state.step, state.step + 2, state.step + 150, 2**64 - 1))
            publisher.publish(TetherCommand(step=step, motor_torque=float(rng.choice(HOSTILE))))
        torque, force = float(rng.choice(HOSTILE)), float(rng.choice(HOSTILE))
        publisher.publish(TetherCommand(step=state.step + 1, motor_torque=torque, axial_force=force))
        if not (math.isfinite(torque) and math.isfinite(force)) or rng.random() < 0.2:  # refused: a valid one follows
            publisher.publish(TetherCommand(step=state.step + 1, motor_torque=1.0e6))

    subscription = node.create_subscription(TetherState, topics.STATE.name, on_state, to_rclpy(topics.STATE.qos))
    try:
        for run in range(runs):
            bag = directory / f"external_{run}"
            command = [sys.executable, "-m", "tether_ros.cli.main", "sim", str(scenario), "-o", str(bag),
                       "--controller", "external", "--quiet"]  # fmt: skip
            tool = NodeProcess(command, directory / f"external_{run}.log")
            finished = _wait(node, tool.ended, timeout_s * 12)
            tool.stop()
            what = f"run {run}: exit {tool.process.returncode}"
            if "Traceback (most recent call last)" in tool.output():
                tally.add("traceback", tool.output()[-300:])
            elif not finished:
                tally.add("hang", what)
            elif tool.process.returncode != 0:
                tally.add("loss", f"{what}: {tool.output()[-200:]}")
            else:
                torques = list(read_topic(bag, topics.STATE.name).column("motor_torque"))
                if len(torques) != 21:
                    tally.add("loss", f"{what}: {len(torques)} states of 21")
                elif not all(abs(value) <= TAU_MAX for value in torques):
                    tally.add("wrong", f"{what}: a torque beyond tau_max applied: {max(map(abs, torques)):g}")
                else:
                    tally.add("clean")
    finally:
        node.destroy_subscription(subscription)
    return tally


def _parameter_targets(directory: Path) -> list[tuple[str, bool, list[str]]]:
    """(node, on simulation time, its parameters): every node of the package, started alone, waiting (the
    player for a reader of /tether/state that never comes)."""
    from tests.ros.sim_runs import short_scenario

    bag = directory / "played"
    scenario = short_scenario(directory)
    command = [sys.executable, "-m", "tether_ros.cli.main", "sim", str(scenario), "--headless", "-q", "-o", str(bag)]
    subprocess.run(command, cwd=REPOSITORY_ROOT, check=True, capture_output=True)
    s3, s6 = SCENARIOS / "s3_motorised_circular.yaml", SCENARIOS / "s6_loss_circular_50.yaml"
    return [
        ("capture_event_node", True, [f"scenario:={s3}"]),
        ("controller_node", True, [f"scenario:={s6}", "command_subscribers:=0"]),
        ("dynamics_node", True, [f"scenario:={s3}", "startup_timeout:=0.0"]),
        ("recorder", False, [f"output:={directory / 'recorded'}"]),
        ("foxglove_bridge", False, ["port:=0"]),
        ("player", False, [f"bag:={bag}", "wait_for_topics:=[/tether/state]", "wait_timeout_s:=0.0"]),
    ]


def fuzz_node_parameters(node: Any, directory: Path, count: int, rng: random.Random, timeout_s: float) -> Tally:
    from rclpy.parameter import Parameter, parameter_value_to_python
    from rclpy.parameter_client import AsyncParameterClient

    from tether_ros.nodes.controller_tuning import SETTERS
    from tether_ros.runner.processes import executable

    from tests.fuzz.node_parameters import Declared, request, same, taken

    tally = Tally("node parameters")
    for name, simulation_time, parameters in _parameter_targets(directory):
        arguments = [arg for parameter in parameters for arg in ("-p", parameter)]
        process = NodeProcess([str(executable(name)), "--ros-args", *arguments], directory / f"{name}.log")
        try:
            client = AsyncParameterClient(node, name)
            listed: Any = client.wait_for_services(timeout_sec=timeout_s * 3) and _first_answer(
                node, client.list_parameters, timeout_s
            )
            described = listed and _answer(node, client.describe_parameters(listed.result.names), timeout_s)
            if not described:
                tally.add(process.failure() or "hang", f"{name}: no parameter services: {process.output()[-200:]}")
                continue
            listed_names = list(listed.result.names)
            # One unset parameter (a string array declared without a value) empties a get_parameters answer.
            names = [
                n for n in listed_names if (got := _answer(node, client.get_parameters([n]), timeout_s)) and got.values
            ]
            declared = [Declared(d.name, d.type, d.read_only) for d in described.descriptors]
            by_name = {parameter.name: parameter for parameter in declared}
            other_types = frozenset(SETTERS) if name == "controller_node" else frozenset()  # their own surface
            for _ in range(count):
                changes = request(rng, declared, other_types)
                what = f"{name}: " + ", ".join(change.text() for change in changes)
                expected = [taken(change, by_name, simulation_time) for change in changes]
                if name == "controller_node":  # its set_parameters takes a request whole
                    expected = [all(expected)] * len(expected)
                before = _answer(node, client.get_parameters(names), timeout_s)
                sent = [Parameter(change.name, Parameter.Type(change.type), change.value) for change in changes]
                response = _answer(node, client.set_parameters(sent), timeout_s)
                after = _answer(node, client.get_parameters(names), timeout_s)
                relisted = _answer(node, client.list_parameters(), timeout_s)
                if None in (before, response, after, relisted):
                    tally.add(process.failure() or "hang", what)
                    break
                old = dict(zip(names, (parameter_value_to_python(v) for v in before.values), strict=True))
                new = dict(zip(names, (parameter_value_to_python(v) for v in after.values), strict=True))
                results = [result.successful for result in response.results]
                changed = sorted(set(relisted.result.names) ^ set(listed_names))
                if results != expected:
                    reasons = [result.reason[:60] for result in response.results]
                    tally.add("wrong", f"{what}: taken {results} ({reasons}), must be {expected}")
                elif changed:
                    tally.add("wrong", f"{what}: the parameters {changed} came or went")
                    listed_names = list(relisted.result.names)
                elif any(
                    not same(new[change.name], change.value if ok else old[change.name])
                    for change, ok in zip(changes, results, strict=True)
                    if change.name in new
                ):
                    tally.add("wrong", f"{what}: the values read back are {[new.get(c.name) for c in changes]}")
                elif process.failure():
                    tally.add(process.failure(), f"{what}: {process.output()[-300:]}")
                    break
                else:
                    tally.add("clean")
        finally:
            process.stop()
        if process.failure() == "traceback":
            tally.add("traceback", f"{name}: {process.output()[-300:]}")
        elif process.process.returncode != 0:
            tally.add("loss", f"{name}: exit {process.process.returncode} on SIGINT: {process.output()[-200:]}")
    return tally


@contextmanager
def _ros_domain() -> Iterator[None]:
    """A ROS domain of the campaign's own (reserved as the tests reserve theirs), localhost discovery."""
    from tether_ros.runner.domains import reserved_domain_id

    with reserved_domain_id() as domain_id:
        os.environ["ROS_DOMAIN_ID"] = str(domain_id)
        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
        yield


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--count", type=int, default=40, help="inputs per surface (default: %(default)s)")
    parser.add_argument("--runs", type=int, default=2, help="external controller runs (default: %(default)s)")
    parser.add_argument("--seed", type=int, default=23, help="seed of the inputs (default: %(default)s)")
    parser.add_argument("--timeout", type=float, default=10.0, help="wall s for an answer (default: %(default)s)")
    parser.add_argument("--surface", action="append", choices=SURFACES, help="only these (default: all)")
    args = parser.parse_args(argv)
    rng = random.Random(args.seed)
    tallies = []
    with _ros_domain(), tempfile.TemporaryDirectory(prefix="tether_fuzz_nodes_") as name:
        import rclpy

        rclpy.init()
        try:
            for surface in args.surface or SURFACES:
                node = rclpy.create_node("fuzz_nodes_" + surface.replace(" ", "_"))
                try:
                    if surface == "runtime parameters":
                        tallies.append(fuzz_parameters(node, Path(name), args.count, rng, args.timeout))
                    elif surface == "service":
                        tallies.append(fuzz_service(node, Path(name), args.count, rng, args.timeout))
                    elif surface == "action":
                        tallies.append(fuzz_action(node, Path(name), args.count, rng, args.timeout))
                    elif surface == "external controller":
                        tallies.append(fuzz_external(node, Path(name), args.runs, rng, args.timeout))
                    else:
                        tallies.append(fuzz_node_parameters(node, Path(name), args.count, rng, args.timeout))
                finally:
                    node.destroy_node()
                print(tallies[-1].line(), flush=True)
        finally:
            rclpy.try_shutdown()
    print(f"fuzz_nodes (seed {args.seed}):")
    for tally in tallies:
        print(tally.line())
        for example in tally.examples:
            print(example)
    return 1 if any(tally.bad() for tally in tallies) else 0


if __name__ == "__main__":
    sys.exit(main())
