"""Scenario events as core events: grouping, triggers and application (physics.md section 7).

Events that share a non-empty ``group`` are applied together, in one impulse; the rest are applied alone.
A group is located by its trigger (a time, the next perigee of the centre of mass, or the next alignment
with the local vertical after its ``time``); the run applies it at that exact instant.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from tether_ros.core.events import Capture, EventKind, Release
from tether_ros.core.plant import Outcome, Plant, StateT
from tether_ros.core.scenario import Event, Velocity
from tether_ros.core.triggers import AlignmentTrigger, PerigeeTrigger, TimeTrigger, Trigger
from tether_ros.core.velocities import ArrivalOrbit, IdealCapture, InertialVelocity, PayloadVelocity, RelativeVelocity


@dataclass(frozen=True)
class EventGroup:
    """One or more scenario events applied together at one trigger."""

    id: str
    """The group's name, or the single event's id."""
    events: tuple[Event, ...]
    trigger: Trigger

    @property
    def kind(self) -> str:
        return self.events[0].kind


def trigger_of(event: Event) -> Trigger:
    if event.trigger == "time":
        return TimeTrigger(event.time)
    if event.trigger == "perigee":
        return PerigeeTrigger(after=event.time)
    return AlignmentTrigger(end1_up=event.trigger == "end1_up", after=event.time)


def payload_velocity_spec(velocity: Velocity) -> PayloadVelocity:
    if velocity.mode == "inertial":
        assert velocity.vector is not None  # the schema requires it
        return InertialVelocity((velocity.vector[0], velocity.vector[1]))
    if velocity.mode == "relative":
        assert velocity.vector is not None
        return RelativeVelocity((velocity.vector[0], velocity.vector[1]))
    if velocity.mode == "ideal":
        return IdealCapture(dv=velocity.dv, alpha=velocity.alpha)
    assert velocity.apogee is not None
    return ArrivalOrbit(velocity.apogee)


def group_events(events: Sequence[Event]) -> list[EventGroup]:
    """Groups in the order their first event appears; members must agree on trigger and kind of impulse."""
    grouped: dict[str, list[Event]] = {}
    for event in events:
        grouped.setdefault(event.group or event.id, []).append(event)
    return [EventGroup(key, tuple(members), trigger_of(members[0])) for key, members in grouped.items()]


def apply_group(plant: Plant[StateT], state: StateT, group: EventGroup) -> Outcome[StateT]:
    """Apply a group at ``state``; raises :class:`~tether_ros.core.errors.EventRefusedError` naming the problem."""
    if group.kind == "capture":
        captures = []
        for event in group.events:
            assert event.mass is not None  # the schema requires mass and velocity of a capture
            assert event.velocity is not None
            captures.append(Capture(event.end, event.mass, payload_velocity_spec(event.velocity), event.add_mass))
        return plant.capture(state, captures, group.id)
    kind = EventKind.LOSS if group.kind == "loss" else EventKind.RELEASE
    releases = [
        Release(
            event.end,
            mass=event.mass,
            fraction=event.fraction,
            separation_velocity=(event.separation_velocity[0], event.separation_velocity[1]),
            kind=kind,
        )
        for event in group.events
    ]
    return plant.release(state, releases, group.id)
