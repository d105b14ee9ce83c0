"""Fixtures for tests that need the built workspace and talk over DDS.

Every test here is marked `ros`. Each test that starts ROS 2 processes takes `ros_environment`
(or `ros_domain_id`): a ROS_DOMAIN_ID of its own, reserved with a lock file from the pool `tether sim`
also reserves from (tether_ros.runner.domains), so that concurrent pytest runs and runs on the same
machine never share a domain, and discovery limited to localhost.
"""

from __future__ import annotations

import importlib.util
import os
from collections.abc import Iterator
from pathlib import Path

import pytest

from tether_ros.runner.domains import reserved_domain_id

ROS_TESTS_DIR = Path(__file__).resolve().parent

if importlib.util.find_spec("tether_msgs") is None and os.environ.get("TETHER_REQUIRE_ROS") == "1":
    raise pytest.UsageError(
        "tests/ros need the built workspace, but tether_msgs is not importable: "
        "run `make build` and `source scripts/env.bash` (make test does both)"
    )


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    for item in items:
        if ROS_TESTS_DIR in item.path.parents:
            item.add_marker(pytest.mark.ros)


@pytest.fixture
def ros_domain_id(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> Iterator[int]:
    """A ROS domain id reserved for this test, also set in os.environ for in-process rclpy."""
    with reserved_domain_id() as domain_id:
        monkeypatch.setenv("ROS_DOMAIN_ID", str(domain_id))
        monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        monkeypatch.delenv("ROS_STATIC_PEERS", raising=False)
        monkeypatch.setenv("ROS_LOG_DIR", str(tmp_path / "ros_log"))
        yield domain_id


@pytest.fixture
def ros_environment(ros_domain_id: int) -> dict[str, str]:
    """Environment for ROS 2 subprocesses of this test (its own domain, localhost discovery)."""
    del ros_domain_id  # requested for its effect on os.environ
    return dict(os.environ)
