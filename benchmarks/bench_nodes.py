"""The lockstep loop through every node and the recorder, against a bare rclpy round trip, in one run.

Each control step of a lockstep run is one round trip between the dynamics node and the controller (state
out, command back), plus the integration, the derived outputs and the messages for the recorder. The ratio
of the loop's steps per wall second to the bare round trips per second of a publisher/subscriber pair on
the same machine shows what the simulator adds to DDS. Prints numbers, asserts nothing. The loop's rate
is the dynamics node's own count (first step to last); the end-of-run acknowledgement wait is not in it.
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

from tether_ros.core.scenario import load_scenario, scenario_to_yaml
from tether_ros.runner.processes import node_processes

ROOT = Path(__file__).resolve().parents[1]
ROUND_TRIPS = 10000
LOOP_STEPS = 10000
REPEATS = 3
DOMAIN_ID = os.environ.get("TETHER_BENCH_DOMAIN_ID", "97")
STEPS_LINE = re.compile(r"(\d+) steps in ([0-9.]+) s wall")


def environment() -> dict[str, str]:
    env = dict(os.environ, ROS_DOMAIN_ID=DOMAIN_ID, PYTHONUNBUFFERED="1")
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    return env


def bare_round_trips_per_s() -> float:
    peer = str(ROOT / "benchmarks" / "pingpong_peer.py")
    pong = subprocess.Popen([sys.executable, peer, "pong"], env=environment())
    try:
        output = subprocess.run(
            [sys.executable, peer, "ping", str(ROUND_TRIPS)], env=environment(), capture_output=True, text=True,
            timeout=120, check=True,
        ).stdout  # fmt: skip
    finally:
        pong.kill()
        pong.wait()
    _, count, seconds = output.split()[-3:]
    return int(count) / float(seconds)


def loop_steps_per_s(work_dir: Path) -> float:
    """Steps per wall second of the dynamics node's loop (start-up excluded), recorder running."""
    scenario = load_scenario(ROOT / "scenarios" / "s1_hanging.yaml").model_copy(
        update={"name": "bench_lockstep", "duration": LOOP_STEPS * 0.1, "control_step": 0.1}
    )
    scenario_path = work_dir / "bench_lockstep.yaml"
    scenario_path.write_text(scenario_to_yaml(scenario), encoding="utf-8")
    bag = work_dir / f"bag_{time.monotonic_ns()}"
    processes = node_processes(scenario_path, scenario, bag, work_dir)
    for process in processes:
        process.start(environment())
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
    # The two are measured in turn, REPEATS times, so that each ratio compares runs seconds apart: this
    # machine's speed drifts by 2x over minutes, which would swamp a ratio of one run of each.
    pairs: list[tuple[float, float]] = []
    with tempfile.TemporaryDirectory(prefix="bench_nodes_") as directory:
        for repeat in range(REPEATS):
            bare = bare_round_trips_per_s()
            loop = loop_steps_per_s(Path(directory))
            pairs.append((bare, loop))
            print(f"run {repeat + 1}: bare rclpy round trips {bare:7.1f} /s, lockstep loop {loop:7.1f} steps/s, "
                  f"ratio {loop / bare:.2f}", flush=True)  # fmt: skip
    ratios = sorted(loop / bare for bare, loop in pairs)
    bare_median = statistics.median(bare for bare, _ in pairs)
    loop_median = statistics.median(loop for _, loop in pairs)
    print(f"bare rclpy round trips (TetherCommand, reliable, 2 processes): median {bare_median:8.1f} /s")
    print(f"lockstep loop, 3 nodes + recorder (S1, {LOOP_STEPS} steps of 0.1 s): median {loop_median:8.1f} steps/s")
    print(f"full loop / bare round trip: median {statistics.median(ratios):.2f} of {REPEATS} pairs "
          f"(range {ratios[0]:.2f}-{ratios[-1]:.2f}; goal >= 0.6)")  # fmt: skip


if __name__ == "__main__":
    main()
