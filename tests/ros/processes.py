"""Starting Python helper processes for the ROS tests, from the repository root."""

from __future__ import annotations

import subprocess
import sys

from tests.ros.message_samples import REPOSITORY_ROOT


def start_python(arguments: list[str], env: dict[str, str]) -> subprocess.Popen[str]:
    """``python ARGUMENTS`` in the repository root, with text pipes for stdout and stderr."""
    return subprocess.Popen(
        [sys.executable, *arguments],
        cwd=REPOSITORY_ROOT,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
