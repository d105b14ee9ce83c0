"""What a cut of the tether leaves in the reports: the summary's line for the body cut off, and /diagnostics' ERROR."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import pytest
import yaml

from tether_ros.analysis.summary import cut_off_line, summarise
from tether_ros.bags import topics
from tether_ros.bags.tables import read_topic
from tether_ros.core.constants import MU_EARTH_M3PS2
from tether_ros.core.physics.event_specs import EventKind, Release, Sever
from tether_ros.core.physics.orbits import EARTH_RADIUS_M
from tether_ros.core.rigid.events import apply_releases, apply_severs
from tether_ros.core.scenario.schema import load_scenario
from tether_ros.core.scenario.sections import Event
from tether_ros.nodes import health
from tether_ros.runner.headless import run_headless

from tests.bags.helpers import REPO_ROOT
from tests.core.cases import cartmell_config, s4_state

CIRCULAR_START = {"r": EARTH_RADIUS_M + 295_000.0, "theta_dot": 0.0011581465974186149, "z": -9841.5}
"""v6_tss1r_cut's tether hanging with the Shuttle at 295 km circular (the rate: hanging_orbit_rate)."""


@pytest.fixture(scope="module")
def tss1r_bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("v6_tss1r_cut") / "run"
    run_headless(load_scenario(REPO_ROOT / "scenarios" / "v6_tss1r_cut.yaml"), path)
    return path


def test_the_summary_says_what_was_cut_when_where_and_the_debris_perigee_against_the_surface(tss1r_bag: Path) -> None:
    text = summarise(tss1r_bag)
    assert "sever    break" in text
    assert "mass   -679.50 kg" in text
    assert (
        "cut off at t = 0.000 s: the 19,695.0 m beyond u = 0 of end 1's sub-span with its 518.0 kg end body, "
        "turning at 0.0011568 rad/s" in text
    )
    assert "its perigee 316.2 km above the surface" in text


def test_the_summary_s_cuts_say_what_broke_when_what_flew_off_and_how_the_rest_flies_on(tss1r_bag: Path) -> None:
    text = summarise(tss1r_bag)
    assert (
        "  cuts of the tether:\n"
        "    t = 0.000 s  break: cut end 1's sub-span at u = 0; cut off: break (679.5 kg from end 1, its perigee "
        "316.2 km above the surface)\n"
        "      the rest flies on: its centre of mass's perigee 290.3 km above the surface, apogee 298.9 km above the "
        "surface\n"
        "    debris: 1 piece; 1 with the perigee above the surface, 0 below it (they return to Earth)\n"
    ) in text


def _cut_variant(tmp_path: Path, name: str, **changes: Any) -> Path:
    """A bag of v6_tss1r_cut changed by ``changes``: top-level keys, but ``tether`` and ``coordinates`` update
    the tether and :data:`CIRCULAR_START`, the initial state's."""
    document = yaml.safe_load((REPO_ROOT / "scenarios" / "v6_tss1r_cut.yaml").read_text(encoding="utf-8"))
    document["initial_state"] = {"coordinates": {**CIRCULAR_START, **changes.pop("coordinates", {})}}
    document["tether"].update(changes.pop("tether", {}))
    document.update(name=name, **changes)
    scenario_path = tmp_path / f"{name}.yaml"
    scenario_path.write_text(yaml.safe_dump(document, sort_keys=False), encoding="utf-8")
    bag = tmp_path / name
    run_headless(load_scenario(scenario_path), bag)
    return bag


def test_a_second_cut_of_an_end_is_said_to_cut_off_a_bare_piece_of_line(tmp_path: Path) -> None:
    """The first cut took end 1's body: what the second cuts off is line alone (before, 'with its end body' too)."""
    severs = [
        {"id": name, "kind": "sever", "end": 1, "trigger": "time", "time": time, "at": 0.5}
        for name, time in (("first", 10.0), ("second", 20.0))
    ]
    text = summarise(_cut_variant(tmp_path, "two_cuts", duration=100.0, events=severs))
    assert "the 9,847.5 m beyond u = 0.5 of end 1's sub-span with its 518.0 kg end body, turning" in text
    assert (
        "the 4,923.8 m beyond u = 0.5 of end 1's sub-span, a bare piece of line (no body at that end), turning" in text
    )
    assert "    debris: 2 pieces; 2 with the perigee above the surface, 0 below it (they return to Earth)" in text


def test_debris_cut_off_below_a_low_tether_is_counted_as_returning_to_earth(tmp_path: Path) -> None:
    """At 110 km, the 40 km below the facility cut off at its root falls to a perigee inside the Earth."""
    radius = EARTH_RADIUS_M + 110_000.0
    bag = _cut_variant(
        tmp_path,
        "cut_down",
        duration=600.0,
        tether={"half_length": 20_000.0},
        ends={
            "end1": {"equipment_mass": 0.0, "payload_mass": 0.0, "radius": 0.0},
            "end2": {"equipment_mass": 0.0, "payload_mass": 518.0, "radius": 0.8},
        },
        coordinates={"r": radius, "z": 19_988.0, "theta_dot": math.sqrt(MU_EARTH_M3PS2 / radius**3)},
        events=[{"id": "drop", "kind": "sever", "end": 2, "trigger": "time", "time": 0.0, "at": 0.0}],
    )
    text = summarise(bag)
    assert "drop: cut end 2's sub-span at u = 0; cut off: drop (845.9 kg from end 2, its perigee 110.9 km below" in text
    assert "    debris: 1 piece; 0 with the perigee above the surface, 1 below it (they return to Earth)" in text


