"""The outbox publishes at each boundary what the run's core settings say, never reading the scenario."""

from __future__ import annotations

import ast
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

from tether_ros import topics
from tether_ros.core.records.controls import Controls
from tether_ros.core.run.build import build_run
from tether_ros.core.run.loop import Run, RunStatus
from tether_ros.core.scenario.schema import load_scenario
from tether_ros.runner import outbox

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "scenarios"
SCHEMA_MODULE = "tether_ros.core.scenario.schema"


def topics_by_step(run: Run) -> list[list[str]]:
    """The topics of every boundary of ``run`` (the initial one first), in their order."""
    boundaries = [[topic.name for topic, _ in outbox.boundary_messages(run)]]
    while run.status is RunStatus.RUNNING:
        report = run.advance(Controls())
        boundaries.append([topic.name for topic, _ in outbox.boundary_messages(run, report)])
    return boundaries


def test_the_clock_goes_out_every_clock_every_steps_of_the_run_settings_and_at_the_last_boundary() -> None:
    scenario = load_scenario(SCENARIOS / "s1_hanging.yaml").model_copy(update={"duration": 35.0})
    setup = build_run(scenario)
    assert setup.settings.clock_every == scenario.publish.clock_every == 1
    # Only the settings change: the scenario, which the outbox must not read, still says every step.
    boundaries = topics_by_step(Run(replace(setup, settings=replace(setup.settings, clock_every=3))))
    assert len(boundaries) == setup.step_count + 1 == 8
    with_clock = [step for step, names in enumerate(boundaries) if topics.CLOCK.name in names]
    assert with_clock == [0, 3, 6, 7]
    assert all(names.count(topics.STATE.name) == 1 for names in boundaries)


def test_the_orbits_and_markers_follow_their_cadences_in_the_run_settings() -> None:
    scenario = load_scenario(SCENARIOS / "s1_hanging.yaml").model_copy(update={"duration": 25.0})
    setup = build_run(scenario)
    settings = replace(setup.settings, orbit_every=2, markers_every=4)
    boundaries = topics_by_step(Run(replace(setup, settings=settings)))
    assert [names.count(topics.ORBIT.name) for names in boundaries] == [2, 0, 2, 0, 2, 0]
    assert [step for step, names in enumerate(boundaries) if topics.MARKERS.name in names] == [0, 4]


def imported_modules(path: Path) -> set[str]:
    """Every module ``path`` imports, by its full name (``from a import b`` counts ``a`` and ``a.b``)."""
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module is not None:
            found.add(node.module)
            found.update(f"{node.module}.{alias.name}" for alias in node.names)
    return found


def test_the_run_loop_the_schedule_and_the_outbox_do_not_import_the_scenario_schema() -> None:
    for module in ("tether_ros/core/run/loop.py", "tether_ros/core/run/schedule.py", "tether_ros/runner/outbox.py"):
        assert SCHEMA_MODULE not in imported_modules(ROOT / module), module


def test_importing_the_run_loop_loads_neither_the_schema_nor_pydantic() -> None:
    code = (
        "import sys, tether_ros.core.run.loop; "
        "print(sorted({'tether_ros.core.scenario.schema', 'pydantic'} & set(sys.modules)))"
    )
    loaded = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT)
    assert loaded.stdout.strip() == "[]"


def test_a_released_body_s_first_message_is_stamped_at_its_release_where_its_position_is() -> None:
    scenario = load_scenario(SCENARIOS / "demo.yaml")
    run = Run(build_run(scenario))
    report = None
    while run.status is RunStatus.RUNNING and not (report is not None and report.released):
        report = run.advance(Controls(motor_torque=0.0))
    assert report is not None
    assert report.released
    messages = [fields for topic, fields in outbox.boundary_messages(run, report) if topic is topics.RELEASED]
    first = {body.id: body for body in report.released}
    for fields in messages[: len(first)]:
        body = first[fields["id"]]
        stamp = fields["header"]["stamp"]
        stamp_ns = stamp["sec"] * 1_000_000_000 + stamp["nanosec"]
        assert stamp_ns != run.time_ns  # thrown at an alignment inside the step, not at its end
        assert abs(stamp_ns - body.release_time * 1e9) <= 1.0  # ns, the stamp's resolution
        at_release = body.state_at(body.release_time)
        assert fields["position"] == {"x": at_release.position[0], "y": at_release.position[1], "z": 0.0}
        assert fields["orbit"]["header"]["stamp"] == stamp
