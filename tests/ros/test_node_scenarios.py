"""A node started by hand with a scenario the model refuses says why and exits 2, with no traceback."""

from __future__ import annotations

import subprocess
from pathlib import Path
from typing import Any

import pytest

from tether_ros.runner.processes import executable

from tests.ros.sim_runs import scenario_variant

START_TIMEOUT_S = 60.0


def featherweight_facility(document: dict[str, Any]) -> None:
    document["facility"]["mass"] = 0.001  # valid on its own, refused with the rest of the model


@pytest.mark.parametrize("node", ["dynamics_node", "controller_node"])
def test_a_node_given_a_scenario_the_model_refuses_names_the_key_and_exits_2(
    tmp_path: Path, ros_environment: dict[str, str], node: str
) -> None:
    scenario = scenario_variant(tmp_path, "s6_loss_circular_50", "light.yaml", featherweight_facility)
    result = subprocess.run(
        [str(executable(node)), "--ros-args", "-p", f"scenario:={scenario}"],
        env=ros_environment, capture_output=True, text=True, timeout=START_TIMEOUT_S, check=False,
    )  # fmt: skip
    assert result.returncode == 2, result.stderr
    assert f"{node}: error: parameter 'scenario': " in result.stderr
    assert "facility.mass: 0.001 kg is" in result.stderr
    assert "Traceback" not in result.stderr