def test_a_cut_off_body_whose_perigee_is_inside_the_earth_is_said_to_be_below_the_surface() -> None:
    value = {"end": 2, "release_time": 12.5, "length": 3000.0, "attitude_rate": 0.2, "energy": -1.0e9}
    line = cut_off_line({"events": [{"id": "snip", "kind": "sever", "end": 2, "at": 0.25}]}, "snip", value,
                    EARTH_RADIUS_M - 40_000.0)  # fmt: skip
    assert "the 3,000.0 m beyond u = 0.25 of end 2's sub-span" in line
    assert line.endswith("its perigee 40.0 km below the surface")


def test_a_cut_is_an_error_on_diagnostics_and_a_release_is_not() -> None:
    config, state = cartmell_config(), s4_state()
    cut = apply_severs(config, state, [Sever(end=1, at=0.5)], "snip").report
    release = apply_releases(config, state, [Release(end=1, fraction=1.0)], "drop").report
    (status,) = health.cut_statuses("dynamics_node", [release, cut])
    assert status["level"] == health.LEVEL_NAMES.index("ERROR")
    assert status["name"] == f"dynamics_node: {health.TETHER_CUT_CHECK}"
    assert status["message"].startswith("the tether was cut at t = 0.000000 s: ")
    assert "left from end 1 as 'snip.end1'" in status["message"]


@pytest.mark.parametrize("trigger", ["perigee", "end1_up"])
def test_a_sever_is_triggered_like_any_event_and_its_body_flies_on_released(tmp_path: Path, trigger: str) -> None:
    """S4's elliptic orbit (a perigee after t = 100 s) and S2's libration (end 1 up through the vertical)."""
    base = "s4_spinup_elliptic" if trigger == "perigee" else "s2_librating"
    scenario = load_scenario(REPO_ROOT / "scenarios" / f"{base}.yaml")
    cut = Event.model_validate({"id": "snip", "kind": "sever", "end": 1, "at": 0.4, "trigger": trigger, "time": 100.0})
    run_headless(scenario.model_copy(update={"events": [cut]}), tmp_path / "run")
    events = read_topic(tmp_path / "run", topics.EVENTS)
    assert list(events.column("kind")) == [EventKind.SEVER]
    assert float(events.column("time")[0]) > 100.0
    released = read_topic(tmp_path / "run", topics.RELEASED)
    assert set(released.column("id")) == {"snip.end1"}
    assert float(released.column("length")[0]) == pytest.approx(0.6 * scenario.tether.half_length, rel=1e-12)
    assert float(released.column("release_time")[0]) == float(events.column("time")[0])
    state = read_topic(tmp_path / "run", topics.STATE, ["end1_stretched_length", "end1_mass"])
    assert float(state.column("end1_stretched_length")[-1]) == pytest.approx(0.4 * scenario.tether.half_length)
    assert float(state.column("end1_mass")[-1]) == 0.0


def test_a_group_cutting_both_ends_tells_both_pieces_by_their_events_names_even_a_few_grams_of_line(
    tmp_path: Path,
) -> None:
    """Half of the 12 m stub below the Shuttle (8.2 g/m) weighs 49 g: told as such, not as 0.0 kg."""
    severs = [
        {"id": f"cut_{end}", "kind": "sever", "end": end, "trigger": "time", "time": 10.0, "at": 0.5, "group": "both"}
        for end in (1, 2)
    ]
    text = summarise(_cut_variant(tmp_path, "both_cut", duration=100.0, events=severs))
    assert "  both: cut end 1's sub-span at u = 0.5 and end 2's sub-span at u = 0.5; cut off: cut_1 (598.7 kg" in text
    assert "cut_2 (0.0492 kg from end 2, its perigee" in text
    assert "    debris: 2 pieces; 2 with the perigee above the surface, 0 below it (they return to Earth)" in text


@pytest.fixture(scope="module")
def lumped_cut_bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("f8_spinning_cut") / "run"
    run_headless(load_scenario(REPO_ROOT / "scenarios" / "f8_spinning_cut.yaml"), path)
    return path


def test_a_lumped_cut_s_reports_say_what_flew_off_and_its_broken_segment_carries_nothing(lumped_cut_bag: Path) -> None:
    """f8_spinning_cut: end 1's sub-span of 10 segments cut at u = 0.5, its 6th segment (index 15) broken."""
    text = summarise(lumped_cut_bag)
    assert "sever    cut" in text
    assert "cut off at t = 1.000 s: the 4,500.0 m beyond u = 0.5 of end 1's sub-span with its 700.0 kg end body" in text
    released = read_topic(lumped_cut_bag, topics.RELEASED)
    assert set(released.column("id")) == {"cut.end1"}
    assert float(released.column("length")[0]) == pytest.approx(4500.0, rel=1e-12)
    events = read_topic(lumped_cut_bag, topics.EVENTS)
    assert -float(events.column("mass_change")[0]) == pytest.approx(float(released.column("mass")[0]), rel=1e-15)
    assert float(events.column("energy_dissipated")[0]) > 0.0  # the broken segment's strain energy
    shape = read_topic(lumped_cut_bag, topics.SHAPE)
    tensions = shape.column("tensions")
    times = shape.column("header.stamp.sec") + 1e-9 * shape.column("header.stamp.nanosec")
    after = [row for row, time in zip(tensions, times, strict=True) if time > 1.0]
    assert after
    assert all(row[15] == 0.0 for row in after)
    assert any(max(row[16:]) > 0.0 for row in after)  # the free chain has its own tensions
