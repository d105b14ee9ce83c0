"""Hostile scenarios (issue 16) are refused before anything starts, with exit 2 and the key named.

Every physical quantity is bounded to what the model can integrate and the stamps can carry; the file is
read only if it is a regular file of bounded size in UTF-8, nested within bounds, without a key twice.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pytest
import yaml

from tether_ros.cli.main import main
from tether_ros.core.run import loop as run_module
from tether_ros.core.run.build import build_run, event_groups
from tether_ros.core.run.loop import Run
from tether_ros.core.run.schedule import EventGroup, joined
from tether_ros.core.scenario import bounds, schema
from tether_ros.core.scenario.schema import ScenarioError, load_scenario, load_scenario_text, read_yaml
from tether_ros.core.scenario.sections import Event

SCENARIOS_DIR = Path(__file__).resolve().parents[2] / "scenarios"
EXIT_USAGE = 2


def _document(name: str = "s1_hanging") -> dict[str, Any]:
    document = read_yaml((SCENARIOS_DIR / f"{name}.yaml").read_text(encoding="utf-8"))
    assert isinstance(document, dict)
    return document


def _changed(document: dict[str, Any], dotted: str, value: object) -> dict[str, Any]:
    """``document`` with the value at ``dotted`` (``a.b.0.c``) replaced, sections created as needed."""
    *parents, last = dotted.split(".")
    node: Any = document
    for part in parents:
        node = node[int(part)] if isinstance(node, list) else node.setdefault(part, {})
    node[int(last) if isinstance(node, list) else last] = value
    return document


def _write(tmp_path: Path, document: dict[str, Any] | str, name: str = "case.yaml") -> Path:
    path = tmp_path / name
    text = document if isinstance(document, str) else yaml.safe_dump(document, sort_keys=False)
    path.write_text(text, encoding="utf-8")
    return path


def _sim(arguments: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    status = main(["sim", *arguments])
    return status, capsys.readouterr().err


# (scenario, dotted key, hostile value, the key the message names): the cases of issue 16, items 6, 9, 10,
# 12, 14 and 15, each of which ran, hung or ended in a traceback before the bounds.
HOSTILE_CASES = [
    ("s1_hanging", "facility.mass", 1e308, "facility.mass"),
    ("s1_hanging", "ends.end1.payload_mass", 1e30, "ends.end1.payload_mass"),
    ("s1_hanging", "ends.end2.radius", 1e308, "ends.end2.radius"),
    ("s1_hanging", "tether.half_length", 1e308, "tether.half_length"),
    ("s1_hanging", "tether.material_density", 1e308, "tether.material_density"),
    ("s1_hanging", "earth.mu", 1e308, "earth.mu"),
    ("s1_hanging", "controller.motor_torque", 1e308, "controller.motor_torque"),
    ("s1_hanging", "initial_state.coordinates.r", 1000.0, "initial_state.coordinates.r"),
    ("s1_hanging", "initial_state.coordinates.r", 1e308, "initial_state.coordinates.r"),
    ("s1_hanging", "initial_state.coordinates.r_dot", 1e308, "initial_state.coordinates.r_dot"),
    ("s1_hanging", "initial_state.coordinates.psi_dot", 1e6, "initial_state.coordinates.psi_dot"),
    ("s1_hanging", "initial_state.coordinates.theta_dot", 0.0, "initial_state"),
    ("s1_hanging", "initial_state.coordinates.z", 60_000.0, "initial_state.coordinates.z"),
    ("s6_loss_circular_50", "initial_state.coordinates.z", 30_000.0, "initial_state.coordinates.z"),
    ("v6_tss1r_cut", "initial_state.com_orbit.z", 60_000.0, "initial_state.com_orbit.z"),
    ("v6_tss1r_cut", "initial_state.com_orbit.z", -9_853.5, "initial_state.com_orbit.z"),
    ("s1_hanging", "initial_state.coordinates.z_dot", -1.0, "initial_state.coordinates.z_dot"),
    ("s1_hanging", "initial_state.coordinates.beta", 1e6, "initial_state.coordinates.beta"),
    ("s1_hanging", "control_step", 1e-12, "control_step"),
    ("s1_hanging", "control_step", 1e-6, "control_step"),
    ("s1_hanging", "duration", 3e9, "duration"),
    ("s1_hanging", "duration", 10**300, "duration"),
    ("s1_hanging", "integrator.atol", math.inf, "integrator.atol"),
    ("s1_hanging", "integrator.rtol", 1e-300, "integrator.rtol"),
    ("s1_hanging", "integrator.atol", 1e-200, "integrator.atol"),
    ("s7_capture_ideal", "tether.taper.strength", 1e7, "tether.taper"),
    ("s1_hanging", "time.rate", 1e-300, "time.rate"),
    ("s1_hanging", "record.split_size", 0.5, "record.split_size"),
    ("s1_hanging", "record.split_duration", 1e-9, "record.split_duration"),
    ("s1_hanging", "name", "a" * 300, "name"),
    ("s4_spinup_elliptic", "facility.mass", 1e-3, "facility.mass"),
    ("s6_loss_circular_50", "events.0.end", True, "events[loss_end2].end"),
    ("s6_loss_circular_50", "controller.axial_reset.natural_frequency", 1e10, "controller.axial_reset"),
    ("s7_capture_ideal", "events.0.velocity.alpha", 1e10, "events[catch_p1].velocity.alpha"),
    ("s7_capture_ideal", "events.0.mass", 1e30, "events[catch_p1].mass"),
    ("s7_capture_ideal", "events.0.time", 1e10, "events[catch_p1].time"),
    ("s7_capture_ideal", "tether.taper.strength", 1e308, "tether.taper.strength"),
    ("s7_capture_ideal", "tether.taper.design_tip_mass", 1e308, "tether.taper.design_tip_mass"),
    ("s7_capture_ideal", "tether.taper.design_tip_speed", 1e308, "tether.taper.design_tip_speed"),
    ("s7_capture_ideal", "tether.taper.design_tip_speed", 9e4, "tether.taper.design_tip_speed"),
    ("s7_capture_ideal", "initial_state.com_orbit.perigee_radius", 100.0, "initial_state.com_orbit.perigee_radius"),
    ("s7_capture_ideal", "initial_state.com_orbit.spin_rate", 1e6, "initial_state.com_orbit.spin_rate"),
    ("s7_capture_ideal", "initial_state.com_orbit.true_anomaly", 1e308, "initial_state.com_orbit.true_anomaly"),
]


@pytest.mark.parametrize(("name", "key", "value", "named"), HOSTILE_CASES, ids=lambda item: str(item)[:40])
def test_a_hostile_value_is_refused_before_the_run_naming_its_key(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], name: str, key: str, value: object, named: str
) -> None:
    path = _write(tmp_path, _changed(_document(name), key, value))
    bag = tmp_path / "bag"
    status, err = _sim([str(path), "--headless", "--quiet", "-o", str(bag)], capsys)
    assert status == EXIT_USAGE, err
    assert f"{path}: {named}" in err
    assert "Traceback" not in err
    assert not bag.exists(), "refused before anything was written"


@pytest.mark.parametrize(
    ("name", "key", "value", "named"),
    [HOSTILE_CASES[0], HOSTILE_CASES[6], HOSTILE_CASES[11]],
    ids=lambda item: str(item)[:40],
)
def test_a_run_through_the_nodes_refuses_the_same_scenarios_before_starting_them(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], name: str, key: str, value: object, named: str
) -> None:
    """Without --headless the runner validates with build_run too, before any process starts."""
    path = _write(tmp_path, _changed(_document(name), key, value))
    bag = tmp_path / "bag"
    status, err = _sim([str(path), "--quiet", "-o", str(bag)], capsys)
    assert status == EXIT_USAGE, err
    assert f"{path}: {named}" in err
    assert not bag.exists()


def test_the_bounds_refuse_none_of_the_shipped_scenarios() -> None:
    for path in sorted(SCENARIOS_DIR.glob("*.yaml")):
        setup = build_run(load_scenario(path), str(path))
        assert setup.step_count <= bounds.MAX_CONTROL_STEPS, path.name


def test_a_key_given_twice_is_refused_naming_it_and_both_lines(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = (SCENARIOS_DIR / "s1_hanging.yaml").read_text(encoding="utf-8")
    lines = text.splitlines()
    first = next(index for index, line in enumerate(lines) if line.startswith("duration:")) + 1
    path = _write(tmp_path, text + "duration: 10.0\n")
    status, err = _sim([str(path), "--headless", "-q", "-o", str(tmp_path / "bag")], capsys)
    assert status == EXIT_USAGE
    assert f"duplicate key 'duration' on lines {first} and {len(lines) + 1}" in err


def test_a_nested_key_given_twice_is_refused_but_a_merge_may_override() -> None:
    with pytest.raises(ScenarioError, match=r"duplicate key 'mass' on lines 2 and 3"):
        read_yaml("facility:\n  mass: 1\n  mass: 2\n", "case.yaml")
    assert read_yaml("a: &base {mass: 1}\nb: {<<: *base, mass: 2}\n") == {"a": {"mass": 1}, "b": {"mass": 2}}


def test_a_key_given_twice_inside_one_flow_mapping_is_refused_naming_both_columns() -> None:
    """Issue 23 item 18: on one line the two keys had the same line number and passed as one."""
    with pytest.raises(ScenarioError, match=r"duplicate key 'payload_mass' on line 2, columns 10 and 27"):
        read_yaml("ends:\n  end1: {payload_mass: 1, payload_mass: 2}\n", "case.yaml")
    with pytest.raises(ScenarioError, match=r"duplicate key 'mass' on lines 1 and 2"):
        read_yaml("{mass: 1,\n mass: 2}\n", "case.yaml")


@pytest.mark.parametrize("literal", ["9" * 5000, "-" + "9" * 5000, "0x" + "f" * 5000, "[" + "1" * 4301 + "]"])
def test_an_integer_of_thousands_of_digits_is_refused_naming_its_place(literal: str) -> None:
    """Python refuses to convert more than 4,300 digits (a ValueError traceback before)."""
    with pytest.raises(ScenarioError, match=r"case.yaml: not valid YAML: an integer of [0-9,]+ characters at line 1"):
        read_yaml(f"duration: {literal}\n", "case.yaml")
    assert read_yaml(f"steps: {'9' * bounds.MAX_INTEGER_CHARS}\n") == {"steps": int("9" * bounds.MAX_INTEGER_CHARS)}


def test_a_scenario_with_a_huge_integer_ends_the_cli_with_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = (
        (SCENARIOS_DIR / "s1_hanging.yaml")
        .read_text(encoding="utf-8")
        .replace("gravity_elements: 3", "gravity_elements: " + "7" * 5000)
    )
    path = _write(tmp_path, text)
    status, err = _sim([str(path), "--headless", "-q", "-o", str(tmp_path / "bag")], capsys)
    assert status == EXIT_USAGE
    assert "an integer of 5,000 characters" in err
    assert "Traceback" not in err


def test_nesting_a_thousand_deep_is_refused_without_recursing() -> None:
    with pytest.raises(ScenarioError, match=rf"nested more than {bounds.MAX_NESTING_DEPTH} levels deep at line 1"):
        load_scenario_text("name: " + "[" * 1000 + "]" * 1000, "deep.yaml")


def test_a_file_that_is_not_utf8_is_named_with_the_byte_offset(tmp_path: Path) -> None:
    path = tmp_path / "latin1.yaml"
    path.write_bytes(b"name: caf\xe9\n")
    with pytest.raises(ScenarioError, match=r"latin1.yaml: not UTF-8: byte 0xe9 at offset 9"):
        load_scenario(path)


@pytest.mark.parametrize("kind", ["fifo", "device", "directory"])
def test_a_scenario_path_that_is_not_a_regular_file_is_refused_before_reading(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], kind: str
) -> None:
    """A FIFO would block the read and /dev/zero would fill the memory: neither is opened."""
    if kind == "fifo":
        path = tmp_path / "pipe.yaml"
        os.mkfifo(path)
        expected = "a FIFO"
    elif kind == "device":
        path, expected = Path("/dev/zero"), "a character device"
    else:
        path, expected = tmp_path, "a directory"
    started = time.monotonic()
    status, err = _sim([str(path), "--headless", "-q", "-o", str(tmp_path / "bag")], capsys)
    assert status == EXIT_USAGE
    assert f"{path}: cannot read scenario: not a regular file ({expected})" in err
    assert time.monotonic() - started < 10.0, "refused without reading"


def test_a_scenario_file_over_the_size_limit_is_refused_before_reading(tmp_path: Path) -> None:
    path = tmp_path / "big.yaml"
    path.write_bytes(b"#" * (bounds.MAX_SCENARIO_BYTES + 1))
    with pytest.raises(ScenarioError, match=r"big.yaml: cannot read scenario: 1,048,577 bytes, more than 1,048,576"):
        load_scenario(path)


def test_more_events_than_the_bound_are_refused_naming_events() -> None:
    document = _document()
    loss = {"kind": "loss", "end": 2, "mass": 1.0, "time": 10.0}
    document["events"] = [{"id": f"e{index}", **loss} for index in range(bounds.MAX_EVENTS + 1)]
    with pytest.raises(ScenarioError, match=rf"case.yaml: events: List should have at most {bounds.MAX_EVENTS} items"):
        schema.parse_scenario(document, "case.yaml")


def test_twenty_thousand_events_joining_one_group_rebuild_it_once(monkeypatch: pytest.MonkeyPatch) -> None:
    """Run.schedule rebuilt a group for each event that joined it (quadratic: 9 s for 20,000 on this machine).

    Counted, not timed: each pending group is rebuilt once, with all its new members, however many join it.
    """
    run = Run(build_run(load_scenario(SCENARIOS_DIR / "s1_hanging.yaml")), schedule_scenario_events=False)
    lone = [Event(id=f"e{index}", kind="loss", end=2, mass=1e-3, time=1e6 + index) for index in range(20_000)]
    joining = [Event(id=f"g{index}", kind="loss", end=1, mass=1e-3, time=5.0, group="g") for index in range(20_000)]
    run.schedule(event_groups(lone + joining[:1]))
    one_by_one = [group for event in joining[1:] for group in event_groups([event])]
    rebuilt: list[int] = []

    def counted(group: EventGroup, members: Sequence[EventGroup]) -> EventGroup:
        rebuilt.append(len(members))
        return joined(group, members)

    monkeypatch.setattr(run_module, "joined", counted)
    run.schedule(one_by_one)
    assert rebuilt == [19_999]
    assert len(run.pending) == 20_001
    assert len(run.pending[-1].events) == 20_000


def test_a_split_size_is_a_whole_number_of_bytes_named_as_the_scenario_key() -> None:
    document = _changed(_document(), "record.split_size", 100)
    with pytest.raises(ScenarioError, match=r"record.split_size: Input should be greater than or equal to 1024"):
        schema.parse_scenario(document, "case.yaml")


def test_the_smallest_split_is_the_bag_writers() -> None:
    from tether_ros.bags.writer import MIN_SPLIT_SIZE_BYTES

    assert bounds.MIN_SPLIT_SIZE_BYTES == MIN_SPLIT_SIZE_BYTES


def test_a_taper_overflowing_its_density_is_refused_by_the_schema_with_the_core_s_rule() -> None:
    """It was a ModelParameterError from the core (a traceback in a run); the schema reports the core's rule."""
    document = _changed(_document("s7_capture_ideal"), "tether.taper.design_tip_speed", 9e4)
    with pytest.raises(
        ScenarioError, match=r"tether.taper.design_tip_speed: tether.design_tip_speed = 90000.0: taper exponent .* 700"
    ):
        schema.parse_scenario(document, "case.yaml")


def test_a_tether_heavier_than_any_body_may_be_is_refused_naming_its_mass_law() -> None:
    """Issue 16 item 15: design_tip_mass 1e308 gave state.r = nan; a tether over MAX_MASS_KG is refused."""
    document = _changed(_document(), "tether.cross_section_area", 1.0)
    document["tether"]["material_density"] = bounds.MAX_DENSITY_KGPM3
    with pytest.raises(
        ScenarioError, match=r"tether.cross_section_area: makes a tether of 1e\+10 kg, more than 1e\+09"
    ):
        schema.parse_scenario(document, "case.yaml")
