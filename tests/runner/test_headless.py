"""The headless runner: a whole scenario in one process, into a bag of every topic."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from tether_ros import topics
from tether_ros.bags.analysis import read_topic
from tether_ros.bags.errors import BagExistsError
from tether_ros.bags.reader import BagReader
from tether_ros.core.run import RunStatus
from tether_ros.core.scenario import Scenario, load_scenario
from tether_ros.runner.headless import run_headless

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
S6_CASES = sorted(SCENARIOS.glob("s6_loss_*.yaml"))
RESET_TOLERANCE_M = 1.0
"""The facility counts as back on the centre of mass within this distance (the scenarios' tolerance)."""


def shortened(name: str, duration_s: float) -> Scenario:
    return load_scenario(SCENARIOS / f"{name}.yaml").model_copy(update={"duration": duration_s})


def test_a_headless_run_records_every_topic_with_one_state_per_step(tmp_path: Path) -> None:
    scenario = shortened("s10_hanging_release", 100.0)
    summary = run_headless(scenario, tmp_path / "bag")
    assert summary.status is RunStatus.COMPLETED
    assert summary.steps == 20
    assert summary.events == 1
    reader = BagReader(tmp_path / "bag")
    counts = {name: topic.message_count for name, topic in reader.topics.items()}
    assert set(counts) == {topic.name for topic in topics.ALL_TOPICS}
    assert counts[topics.STATE.name] == 21
    assert counts[topics.COMMAND.name] == 20
    assert counts[topics.EVENTS.name] == 1
    assert counts[topics.EVENT_REQUESTS.name] == 1
    assert reader.scenario_name == "s10_hanging_release"
    state = read_topic(tmp_path / "bag", topics.STATE.name)
    assert np.array_equal(state.column("step"), np.arange(21))
    assert state.column("end1_mass")[-1] == pytest.approx(0.0, abs=1e-12)


def test_a_headless_run_refuses_to_overwrite_a_bag(tmp_path: Path) -> None:
    (tmp_path / "bag").mkdir()
    with pytest.raises(BagExistsError):
        run_headless(shortened("s1_hanging", 10.0), tmp_path / "bag")


@pytest.mark.parametrize("path", S6_CASES, ids=lambda path: path.stem)
def test_the_axial_reset_returns_the_facility_to_the_centre_of_mass_within_the_limits(
    path: Path, tmp_path: Path
) -> None:
    """validation.md S6: closed-loop axial drive, |F_z| <= 6250 N, no end-stop contact, held afterwards."""
    scenario = load_scenario(path).model_copy(update={"duration": 900.0})
    summary = run_headless(scenario, tmp_path / "bag")
    assert summary.status is RunStatus.COMPLETED  # an end-stop contact would end the run early
    state = read_topic(tmp_path / "bag", topics.STATE.name)
    offset, force, torque = state.column("com_offset"), state.column("axial_force"), state.column("motor_torque")
    limits = scenario.actuators
    assert limits.z_max is not None
    assert np.max(np.abs(force)) <= limits.force_max
    assert np.max(np.abs(torque)) <= limits.tau_max
    assert np.max(np.abs(state.column("z"))) < limits.z_max
    assert abs(offset[1]) > 100.0  # the loss moved the centre of mass away from the facility
    outside = np.flatnonzero(np.abs(offset) > RESET_TOLERANCE_M)
    reset_time_s = state.time_s[outside[-1] + 1]
    assert reset_time_s < 600.0
    assert np.max(np.abs(offset[state.time_s >= reset_time_s])) <= RESET_TOLERANCE_M
