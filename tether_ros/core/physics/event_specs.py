"""What a payload event asks for (physics.md section 7): a capture, loss, release or cut at one end, and its rules.

The physics' rules of an event are here, checked when one is made, whoever makes it: the scenario schema
(which reports a refusal under its key), a request message, or the core's own callers. Light on purpose
(no scipy): loading a scenario builds these; each plant applies them (``Plant.apply``, with its table of
the typed events it can apply: ``RIGID_EVENTS`` in :mod:`tether_ros.core.rigid.events`, ``LUMPED_EVENTS`` in
:mod:`tether_ros.core.lumped.events`).

:data:`EVENT_KIND_TABLE` is the one table of event kinds: each kind's name (``EVENT_KINDS``), the code its
request and its report carry (``EventKind``), its typed event, the scenario keys it needs, refuses and reads
(the schema's rules and the request fields :func:`tether_ros.convert.event_from_request` takes), and its
translation from those keys. Nothing else tests a kind's name.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from enum import IntEnum
from typing import ClassVar, Protocol, TypeVar

from tether_ros.core.enumerations import EVENT_KINDS, EventKindName
from tether_ros.core.errors import EventRefusedError
from tether_ros.core.physics.model import Configuration, EndBody
from tether_ros.core.physics.velocities import PayloadVelocity

BOTH_ENDS = 3
"""``EventReport.end`` for a group that acts on both ends (as in ``PayloadEventReport.msg``)."""


class EventKind(IntEnum):
    """``PayloadEventRequest.KIND_*``."""

    CAPTURE = 0
    LOSS = 1
    RELEASE = 2
    SEVER = 3


def _check_end(end: object) -> int:
    if isinstance(end, bool) or end not in (1, 2):
        raise EventRefusedError("end", f"must be 1 or 2, not {end!r}")
    return int(end)


@dataclass(frozen=True)
class Capture:
    """Capture of a payload of ``mass`` [kg] at ``end``, arriving with ``velocity``."""

    end: int
    mass: float
    velocity: PayloadVelocity
    add_mass: bool = False
    """Allow capture onto an end that already holds a payload (the masses add)."""
    kind: ClassVar[EventKind] = EventKind.CAPTURE

    def __post_init__(self) -> None:
        _check_end(self.end)
        if not (math.isfinite(self.mass) and self.mass > 0.0):
            raise EventRefusedError("mass", f"a captured mass must be finite and > 0, not {self.mass!r}")

    def body_after(self, body: EndBody) -> EndBody:
        """The end body with the payload on (:func:`carrying`)."""
        return carrying(body, self)


@dataclass(frozen=True)
class Release:
    """Loss or release of ``mass`` [kg] or ``fraction`` of the payload at ``end``.

    The mass comes off the payload first, then off the capture equipment (a whole end body may go).
    """

    end: int
    mass: float | None = None
    fraction: float | None = None
    separation_velocity: tuple[float, float] = (0.0, 0.0)
    """m/s, added to the departing body's velocity (frame "eci")."""
    kind: EventKind = EventKind.RELEASE

    def __post_init__(self) -> None:
        _check_end(self.end)
        if (self.mass is None) == (self.fraction is None):
            raise EventRefusedError("mass", "give exactly one of mass and fraction")
        if self.mass is not None and not (math.isfinite(self.mass) and self.mass > 0.0):
            raise EventRefusedError("mass", f"must be finite and > 0, not {self.mass!r}")
        if self.fraction is not None and not (0.0 < self.fraction <= 1.0):
            raise EventRefusedError("fraction", f"must be in (0, 1], not {self.fraction!r}")
        if len(self.separation_velocity) != 2 or not all(math.isfinite(v) for v in self.separation_velocity):
            raise EventRefusedError("separation_velocity", f"needs two finite numbers: {self.separation_velocity!r}")
        if self.kind is EventKind.CAPTURE:
            raise EventRefusedError("kind", "a release is a LOSS or a RELEASE")

    def removed_mass(self, body: EndBody) -> float:
        """kg taken from ``body``; refuses more than the body holds."""
        removed = self.mass if self.mass is not None else body.payload_mass * (self.fraction or 0.0)
        if removed <= 0.0:
            raise EventRefusedError("fraction", f"end {self.end} holds no payload to lose")
        if removed > body.mass * (1.0 + 1e-12):
            raise EventRefusedError("mass", f"{removed} kg is more than the {body.mass} kg at end {self.end}")
        return min(removed, body.mass)

    def body_after(self, body: EndBody) -> EndBody:
        """The end body without the mass that leaves (:func:`lighter`)."""
        return lighter(body, self.removed_mass(body))


