"""Fixtures for tests that need the built workspace and talk over DDS.

Every test here is marked `ros`. Each test that starts ROS 2 processes takes `ros_environment`
(or `ros_domain_id`): a ROS_DOMAIN_ID of its own, reserved with a lock file so that concurrent
pytest runs on the same machine never share a domain, and discovery limited to localhost.
"""

from __future__ import annotations

import fcntl
import importlib.util
import os
import random
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from tempfile import gettempdir

import pytest

ROS_TESTS_DIR = Path(__file__).resolve().parent
# Domain 0 is everyone's default; 1..101 are valid for every RMW on Linux without port clashes.
TEST_DOMAIN_IDS = range(1, 102)
DOMAIN_LOCK_DIR = Path(gettempdir()) / "tether_ros_domain_ids"

if importlib.util.find_spec("tether_msgs") is None and os.environ.get("TETHER_REQUIRE_ROS") == "1":
    raise pytest.UsageError(
        "tests/ros need the built workspace, but tether_msgs is not importable: "
        "run `make build` and `source scripts/env.bash` (make test does both)"
    )


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    for item in items:
        if ROS_TESTS_DIR in item.path.parents:
            item.add_marker(pytest.mark.ros)


@contextmanager
def reserved_domain_id() -> Iterator[int]:
    """Hold an exclusive lock on one free ROS domain id for the duration of the block."""
    DOMAIN_LOCK_DIR.mkdir(parents=True, exist_ok=True)
    candidates = list(TEST_DOMAIN_IDS)
    random.shuffle(candidates)
    for domain_id in candidates:
        lock_file = (DOMAIN_LOCK_DIR / f"{domain_id}.lock").open("w")
        try:
            fcntl.flock(lock_file, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            lock_file.close()
            continue
        try:
            yield domain_id
        finally:
            fcntl.flock(lock_file, fcntl.LOCK_UN)
            lock_file.close()
        return
    raise RuntimeError(f"all ROS domain ids {TEST_DOMAIN_IDS.start}..{TEST_DOMAIN_IDS.stop - 1} are in use")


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
