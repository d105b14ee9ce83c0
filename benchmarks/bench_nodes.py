"""The lockstep loop through every node and the recorder, against what one round trip plus the physics allow.

Each control step of a lockstep run is one round trip between the dynamics node and the controller (state
out, command back) plus the work of the step: the integration, the derived outputs, the control law and the
packing of the step's messages. The loop can go no faster than one bare round trip (a publisher/subscriber
pair on the same machine) followed by that work done in one process, so the reference rate is
``1 / (1 / bare round trips per s + work s per step)``, both measured in this run, and the ratio of the loop
to it shows what the node design adds (the recorder, the extra messages, the clock). Prints numbers,
asserts nothing. The loop's rate is the dynamics node's own count (first step to last); start-up and the
end-of-run acknowledgement wait are not in it.

Two costs are measured apart, each against the default loop in the same repeat: ``/diagnostics`` (off, that
is once a run, against every ``diagnostics.every`` = 10 steps, the default) and ``/clock`` every 10 steps
(``publish.clock_every``) against every step (the default).
"""

from __future__ import annotations

import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from tether_ros import cdr, convert, topics
from tether_ros.core.build import build_run
from tether_ros.core.control import Controller
from tether_ros.core.run import Run
from tether_ros.core.scenario import Scenario, load_scenario, scenario_to_yaml
from tether_ros.core.state import Controls
from tether_ros.runner import outbox
from tether_ros.runner.domains import reserved_domain_id
from tether_ros.runner.processes import node_processes, write_parameters_file

ROOT = Path(__file__).resolve().parents[1]
ROUND_TRIPS = 10000
LOOP_STEPS = 10000
REPEATS = 3
STEPS_LINE = re.compile(r"(\d+) steps in ([0-9.]+) s wall")
DIAGNOSTICS_OFF = 10 * LOOP_STEPS
"""``diagnostics.every`` past the run's end: only the initial state's array is published."""
DIAGNOSTIC_NODES = ("dynamics_node", "controller_node")


def environment(domain_id: int) -> dict[str, str]:
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id), PYTHONUNBUFFERED="1")
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    return env


def bare_round_trips_per_s(domain_id: int) -> float:
    peer = str(ROOT / "benchmarks" / "pingpong_peer.py")
    pong = subprocess.Popen([sys.executable, peer, "pong"], env=environment(domain_id))
    try:
        output = subprocess.run(
            [sys.executable, peer, "ping", str(ROUND_TRIPS)], env=environment(domain_id), capture_output=True,
            text=True, timeout=120, check=True,
        ).stdout  # fmt: skip
    finally:
        pong.kill()
        pong.wait()
    _, count, seconds = output.split()[-3:]
    return int(count) / float(seconds)


def loop_scenario(clock_every: int = 1) -> Scenario:
    scenario = load_scenario(ROOT / "scenarios" / "s1_hanging.yaml")
    publish = scenario.publish.model_copy(update={"clock_every": clock_every})
    return scenario.model_copy(
        update={"name": "bench_lockstep", "duration": LOOP_STEPS * 0.1, "control_step": 0.1, "publish": publish}
    )


def work_s_per_step() -> float:
    """Wall seconds per step of everything but DDS, in one process: control law, step, messages packed."""
    scenario = loop_scenario()
    setup = build_run(scenario)
    run, controller = Run(setup, schedule_scenario_events=False), Controller(setup.controller)
    encoders = {topic.name: cdr.encoder(topic.type_name) for topic in topics.ALL_TOPICS}
    command_codec = cdr.codec(topics.COMMAND.type_name)
    started = time.perf_counter()
    while run.step < run.step_count:
        command = controller.command(run.control_inputs(), scenario.control_step)
        command_codec.encode(convert.command_fields(command, run.step + 1, run.time_ns))
        report = run.advance(Controls(command.motor_torque, command.axial_force))
        for topic, fields in outbox.boundary_messages(run, report):
            encoders[topic.name](fields)
    return (time.perf_counter() - started) / run.step