@dataclass(frozen=True)
class Sever:
    """A cut of end ``end``'s sub-span at ``at``, its material coordinate along it: 0 at the root, 1 at the tip.

    What lies beyond the cut, the tether outboard of it and the end body, leaves as one rigid body
    (docs/scenarios.md "events"); ``at = 0`` cuts the sub-span at its root, the facility, and the whole
    sub-span leaves. At the tip nothing of the tether would leave: that is a ``release`` (refused here).
    """

    end: int
    at: float
    kind: ClassVar[EventKind] = EventKind.SEVER

    def __post_init__(self) -> None:
        _check_end(self.end)
        if isinstance(self.at, bool) or not (isinstance(self.at, int | float) and 0.0 <= self.at < 1.0):
            raise EventRefusedError(
                "at", f"must be in [0, 1) (0 at the root, 1 at the tip; a cut at the tip is a release), not {self.at!r}"
            )

    def body_after(self, body: EndBody) -> EndBody:
        """No body: the end body leaves with the cut-off tether."""
        return replace(body, payload_mass=0.0, equipment_mass=0.0)

    def cut_coordinate(self, z: float, tip: float, body: EndBody) -> float:
        """m, the material coordinate of the cut on the sub-span from the facility at ``z`` to its tip at ``tip``
        (material coordinates, m): ``z + at (tip - z)``, the sub-span's new tip.

        Refuses a cut with nothing beyond it: a sub-span already cut at its root (no tether left between the
        facility and the tip, to rounding), without its end body.
        """
        cut = z + self.at * (tip - z)
        if not (abs(tip - cut) > 0.0 or body.mass > 0.0):
            raise EventRefusedError("at", f"nothing lies beyond the cut of end {self.end}'s sub-span")
        return cut


def check_tether_left(tip1: float, tip2: float) -> None:
    """Refuse cuts that leave no tether: ``tip1`` and ``tip2`` are the material coordinates (m) of the ends
    of the sub-spans towards end 1 and end 2 after them (the tether is ``[tip2, tip1]``)."""
    if not tip1 - tip2 > 0.0:
        raise EventRefusedError("at", "the cuts leave no tether (both sub-spans cut at the facility)")


def severed(config: Configuration, sever: Sever, cut: float) -> Configuration:
    """The configuration left by a cut at material coordinate ``cut``: end ``sever.end`` there, without a body."""
    extents = [config.end_coordinate(1), -config.end_coordinate(2)]
    extents[sever.end - 1] = cut if sever.end == 1 else -cut
    bodies = {1: config.end1, 2: config.end2}
    bodies[sever.end] = sever.body_after(bodies[sever.end])
    return replace(config, end1=bodies[1], end2=bodies[2], subspans=(extents[0], extents[1]))


def check_held_facility(axial_drive: bool) -> None:
    """Refuse a cut of a tether the facility slides along: the cut's material coordinate would move under it."""
    if axial_drive:
        raise EventRefusedError("kind", "a sever needs the facility held on the tether (no axial drive)")


def check_distinct_ends(ends: Sequence[int]) -> None:
    """Refuse an empty event group, or one that acts twice on the same end."""
    if not ends:
        raise EventRefusedError("events", "an event group needs at least one event")
    if len(set(ends)) != len(ends):
        raise EventRefusedError("end", f"one group acts twice on the same end: {list(ends)}")


def carrying(body: EndBody, capture: Capture) -> EndBody:
    """``body`` with ``capture``'s payload on; refuses one onto a held payload unless it says ``add_mass``."""
    if body.payload_mass > 0.0 and not capture.add_mass:
        raise EventRefusedError(
            "add_mass", f"end {capture.end} already holds a {body.payload_mass} kg payload; set add_mass"
        )
    return replace(body, payload_mass=body.payload_mass + capture.mass)


def lighter(body: EndBody, removed: float) -> EndBody:
    """``body`` less ``removed`` kg: off the payload first, then off the capture equipment."""
    from_payload = min(removed, body.payload_mass)
    equipment = max(body.equipment_mass - (removed - from_payload), 0.0)
    return replace(body, payload_mass=body.payload_mass - from_payload, equipment_mass=equipment)


class PayloadEvent(Protocol):
    """A typed event, a row's ``event`` of :data:`EVENT_KIND_TABLE`: what every kind's dataclass offers."""

    @property
    def end(self) -> int: ...

    @property
    def kind(self) -> EventKind:
        """The code its report carries."""
        ...

    def body_after(self, body: EndBody) -> EndBody:
        """The end body ``body`` after the event, masses alone; refuses what the body cannot do."""
        ...


class EventKeys(Protocol):
    """The scenario keys of an event (``tether_ros.core.scenario.sections.Event``) the translations read."""

    @property
    def end(self) -> int: ...

    @property
    def mass(self) -> float | None: ...

    @property
    def fraction(self) -> float | None: ...

    @property
    def add_mass(self) -> bool: ...

    @property
    def velocity(self) -> _VelocityKeys | None: ...

    @property
    def separation_velocity(self) -> Sequence[float]: ...

    @property
    def at(self) -> float | None: ...


class _VelocityKeys(Protocol):
    def core(self) -> PayloadVelocity: ...


