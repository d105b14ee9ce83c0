"""What a cut of the tether left (``kind: sever``, a break at strength too), as ``tether bag summary`` tells it.

From the recorded reports alone: each cut's ``PayloadEventReport`` (its instant, the end bodies before and
after, the remaining system's orbit after it) and the bodies it cut off on ``/tether/released`` (named
``<event or group id>.end<N>``, as the dynamics names them).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from tether_ros.bags.tables import TopicTable
from tether_ros.core.constants import PA_PER_GPA
from tether_ros.core.physics.event_specs import EVENT_KIND_TABLE
from tether_ros.core.physics.orbits import EARTH_RADIUS_M
from tether_ros.core.run.breaking import STRENGTH_BREAK_ID

from .recorded import RecordedScenario, released_body_name

METRES_PER_KM = 1000.0
SEVER_CODE = int(EVENT_KIND_TABLE["sever"].code)
ENDS = (1, 2)


@dataclass(frozen=True)
class Piece:
    """A body a cut took off: its id on ``/tether/released``, its end, and its orbit's apsides at release."""

    id: str
    end: int
    mass_kg: float
    perigee_m: float
    apogee_m: float
    length_m: float = 0.0
    """Of the tether it carries (0: a point)."""

    @property
    def returns(self) -> bool:
        """Its perigee is below the Earth's surface: it comes down within an orbit."""
        return self.perigee_m < EARTH_RADIUS_M


def surface_words(radius_m: float) -> str:
    """A radius as its height above (or depth below) the Earth's surface, in km."""
    altitude = (radius_m - EARTH_RADIUS_M) / METRES_PER_KM
    return f"{altitude:,.1f} km above the surface" if altitude >= 0.0 else f"{-altitude:,.1f} km below the surface"


def kilograms(mass_kg: float) -> str:
    """A mass to 0.1 kg, or to 3 significant digits below 1 kg (a few metres of line weigh grams)."""
    return f"{mass_kg:,.1f} kg" if mass_kg >= 1.0 else f"{mass_kg:.3g} kg"


def sever_rows(events: TopicTable) -> list[dict[str, Any]]:
    """The reports of cuts among ``/tether/events``, one mapping of its columns each, in their order."""
    kinds = events.column("kind")
    return [
        {name: events.column(name)[index] for name in events.columns}
        for index in range(len(events))
        if int(kinds[index]) == SEVER_CODE
    ]


def cut_pieces(row: Mapping[str, Any], released: TopicTable | None) -> list[Piece]:
    """The bodies the cut ``row`` took off, at their first sample on ``/tether/released``."""
    if released is None:
        return []
    ids = released.column("id")
    pieces = []
    for end in ENDS:
        body_id = f"{row['id']}.end{end}"
        found = np.flatnonzero(ids == body_id)
        if not len(found):
            continue
        first = int(found[0])
        pieces.append(
            Piece(
                body_id,
                end,
                float(released.column("mass")[first]),
                float(released.column("orbit.perigee_radius")[first]),
                float(released.column("orbit.apogee_radius")[first]),
                float(released.column("length")[first]) if "length" in released.columns else 0.0,
            )
        )
    return pieces


def cut_lines(scenario: RecordedScenario, events: TopicTable, released: TopicTable | None) -> list[str]:
    """What broke and when, what flew off (its perigee against the surface), and how the rest flies on."""
    rows = sever_rows(events)
    if not rows:
        return []
    lines = ["  cuts of the tether:"]
    pieces: list[Piece] = []
    extents = {end: float(_tether(scenario).get("half_length", 0.0)) for end in ENDS}
    for row in rows:
        cut = cut_pieces(row, released)
        pieces += cut
        breaks = []
        for piece in cut:
            extents[piece.end] -= piece.length_m
            if str(row["id"]).startswith(STRENGTH_BREAK_ID):
                breaks.append(strength_words(scenario, piece.end, extents[piece.end]))
        left = ", ".join(
            f"{released_body_name(scenario, piece.id, piece.end)} ({kilograms(piece.mass_kg)} from end {piece.end}, "
            f"its perigee {surface_words(piece.perigee_m)})"
            for piece in cut
        )
        where, rest = _where(scenario, row), _apsides(row, "com_orbit_after")
        lines.append(
            f"    t = {float(row['time']):,.3f} s  {row['id']}: {where}; cut off: {left or 'nothing recorded'}"
        )
        lines.extend(f"      {words}" for words in breaks)
        lines.append(f"      the rest flies on: its centre of mass's {rest}")
    down = sum(piece.returns for piece in pieces)
    plural = "s" if len(pieces) != 1 else ""
    lines.append(
        f"    debris: {len(pieces)} piece{plural}; {len(pieces) - down} with the perigee above the surface, "
        f"{down} below it (they return to Earth)"
    )
    return lines


