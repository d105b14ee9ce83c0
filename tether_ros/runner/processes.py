"""The process runner behind ``tether sim``: the three nodes and the recorder as separate ROS 2 processes.

Start order: the recorder, then the controller and the capture-event node, then the dynamics node, which
waits (lockstep) until every topic it publishes has a subscriber and it holds the scheduled event requests.
The run ends when the dynamics node exits: it has waited until every subscriber acknowledged its last
messages, so the others are then stopped with SIGINT, the recorder last, which closes the bag.
If any process dies first, the others are stopped the same way, the runner names the process and prints
its last log lines, and the bag (closed by the recorder, or repairable) still reads.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from tether_ros.core.scenario import Scenario
from tether_ros.runner.progress import Progress

EXIT_OK = 0
EXIT_RUN_FAILED = 1
EXIT_INTERRUPTED = 130
POLL_INTERVAL_S = 0.05
STOP_TIMEOUT_S = 15.0
"""Wall seconds a process gets to exit after SIGINT before it is killed."""
LOG_TAIL_LINES = 20
PROGRESS_PREFIX = "PROGRESS "
"""Lines the dynamics node prints on stdout for the runner's progress display."""


class ExecutableNotFoundError(FileNotFoundError):
    """The workspace is not built (or not sourced), so a node's executable is missing."""


def executable(name: str) -> Path:
    """The installed executable ``lib/tether_ros/<name>``, found the way ``ros2 run`` finds it."""
    from ament_index_python.packages import PackageNotFoundError, get_package_prefix

    try:
        path = Path(get_package_prefix("tether_ros")) / "lib" / "tether_ros" / name
    except PackageNotFoundError:
        raise ExecutableNotFoundError(
            "tether_ros is not installed in this environment: run `make build` (or source install/setup.bash)"
        ) from None
    if not path.is_file():
        raise ExecutableNotFoundError(f"{path} is missing: rebuild with `make build`")
    return path


@dataclass
class NodeProcess:
    name: str
    command: list[str]
    log_path: Path
    process: subprocess.Popen[bytes] | None = None

    def start(self, environment: dict[str, str]) -> None:
        with self.log_path.open("wb") as log:  # the child keeps its own copy of the descriptor
            self.process = subprocess.Popen(self.command, stdout=log, stderr=subprocess.STDOUT, env=environment)

    @property
    def returncode(self) -> int | None:
        return None if self.process is None else self.process.poll()

    def stop(self) -> int | None:
        """SIGINT, then SIGKILL after ``STOP_TIMEOUT_S``; returns the exit status."""
        if self.process is None:
            return None
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGINT)
            try:
                self.process.wait(STOP_TIMEOUT_S)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        return self.process.returncode

    def tail(self, lines: int = LOG_TAIL_LINES) -> str:
        text = self.log_path.read_text(encoding="utf-8", errors="replace").splitlines()
        return "\n".join(line for line in text[-lines:] if not line.startswith(PROGRESS_PREFIX))

    def last_progress(self) -> tuple[float, int] | None:
        try:
            with self.log_path.open("rb") as log:
                log.seek(max(0, self.log_path.stat().st_size - 4096))
                chunk = log.read().decode("utf-8", errors="replace")
        except OSError:
            return None
        for line in reversed(chunk.splitlines()):
            if line.startswith(PROGRESS_PREFIX):
                parts = line.split()
                if len(parts) == 3:
                    return float(parts[1]), int(parts[2])
        return None


def node_processes(scenario_path: Path, scenario: Scenario, output: Path, log_dir: Path) -> list[NodeProcess]:
    """The four processes in start order, with the parameters that make them a lockstep run."""
    scenario_arg = f"scenario:={scenario_path.resolve()}"

    def node(name: str, *parameters: str) -> NodeProcess:
        arguments = ["--ros-args"]
        for parameter in parameters:
            arguments += ["-p", parameter]
        return NodeProcess(name, [str(executable(name)), *arguments], log_dir / f"{name}.log")

    record = scenario.record
    recorder_parameters = [
        f"output:={output.resolve()}",
        f"scenario_name:={scenario.name}",
        f"scenario_file:={scenario_path.resolve()}",
        f"compression:={record.compression}",
    ]
    if record.topics != "all":
        recorder_parameters.append(f"topics:=[{','.join(record.topics)}]")
    return [
        node("recorder", *recorder_parameters),
        node("controller_node", scenario_arg, "command_subscribers:=2"),
        node("capture_event_node", scenario_arg),
        node(
            "dynamics_node",
            scenario_arg,
            "state_subscribers:=2",  # the controller and the recorder
            "wait_for_recorder:=true",
            f"expected_event_requests:={len(scenario.events)}",
            "progress_interval:=0.5",
        ),
    ]


def _stop_all(processes: Sequence[NodeProcess]) -> dict[str, int | None]:
    """Stop the nodes, the recorder last so that it records everything the others sent."""
    recorder, *nodes = processes
    statuses = {process.name: process.stop() for process in reversed(nodes)}
    statuses[recorder.name] = recorder.stop()
    return statuses


def _interrupt_on_sigterm() -> None:
    """SIGTERM (a CI timeout, ``kill``) stops the run as cleanly as Ctrl-C does."""

    def handler(signum: int, frame: object) -> None:
        del signum, frame
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, handler)


def run_processes(scenario_path: Path, scenario: Scenario, output: Path, progress: Progress) -> int:
    """Run the scenario through all processes into ``output``; the exit status of ``tether sim``."""
    _interrupt_on_sigterm()
    environment = dict(os.environ)
    environment.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    environment["PYTHONUNBUFFERED"] = "1"
    log_dir = Path(tempfile.mkdtemp(prefix=f"tether_sim_{scenario.name}_"))
    processes = node_processes(scenario_path, scenario, output, log_dir)
    dynamics = processes[-1]
    started = time.monotonic()
    try:
        for process in processes:
            process.start(environment)
        while dynamics.returncode is None:
            dead = [process for process in processes[:-1] if process.returncode is not None]
            if dead:
                return _failed(dead[0], processes, output, log_dir)
            if (latest := dynamics.last_progress()) is not None:
                progress.update(*latest)
            time.sleep(POLL_INTERVAL_S)
    except KeyboardInterrupt:
        _stop_all(processes)
        print(f"tether sim: interrupted; the bag {output} was closed", file=sys.stderr)
        return EXIT_INTERRUPTED
    if dynamics.returncode != 0:
        return _failed(dynamics, processes, output, log_dir)
    statuses = _stop_all(processes)
    simulated = dynamics.last_progress()
    progress.finish(*(simulated or (scenario.duration, 0)))
    failed = [name for name, status in statuses.items() if status not in (0, None)]
    if failed:
        return _failed(next(p for p in processes if p.name == failed[0]), processes, output, log_dir)
    wall = time.monotonic() - started
    print(f"{output}: completed {scenario.name} through all nodes in {wall:,.1f} s (logs in {log_dir})")
    return EXIT_OK


def _failed(culprit: NodeProcess, processes: Sequence[NodeProcess], output: Path, log_dir: Path) -> int:
    status = culprit.returncode
    _stop_all(processes)
    print(
        f"tether sim: {culprit.name} exited with status {status} before the run completed; "
        f"its last log lines:\n{culprit.tail()}\n"
        f"tether sim: the other processes were stopped; the bag {output} is closed (logs in {log_dir})",
        file=sys.stderr,
    )
    return EXIT_RUN_FAILED
