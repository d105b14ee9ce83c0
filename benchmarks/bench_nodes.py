"""The lockstep loop through every node and the recorder, against a bare rclpy round trip, in one run.

Each control step of a lockstep run is one round trip between the dynamics node and the controller (state
out, command back), plus the integration, the derived outputs and the messages for the recorder. The ratio
of the loop's steps per wall second to the bare round trips per second of a publisher/subscriber pair on
the same machine shows what the simulator adds to DDS. Prints numbers, asserts nothing; best of REPEATS.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from tether_ros.core.scenario import load_scenario, scenario_to_yaml
from tether_ros.runner.processes import node_processes

ROOT = Path(__file__).resolve().parents[1]
ROUND_TRIPS = 2000
LOOP_STEPS = 10000
REPEATS = 2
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
    with tempfile.TemporaryDirectory(prefix="bench_nodes_") as directory:
        bare = max(bare_round_trips_per_s() for _ in range(REPEATS))
        loop = max(loop_steps_per_s(Path(directory)) for _ in range(REPEATS))
    print(f"bare rclpy round trips (TetherCommand, reliable, 2 processes): {bare:8.1f} /s (best of {REPEATS})")
    print(f"lockstep loop, 3 nodes + recorder (S1, 0.1 s steps):           {loop:8.1f} steps/s (best of {REPEATS})")
    print(f"full loop / bare round trip: {loop / bare:.2f} (goal >= 0.6)")


if __name__ == "__main__":
    main()