@dataclass(frozen=True)
class EventKindSpec:
    """One event kind: a row of :data:`EVENT_KIND_TABLE`."""

    code: EventKind
    """``PayloadEventRequest.KIND_*``, which its report carries too (``EventReport.kind``)."""
    event: type[PayloadEvent]
    """Its typed event, the dataclass a plant's table of events maps to the plant's impulse."""
    build: Callable[[EventKeys, EventKind], PayloadEvent]
    """The typed event from the scenario's keys (their presence is checked first: ``needs``)."""
    reads: tuple[str, ...]
    """The keys past ``id, kind, end, trigger, time, group`` it reads (and the request fields with them)."""
    needs: tuple[str, ...] = ()
    """Those it cannot go without: "a capture needs mass and velocity"."""
    refuses: Mapping[str, str] = field(default_factory=dict)
    """Keys it must not be given, each with the key to give instead: "a capture takes mass, not fraction"."""


def _capture(keys: EventKeys, code: EventKind) -> Capture:
    assert keys.mass is not None  # the row's needs, checked by the schema
    assert keys.velocity is not None
    return Capture(keys.end, keys.mass, keys.velocity.core(), keys.add_mass)


def _release(keys: EventKeys, code: EventKind) -> Release:
    separation = keys.separation_velocity
    return Release(keys.end, keys.mass, keys.fraction, (separation[0], separation[1]), code)


def _sever(keys: EventKeys, code: EventKind) -> Sever:
    assert keys.at is not None  # the row's needs, checked by the schema
    return Sever(keys.end, keys.at)


_RELEASE_KEYS = ("mass", "fraction", "separation_velocity")
EVENT_KIND_TABLE: dict[EventKindName, EventKindSpec] = {
    "capture": EventKindSpec(
        EventKind.CAPTURE,
        Capture,
        _capture,
        ("mass", "add_mass", "velocity"),
        ("mass", "velocity"),
        {"fraction": "mass"},
    ),
    "loss": EventKindSpec(EventKind.LOSS, Release, _release, _RELEASE_KEYS),
    "release": EventKindSpec(EventKind.RELEASE, Release, _release, _RELEASE_KEYS),
    "sever": EventKindSpec(EventKind.SEVER, Sever, _sever, ("at",), ("at",), {"mass": "at", "fraction": "at"}),
}
"""Every event kind by name, in the order of ``EVENT_KINDS`` (``tests/core/test_enumerations.py``)."""


def kind_spec(event: PayloadEvent) -> tuple[EventKindName, EventKindSpec]:
    """The name and the row of ``event``'s kind."""
    name = EVENT_KINDS[event.kind]
    return name, EVENT_KIND_TABLE[name]


def check_event_keys(kind: EventKindName, keys: EventKeys) -> None:
    """ValueError naming a key the kind needs and is not given, or is given and refuses (its row's rules)."""
    spec = EVENT_KIND_TABLE[kind]
    if any(getattr(keys, key) is None for key in spec.needs):
        raise ValueError(f"a {kind} needs {' and '.join(spec.needs)}")
    for key, instead in spec.refuses.items():
        if getattr(keys, key) is not None:
            raise ValueError(f"a {kind} takes {instead}, not {key}")


def event_from_keys(kind: EventKindName, keys: EventKeys) -> PayloadEvent:
    """The typed event of ``kind`` from the scenario's keys (checked first: :func:`check_event_keys`)."""
    spec = EVENT_KIND_TABLE[kind]
    return spec.build(keys, spec.code)


Handler = TypeVar("Handler")


def group_kind(events: Sequence[PayloadEvent], group_id: str) -> EventKindName:
    """The one kind of a group's events; refuses an empty group and one that mixes kinds."""
    if not events:
        check_distinct_ends([])
    kinds = list(dict.fromkeys(kind_spec(event)[0] for event in events))
    if len(kinds) > 1:
        raise EventRefusedError("kind", f"group {group_id!r} mixes {' and '.join(kinds)} events")
    return kinds[0]


def handler_of(handlers: Mapping[type, Handler], events: Sequence[PayloadEvent], group_id: str, model: str) -> Handler:
    """A plant's handler (its impulse) for a group's events, from its table of typed events ``handlers``.

    Refuses (:class:`~tether_ros.core.errors.EventRefusedError` naming the event and the model) a group the
    plant cannot apply: empty, mixed, or of a kind ``model`` has no impulse for.
    """
    kind = group_kind(events, group_id)
    handler = handlers.get(EVENT_KIND_TABLE[kind].event)
    if handler is None:
        applied = ", ".join(kinds_of(handlers))
        reason = f"the {model} model cannot apply the {kind} event {group_id!r} (only {applied})"
        raise EventRefusedError("kind", reason)
    return handler


def kinds_of(handlers: Mapping[type, object]) -> tuple[EventKindName, ...]:
    """The kinds a plant applies: those whose typed event its table ``handlers`` maps."""
    return tuple(name for name, spec in EVENT_KIND_TABLE.items() if spec.event in handlers)