def _tether(scenario: RecordedScenario) -> Mapping[str, Any]:
    tether = scenario.get("tether")
    return tether if isinstance(tether, Mapping) else {}


LUMPED_SEGMENTS_DEFAULT = 10
"""``tether.segments`` when a lumped scenario leaves it out (``LumpedSettings``)."""


def strength_words(scenario: RecordedScenario, end: int, middle_m: float) -> str:
    """A break at strength (``tether.break_at_strength``): which segment of end ``end``'s sub-span broke (its
    middle ``middle_m`` from the facility, the cut piece's length off what was left) and the stress it broke at,
    the strength: the run breaks a segment where its stress reaches it (to the trigger's rounding)."""
    tether = _tether(scenario)
    taper = tether.get("taper")
    strength = tether.get("strength") or (taper.get("strength") if isinstance(taper, Mapping) else None)
    count = int(tether.get("segments") or LUMPED_SEGMENTS_DEFAULT)
    rest = float(tether.get("half_length", 0.0)) / count
    index = int(middle_m // rest) if rest > 0.0 else 0
    stress = f"{float(strength) / PA_PER_GPA:,.4g} GPa" if isinstance(strength, int | float) else "its strength"
    return (
        f"the line broke at its strength: end {end}'s segment {index + 1} of {count} from the root "
        f"(u = {index * rest:,.1f} to {(index + 1) * rest:,.1f} m from the facility), its stress reaching "
        f"{stress} (tether.break_at_strength)"
    )


def _apsides(row: Mapping[str, Any], orbit: str) -> str:
    perigee, apogee = float(row[f"{orbit}.perigee_radius"]), float(row[f"{orbit}.apogee_radius"])
    return f"perigee {surface_words(perigee)}, apogee {surface_words(apogee)}"


def _where(scenario: RecordedScenario, row: Mapping[str, Any]) -> str:
    """Which sub-spans the cut ``row`` cut, and where along them when the scenario says."""
    ends = [end for end in ENDS if float(row[f"end{end}_mass_before"]) != float(row[f"end{end}_mass_after"])]
    events = [event for event in _scenario_severs(scenario) if row["id"] in (event.get("id"), event.get("group"))]
    described = []
    for event in events:
        at = event.get("at")
        where = f" at u = {at:g}" if isinstance(at, int | float) else ""
        described.append(f"end {event.get('end')}'s sub-span{where}")
    if described:
        return "cut " + " and ".join(described)
    return "cut " + " and ".join(f"end {end}'s sub-span" for end in ends) if ends else "cut"


def _scenario_severs(scenario: RecordedScenario) -> list[Mapping[str, Any]]:
    return [item for item in scenario.get("events") or [] if isinstance(item, Mapping) and item.get("kind") == "sever"]


def cut_off_line(
    scenario: RecordedScenario, name: str, value: Mapping[str, Any], perigee_m: float, end_body_kg: float | None = None
) -> str:
    """What a ``sever`` cut off (a body with a length): where, how long, with its end body or bare, its spin,
    its perigee against the surface. ``end_body_kg``: the end body's mass before the cut (its event's report),
    None when not known."""
    end = int(value["end"])
    event = next((item for item in _scenario_severs(scenario) if item.get("id") == name), None)
    at = event.get("at") if event is not None else None
    where = f"beyond u = {at:g} of end {end}'s sub-span" if isinstance(at, int | float) else f"of end {end}'s sub-span"
    if end_body_kg is None:
        body = ""
    elif end_body_kg > 0.0:
        body = f" with its {end_body_kg:,.1f} kg end body"
    else:
        body = ", a bare piece of line (no body at that end)"
    return (
        f"cut off at t = {float(value['release_time']):,.3f} s: the {float(value['length']):,.1f} m {where}{body}, "
        f"turning at {float(value['attitude_rate']):.7f} rad/s, carrying {float(value['energy']):.6e} J; "
        f"its perigee {surface_words(perigee_m)}"
    )


def end_body_before(events: TopicTable | None, body_id: str, end: int) -> float | None:
    """kg, the body at ``end`` before the cut that took off ``body_id`` (its report's ``end<N>_mass_before``)."""
    if events is None:
        return None
    source = body_id.removesuffix(f".end{end}")
    for row in sever_rows(events):
        if row["id"] == source:
            return float(row[f"end{end}_mass_before"])
    return None
