"""A run's story in a few lines: its events, the bodies it released and where they are going (no rclpy)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tether_ros.bags.analysis import read_topic
from tether_ros.bags.reader import BagReader
from tether_ros.bags.topics import EVENTS, RELEASED, STATE

MOON_ORBIT_RADIUS_M = 3.844e8
"""Mean radius of the Moon's orbit (Sun et al. Table 1), the yardstick for an outgoing apogee."""
EARTH_RADIUS_M = 6.378137e6
"""A released body whose perigee is below this returns to Earth."""

_EVENT_KINDS = ("capture", "loss", "release")


def _kilometres(metres: float) -> str:
    return "unbound" if not np.isfinite(metres) else f"{metres / 1e3:,.1f} km"


def summarise(bag: Path | str) -> str:
    """Text summary of a recorded run."""
    reader = BagReader(bag)
    topics = reader.topics
    lines = [f"bag {reader.path}: scenario {reader.scenario_name or '(unknown)'}"]
    state = read_topic(reader, STATE, ["step", "spin_rate", "com_offset", "total_energy"])
    if len(state):
        lines.append(
            f"  {int(state.column('step')[-1])} steps, {state.time_s[-1]:,.1f} s simulated; spin rate "
            f"{state.column('spin_rate')[0]:.7f} -> {state.column('spin_rate')[-1]:.7f} rad/s"
        )
    if EVENTS in topics and topics[EVENTS].message_count:
        events = read_topic(reader, EVENTS)
        lines.append("  events:")
        for index in range(len(events)):
            row = {name: events.column(name)[index] for name in events.columns}
            lines.append(
                f"    t = {row['time']:10.3f} s  {_EVENT_KINDS[int(row['kind'])]:<8} {row['id']:<16} "
                f"end {int(row['end'])}  mass {row['mass_change']:+9.2f} kg  spin "
                f"{row['spin_rate_before']:.7f} -> {row['spin_rate_after']:.7f} rad/s  "
                f"dissipated {row['energy_dissipated']:.3e} J"
            )
    if RELEASED in topics and topics[RELEASED].message_count:
        released = read_topic(reader, RELEASED)
        ids = released.column("id")
        lines.append("  released bodies (orbit at release):")
        for body_id in dict.fromkeys(ids.tolist()):
            first = int(np.flatnonzero(ids == body_id)[0])
            value = {name: released.column(name)[first] for name in released.columns}
            apogee = float(value["orbit.apogee_radius"])
            perigee = float(value["orbit.perigee_radius"])
            fate = (
                "escapes Earth"
                if value["orbit.escape"]
                else (f"apogee {apogee / MOON_ORBIT_RADIUS_M:.4f} of the Moon's distance")
            )
            if perigee < EARTH_RADIUS_M:
                fate += "; perigee below Earth's surface: it returns to Earth"
            lines.append(
                f"    {body_id:<12} {value['mass']:7.1f} kg  a {_kilometres(float(value['orbit.semi_major_axis']))}"
                f"  e {value['orbit.eccentricity']:.5f}  r_p {_kilometres(perigee)}  r_a {_kilometres(apogee)}"
                f"  C3 {value['orbit.c3'] / 1e6:+.3f} km^2/s^2  ({fate})"
            )
    return "\n".join(lines)