def loop_steps_per_s(work_dir: Path, domain_id: int, clock_every: int = 1, diagnostics_every: int = 10) -> float:
    """Steps per wall second of the dynamics node's loop (start-up excluded), recorder running."""
    scenario = loop_scenario(clock_every)
    scenario_path = work_dir / f"bench_lockstep_{clock_every}.yaml"
    scenario_path.write_text(scenario_to_yaml(scenario), encoding="utf-8")
    bag = work_dir / f"bag_{time.monotonic_ns()}"
    processes = node_processes(scenario_path, scenario, bag, work_dir)
    for process in processes:
        if process.name in DIAGNOSTIC_NODES:  # a second parameter file: its values override the first's
            extra = work_dir / f"{process.name}.diagnostics.yaml"
            write_parameters_file(extra, process.name, {"diagnostics": {"every": diagnostics_every}})  # type: ignore[dict-item]
            process.command.extend(["--params-file", str(extra)])
    for process in processes:
        process.start(environment(domain_id))
    dynamics = processes[-1]
    assert dynamics.process is not None
    dynamics.process.wait(timeout=300)
    for process in reversed(processes[:-1]):
        process.stop()
    match = STEPS_LINE.search(dynamics.log_path.read_text(encoding="utf-8"))
    if match is None:
        raise RuntimeError(f"no step rate in the dynamics log:\n{dynamics.tail()}")
    return int(match[1]) / float(match[2])


def main() -> None:
    # The three are measured in turn, REPEATS times, so that each ratio compares runs seconds apart: this
    # machine's speed drifts by 2x over minutes, which would swamp a ratio of one run of each.
    rows: list[tuple[float, float, float]] = []
    costs: dict[str, list[float]] = {"diagnostics off": [], "/clock every 10 steps": []}
    with reserved_domain_id() as domain_id, tempfile.TemporaryDirectory(prefix="bench_nodes_") as directory:
        for repeat in range(REPEATS):
            bare = bare_round_trips_per_s(domain_id)
            work = work_s_per_step()
            loop = loop_steps_per_s(Path(directory), domain_id)
            allowed = 1.0 / (1.0 / bare + work)
            rows.append((bare, work, loop))
            print(f"run {repeat + 1}: bare rclpy round trips {bare:7.1f} /s, work {work * 1e6:6.1f} us/step, "
                  f"allowed {allowed:7.1f} steps/s, lockstep loop {loop:7.1f} steps/s, ratio {loop / allowed:.2f} "
                  f"(of a bare round trip: {loop / bare:.2f})", flush=True)  # fmt: skip
            variants = {
                "diagnostics off": loop_steps_per_s(Path(directory), domain_id, diagnostics_every=DIAGNOSTICS_OFF),
                "/clock every 10 steps": loop_steps_per_s(Path(directory), domain_id, clock_every=10),
            }
            for name, rate in variants.items():
                costs[name].append(rate / loop)
                print(f"       {name}: {rate:7.1f} steps/s, {rate / loop:.2f} of the default loop", flush=True)
    ratios = sorted(loop / (1.0 / (1.0 / bare + work)) for bare, work, loop in rows)
    print(f"bare rclpy round trips (TetherCommand, reliable, 2 processes): median "
          f"{statistics.median(bare for bare, _, _ in rows):8.1f} /s")  # fmt: skip
    print(f"work of a step in one process: median {statistics.median(work for _, work, _ in rows) * 1e6:6.1f} us")
    print(f"lockstep loop, 3 nodes + recorder (S1, {LOOP_STEPS} steps of 0.1 s): median "
          f"{statistics.median(loop for _, _, loop in rows):8.1f} steps/s")  # fmt: skip
    print(f"full loop / (one round trip + the work): median {statistics.median(ratios):.2f} of {REPEATS} "
          f"(range {ratios[0]:.2f}-{ratios[-1]:.2f}; the work leaves out rclpy's cost of publishing the step's "
          f"messages, 90-140 us each)")  # fmt: skip
    for name, shares in costs.items():
        print(f"{name} (against /diagnostics every 10 steps and /clock every step): median "
              f"{statistics.median(shares):.2f} of the default loop's rate")  # fmt: skip


if __name__ == "__main__":
    main()
