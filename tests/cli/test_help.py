"""The root script ./tether runs the command-line tool in the project's environment."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from tether_ros.cli.main import VERB_MODULES, build_parser

REPOSITORY_ROOT = Path(__file__).resolve().parents[2]
TETHER = REPOSITORY_ROOT / "tether"
TIMEOUT_S = 60.0

# ./tether needs the built workspace (it would otherwise build it first).
pytestmark = pytest.mark.ros


def _run_tether(*arguments: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [str(TETHER), *arguments], cwd=cwd, capture_output=True, text=True, timeout=TIMEOUT_S, check=False
    )


def _verb_names() -> list[str]:
    parser = build_parser()
    subparsers = next(action for action in parser._actions if action.dest == "verb_name")
    assert subparsers.choices is not None
    return sorted(subparsers.choices)


def test_every_verb_module_registers_one_verb() -> None:
    assert len(_verb_names()) == len(VERB_MODULES)


def test_tether_help_exits_zero_and_lists_every_verb(tmp_path: Path) -> None:
    completed = _run_tether("--help", cwd=tmp_path)
    assert completed.returncode == 0, completed.stderr
    listed = completed.stdout.split("verbs:", 1)[1]
    for verb in _verb_names():
        assert f"\n    {verb} " in listed, f"{verb} is not listed in:\n{completed.stdout}"


def test_tether_without_a_verb_is_a_usage_error(tmp_path: Path) -> None:
    completed = _run_tether(cwd=tmp_path)
    assert completed.returncode == 2
    assert "usage: tether" in completed.stderr


def test_tether_version_prints_the_manifest_version_and_the_ros_distribution(tmp_path: Path) -> None:
    manifest = (REPOSITORY_ROOT / "package.xml").read_text("utf-8")
    version = manifest.split("<version>", 1)[1].split("</version>", 1)[0].strip()
    completed = _run_tether("version", cwd=tmp_path)
    assert completed.returncode == 0, completed.stderr
    assert completed.stdout == f"tether_ros {version} (ROS 2 jazzy)\n"
