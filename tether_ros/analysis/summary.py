"""A run's story in a few lines: its events, the bodies it released and where they are going (no rclpy)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from tether_ros.bags.reader import BagReader, FileCheck
from tether_ros.bags.tables import read_topic
from tether_ros.bags.topics import EVENTS, RELEASED, STATE
from tether_ros.core.enumerations import EVENT_KINDS
from tether_ros.core.physics.event_specs import BOTH_ENDS
from tether_ros.core.physics.orbits import EARTH_RADIUS_M, MOON_ORBIT_RADIUS_M

from .cuts import cut_lines, cut_off_line, end_body_before
from .diagnostics import DIAGNOSTICS, CheckRecord, read_diagnostics
from .flexible_summary import describe, flexible_summary, is_flexible
from .recorded import RecordedScenario, completeness, recorded_scenario, released_body_name
from .rigid_twin import RigidTwin, TwinBody, TwinNotRunError, rigid_twin
from .strength import describe as describe_stress
from .strength import root_stress

ROOT_STRESS_CHECK = "root_stress"
WARN_KEY = "warn"
"""A ratio status's WARN threshold among its values (``tether_ros.nodes.health.ratio_status``)."""
END_NAMES = {1: "end 1", 2: "end 2", BOTH_ENDS: "both ends"}
"""PayloadEventReport.end in words: a group acting on both ends reports 3."""


def _kilometres(metres: float) -> str:
    return "unbound" if not np.isfinite(metres) else f"{metres / 1e3:,.1f} km"


def _truncated(reader: BagReader, checks: list[FileCheck]) -> list[str]:
    """What can be said of a bag whose files do not end or have damaged chunks: which, and what repair would keep."""
    listed = reader.metadata.message_count
    readable = sum(check.readable_messages for check in checks)
    lines = [
        f"  {'DAMAGED' if check.complete else 'INCOMPLETE'}: {check.describe()}" for check in checks if not check.intact
    ]
    lines.append(
        f"  {readable:,} of the {listed:,} messages metadata.yaml lists are readable; "
        f"`tether bag repair {reader.path}` makes them a valid bag to summarise"
    )
    return lines


def _diagnostics(records: list[CheckRecord]) -> list[str]:
    """The warnings and errors on /diagnostics: per check and level, how often, first and last time, the worst
    value and when (a ratio check's), and the last message."""
    lines = []
    for record in records:
        peak = f"peak {record.peak_value:.3g} at t = {record.peak_s:,.1f} s; " if record.has_peak else ""
        lines.append(
            f"    {record.level:<5} {record.name}: {record.count} times, t = {record.first_s:,.1f} to "
            f"{record.last_s:,.1f} s; {peak}last (t = {record.last_s:,.1f} s): {record.last_message}"
        )
    return ["  diagnostics: warnings and errors:", *lines] if lines else ["  diagnostics: no warnings or errors"]


def _root_stress_warn(records: list[CheckRecord]) -> float | None:
    """The root_stress check's WARN threshold, as the statuses on /diagnostics give it."""
    for record in records:
        if record.check == ROOT_STRESS_CHECK and WARN_KEY in record.peak_values:
            return record.peak_values[WARN_KEY]
    return None


def summarise(bag: Path | str) -> str:
    """Text summary of a recorded run; says when the recording is truncated or the run stopped short."""
    reader = BagReader(bag)
    topics = reader.topics
    lines = [f"bag {reader.path}: scenario {reader.scenario_name or '(unknown)'}"]
    checks = reader.check_files()
    if not all(check.intact for check in checks):
        return "\n".join(lines + _truncated(reader, checks))
    state = read_topic(reader, STATE, ["step", "spin_rate", "com_offset", "total_energy"])
    diagnostics = read_diagnostics(reader)
    if len(state):
        lines.append(
            f"  {int(state.column('step')[-1])} steps, {state.time_s[-1]:,.1f} s simulated; spin rate "
            f"{state.column('spin_rate')[0]:.7f} -> {state.column('spin_rate')[-1]:.7f} rad/s"
        )
        ended = completeness(reader, float(state.time_s[-1]), diagnostics).describe()
        if ended:
            lines.append(f"  {ended}")
    if EVENTS in topics and topics[EVENTS].message_count:
        events = read_topic(reader, EVENTS)
        lines.append("  events:")
        for index in range(len(events)):
            row = {name: events.column(name)[index] for name in events.columns}
            lines.append(
                f"    t = {row['time']:10.3f} s  {EVENT_KINDS[int(row['kind'])]:<8} {row['id']:<16} "
                f"{END_NAMES[int(row['end'])]:<9}  mass {row['mass_change']:+9.2f} kg  spin "
                f"{row['spin_rate_before']:.7f} -> {row['spin_rate_after']:.7f} rad/s  "
                f"dissipated {row['energy_dissipated']:.3e} J"
            )
        released = read_topic(reader, RELEASED) if RELEASED in topics and topics[RELEASED].message_count else None
        lines.extend(cut_lines(recorded_scenario(reader), events, released))
    flexible = flexible_summary(reader)
    if flexible is not None:
        lines.extend(describe(flexible))
    stress = root_stress(reader)
    if stress is not None:
        lines.extend(describe_stress(stress, _root_stress_warn(diagnostics)))
    if DIAGNOSTICS in topics:
        lines.extend(_diagnostics(diagnostics))
    if RELEASED in topics and topics[RELEASED].message_count:
        lines.extend(_released(reader))
    return "\n".join(lines)


