"""`tether sim SCENARIO.yaml --output BAGDIR`: run a scenario through the nodes (or headless) into a bag.

The scenario is validated before anything starts; an invalid one is refused with a message naming the
key and exit status 2. Exit status 0 means the run reached the scenario's end and the bag is closed;
1 means it did not (a node died, or the facility reached an end stop), and the bag still reads.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from tether_ros.bags.errors import BagError
from tether_ros.cli.errors import UsageError
from tether_ros.core.errors import ModelParameterError, StateValueError
from tether_ros.runner.progress import Progress

# The scenario schema (pydantic) and the runner (SciPy, NumPy) are imported where they are used,
# so that every other `tether` call, `--help` included, starts without them.
if TYPE_CHECKING:
    from tether_ros.core.scenario import Scenario
    from tether_ros.runner.headless import RunSummary

EXIT_OK = 0
EXIT_RUN_FAILED = 1


def _load(path: Path) -> Scenario:
    from tether_ros.core.scenario import ScenarioError, load_scenario

    try:
        return load_scenario(path)
    except ScenarioError as error:
        raise UsageError(f"invalid scenario:\n{error}") from None


def _report(summary: RunSummary) -> int:
    from tether_ros.core.run import RunStatus

    print(
        f"{summary.bag_dir}: {summary.status.value} after {summary.steps} steps, "
        f"{summary.simulated_s:,.1f} s simulated in {summary.wall_s:,.2f} s "
        f"(real-time factor {summary.real_time_factor:,.0f}x), {summary.events} events, "
        f"{summary.message_count} messages"
    )
    if summary.status is not RunStatus.COMPLETED:
        print(f"tether sim: the run stopped early: {summary.status.value}", file=sys.stderr)
        return EXIT_RUN_FAILED
    return EXIT_OK


def sim(args: argparse.Namespace) -> int:
    """Validate the scenario, then run it."""
    scenario = _load(args.scenario)
    if args.output.exists():
        raise UsageError(f"{args.output}: a bag or file is already there; refusing to overwrite it")
    progress = Progress(scenario.duration, enabled=None if not args.quiet else False)
    try:
        if args.headless:
            from tether_ros.runner.headless import run_headless

            return _report(run_headless(scenario, args.output, progress))
        from tether_ros.runner.processes import ExecutableNotFoundError, run_processes

        try:
            return run_processes(args.scenario, scenario, args.output, progress)
        except ExecutableNotFoundError as error:
            raise UsageError(f"{error} (or run with --headless, which needs no ROS)") from None
    except (ModelParameterError, StateValueError) as error:
        raise UsageError(f"invalid scenario {args.scenario}: {error}") from None
    except BagError as error:
        raise UsageError(str(error)) from None


def add_parser(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    parser = subparsers.add_parser(
        "sim",
        help="run a scenario through the nodes (or --headless) into a bag",
        description=(
            "Run SCENARIO through the dynamics, controller and capture-event nodes with the recorder, "
            "as separate processes, into the bag BAGDIR. --headless runs it in this process on the "
            "core alone (no DDS) and writes a bag with the same topics and types."
        ),
    )
    parser.add_argument("scenario", type=Path, metavar="SCENARIO.yaml", help="scenario file")
    parser.add_argument("--output", "-o", type=Path, required=True, metavar="BAGDIR", help="bag directory to create")
    parser.add_argument("--headless", action="store_true", help="one process, core only, no DDS")
    parser.add_argument("--quiet", "-q", action="store_true", help="no progress line")
    parser.set_defaults(verb=sim)
