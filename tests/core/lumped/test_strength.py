"""Breaking at strength (issue 27, ``tether.break_at_strength``): a capture shock that takes the line past its
strength breaks it where and when its stress reaches the strength, as a cut, and the reports say so.

The weak line: ``f6_capture_shock``'s Sun tether in Zylon HM, tapered at the fibre's 5.8 GPa for the design load
with a 1.23 safety factor, catching P1 at end 1 alone (S8's capture shock peaks near twice the design's tension):
with ``break_at_strength: true`` it takes the taper's strength.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from tether_ros.analysis.summary import summarise
from tether_ros.core.lumped.plant import LumpedPlant
from tether_ros.core.lumped.spec import LumpedTether
from tether_ros.core.lumped.strength import stresses
from tether_ros.core.physics.event_specs import EventKind
from tether_ros.core.records.controls import Controls
from tether_ros.core.run.breaking import STRENGTH_BREAK_ID
from tether_ros.core.run.build import build_run
from tether_ros.core.run.integrator import StepStatus, advance
from tether_ros.core.run.loop import Run, RunStatus
from tether_ros.core.scenario.schema import ScenarioError, load_scenario_text
from tether_ros.nodes import health
from tether_ros.runner.headless import run_headless

F6 = Path(__file__).resolve().parents[3] / "scenarios" / "f6_capture_shock.yaml"
STRENGTH_PA = 5.8e9
"""The taper's (f6_capture_shock.yaml)."""
LOCATED = 1e-9
"""Of the strength: the largest stress at the located break (the trigger's root to rounding; measured 2.2e-15)."""


def weak_line(**tether: Any) -> str:
    document = yaml.safe_load(F6.read_text(encoding="utf-8"))
    document["tether"].update({"break_at_strength": True, **tether})
    document["events"] = [event for event in document["events"] if event["id"] == "catch_p1"]
    return yaml.safe_dump(document)


def weak_run() -> Run:
    return Run(build_run(load_scenario_text(weak_line(), "weak.yaml"), "weak.yaml"))


def test_a_capture_shock_past_the_strength_breaks_the_line_where_its_stress_reaches_it() -> None:
    run = weak_run()
    plant = run.plant
    assert isinstance(plant, LumpedPlant)
    assert plant.strength_watch() is not None
    catch = run.advance(Controls())  # the capture at t = 0, the line not yet broken
    assert [event.kind for event in catch.events] == [EventKind.CAPTURE]
    caught = run.plant
    assert isinstance(caught, LumpedPlant)
    watch = caught.strength_watch()
    assert watch is not None
    located = advance(caught, run.state, Controls(), 5.0, settings=run.setup.integrator, triggers=[watch])
    assert located.status is StepStatus.TRIGGERED
    stress = stresses(caught.chain, caught.point_sums(located.state).tensions)
    assert abs(float(np.max(stress)) / STRENGTH_PA - 1.0) <= LOCATED
    assert int(np.argmax(stress)) + caught.chain.attached_segments.start == caught.chain.facility_index  # the root
    while run.status is RunStatus.RUNNING:
        report = run.advance(Controls())
        if report.events:
            break
    (event,) = report.events
    assert (event.kind, event.end, event.id) == (EventKind.SEVER, 1, STRENGTH_BREAK_ID)
    assert event.time == pytest.approx(located.state.time, abs=1e-9)
    (body,) = report.released
    assert body.id == f"{STRENGTH_BREAK_ID}.end1"
    assert body.length == pytest.approx(9500.0, rel=1e-12)  # all of end 1's sub-span but the root half-segment
    later = run.plant
    assert isinstance(later, LumpedPlant)
    assert later.chain.broken == (later.chain.facility_index,)
    (status,) = health.cut_statuses("dynamics_node", [event])
    assert status["message"].startswith(f"the tether broke at its strength at t = {event.time:.6f} s: ")
    while run.status is RunStatus.RUNNING:
        run.advance(Controls())
    assert run.status is RunStatus.COMPLETED  # end 2 carries its design load, below the strength
    assert run.breaks == 1


def test_the_summary_says_when_where_along_the_tether_at_what_stress_and_what_flew_off(tmp_path: Path) -> None:
    run_headless(load_scenario_text(weak_line(), "weak.yaml"), tmp_path / "run")
    text = summarise(tmp_path / "run")
    assert "sever    strength_break   end 1" in text
    assert (
        "the line broke at its strength: end 1's segment 1 of 10 from the root (u = 0.0 to 1,000.0 m from the "
        "facility), its stress reaching 5.8 GPa (tether.break_at_strength)"
    ) in text
    assert "cut off: strength_break.end1 (" in text


def test_a_line_without_a_strength_cannot_break_at_it_and_a_strength_needs_break_at_strength() -> None:
    document = yaml.safe_load(weak_line())
    taper = document["tether"].pop("taper")
    document["tether"]["cross_section_area"] = 1.0e-5
    with pytest.raises(ScenarioError, match=r"tether\.strength: .*break_at_strength needs the line's strength"):
        load_scenario_text(yaml.safe_dump(document), "weak.yaml")
    document["tether"].update({"break_at_strength": False, "strength": taper["strength"]})
    with pytest.raises(ScenarioError, match=r"tether\.strength: is read only with break_at_strength: true"):
        load_scenario_text(yaml.safe_dump(document), "weak.yaml")
    document["tether"]["break_at_strength"] = True
    tether = load_scenario_text(yaml.safe_dump(document), "weak.yaml").tether
    assert isinstance(tether, LumpedTether)
    assert tether.settings().breaking_stress == STRENGTH_PA