def _released(reader: BagReader) -> list[str]:
    """Each released body's orbit at release; for a flexible run, against its rigid twin's (rigid_twin.py)."""
    released = read_topic(reader, RELEASED)
    ids = released.column("id")
    scenario = recorded_scenario(reader)
    twin_lines, twin = _twin(reader, scenario)
    events = read_topic(reader, EVENTS) if EVENTS in reader.topics and reader.topics[EVENTS].message_count else None
    lines = ["  released bodies (orbit at release):"]
    for body_id in dict.fromkeys(ids.tolist()):
        first = int(np.flatnonzero(ids == body_id)[0])
        value = {name: released.column(name)[first] for name in released.columns}
        name = released_body_name(scenario, body_id, int(value["end"]))
        apogee = float(value["orbit.apogee_radius"])
        perigee = float(value["orbit.perigee_radius"])
        fate = "escapes Earth" if value["orbit.escape"] else f"apogee {_moons(apogee)}"
        if perigee < EARTH_RADIUS_M:
            fate += "; perigee below Earth's surface: it returns to Earth"
        lines.append(
            f"    {name:<12} {value['mass']:7.1f} kg  a {_kilometres(float(value['orbit.semi_major_axis']))}"
            f"  e {value['orbit.eccentricity']:.5f}  r_p {_kilometres(perigee)}  r_a {_kilometres(apogee)}"
            f"  C3 {value['orbit.c3'] / 1e6:+.3f} km^2/s^2  ({fate})"
        )
        if float(value.get("length", 0.0)) > 0.0:
            end_body = end_body_before(events, str(body_id), int(value["end"]))
            lines.append(f"      {cut_off_line(scenario, name, value, perigee, end_body)}")
        rigid = None if twin is None else twin.bodies.get(str(body_id))
        if rigid is not None:
            speed = math.hypot(float(value["velocity.x"]), float(value["velocity.y"]))
            lines.append(f"      {_against(apogee, bool(value['orbit.escape']), speed, rigid)}")
    return twin_lines + lines


def _moons(apogee_m: float) -> str:
    return f"{apogee_m / MOON_ORBIT_RADIUS_M:.4f} of the Moon's distance"


def _against(apogee_m: float, escape: bool, speed_mps: float, rigid: TwinBody) -> str:
    """One body against the rigid twin's: apogee and speed at release."""
    if rigid.escape or escape:
        where = f"rigid twin: {'escapes Earth' if rigid.escape else 'r_a ' + _kilometres(rigid.apogee_m)}"
    else:
        where = (
            f"rigid twin: r_a {_kilometres(rigid.apogee_m)} ({_moons(rigid.apogee_m)}); this run's apogee is "
            f"{apogee_m / rigid.apogee_m:.4g} x the rigid one"
        )
    return (
        f"{where}; speed at release {speed_mps:,.2f} m/s, rigid {rigid.speed_mps:,.2f} m/s "
        f"({speed_mps - rigid.speed_mps:+,.2f} m/s)"
    )


def _twin(reader: BagReader, scenario: RecordedScenario) -> tuple[list[str], RigidTwin | None]:
    """The rigid twin of a flexible run and its header line (nothing for a rigid run)."""
    if not is_flexible(reader):
        return [], None
    try:
        twin = rigid_twin(scenario)
    except TwinNotRunError as reason:
        return [f"  rigid twin: not run ({reason})"], None
    spins = []
    if EVENTS in reader.topics and reader.topics[EVENTS].message_count:
        events = read_topic(reader, EVENTS, ["id", "spin_rate_before"])
        for event_id, spin in zip(events.column("id").tolist(), events.column("spin_rate_before"), strict=True):
            if event_id in twin.spin_before:
                spins.append(f"{event_id} {float(spin):.7f} rad/s here, {twin.spin_before[event_id]:.7f} rigid")
    spin_text = f"; spin before {', '.join(spins)}" if spins else ""
    return [
        f"  rigid twin: the recorded scenario on the rigid model, run again now ({twin.steps:,} steps, "
        f"{twin.status}, in {twin.wall_s:,.1f} s){spin_text}"
    ], twin
