"""Tests that need the built workspace skip cleanly without it, unless TETHER_REQUIRE_ROS=1.

A test marked `ros` (every test under tests/ros, see tests/ros/conftest.py, and a few that call the
installed tool or the generated message classes) needs tether_msgs, which `make build` generates and
`source scripts/env.bash` puts on the path. Without it those tests are skipped and tests/ros is not
collected at all (its modules import tether_msgs), so that `pytest` on a fresh clone runs what it can.
`make test` sets TETHER_REQUIRE_ROS=1: there a missing workspace is an error, never a silent skip.

On several processes (`make test`: pytest-xdist, `--dist loadscope`) every test module runs whole on
one process, so that its module-scoped fixtures are built once, and tests/ros counts as one module:
the ROS tests run one after another, as they would alone. Their runs are paced by the wall clock and
their nodes are processes of their own, and two such tests at once on a 2-core machine starve each
other (a paced run then misses its schedule). `--dist loadgroup` with `xdist_group` marks would say
the same, but pytest-xdist 3.8 does not group under pytest 9.2 (pytest-xdist issue 1386).
"""

from __future__ import annotations

import importlib.util
import os
from pathlib import Path
from typing import Any

import pytest

ROS_TESTS_DIR = Path(__file__).resolve().parent / "ros"
WORKSPACE_IMPORTABLE = importlib.util.find_spec("tether_msgs") is not None
REQUIRE_ROS = os.environ.get("TETHER_REQUIRE_ROS") == "1"
NO_WORKSPACE = (
    "needs the built workspace, but tether_msgs is not importable: "
    "run `make build` and `source scripts/env.bash` (make test does both)"
)

if not WORKSPACE_IMPORTABLE and REQUIRE_ROS:
    raise pytest.UsageError(f"TETHER_REQUIRE_ROS=1: the suite {NO_WORKSPACE}")

# Paths relative to this directory that pytest does not collect.
collect_ignore = [] if WORKSPACE_IMPORTABLE else ["ros"]


def pytest_report_header() -> str | None:
    if WORKSPACE_IMPORTABLE:
        return None
    return f"tests/ros not collected and tests marked ros skipped: the suite {NO_WORKSPACE}"


@pytest.hookimpl(optionalhook=True)  # a pytest-xdist hook
def pytest_xdist_make_scheduler(config: pytest.Config, log: Any) -> Any:
    """`--dist loadscope`, with the whole of tests/ros as one scope."""
    if config.getoption("dist") != "loadscope":
        return None
    from xdist.scheduler import LoadScopeScheduling  # type: ignore[import-untyped]

    ros_prefix = ROS_TESTS_DIR.relative_to(config.rootpath).as_posix() + "/"

    class RosTestsTogether(LoadScopeScheduling):  # type: ignore[misc]
        def _split_scope(self, nodeid: str) -> str:
            return ros_prefix if nodeid.startswith(ros_prefix) else str(super()._split_scope(nodeid))

    return RosTestsTogether(config, log)


@pytest.hookimpl(trylast=True)  # after tests/ros/conftest.py has marked its tests
def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    if WORKSPACE_IMPORTABLE:
        return
    skip = pytest.mark.skip(reason=NO_WORKSPACE)
    for item in items:
        if item.get_closest_marker("ros") is not None:
            item.add_marker(skip)
