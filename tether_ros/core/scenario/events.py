"""A scenario's events replayed on its end bodies where their order is known, before anything runs.

The core refuses an impossible event when its trigger comes (a loss of more than an end holds, a release of
an end with no payload, a capture onto a held payload without ``add_mass``, a group acting twice on one
end): the run then ends ``event_refused`` (exit 1) after everything before it has run. Where the schedule
fixes the order, the same rules (:mod:`tether_ros.core.physics.event_specs`) are applied here to the masses alone,
so such a scenario is refused at load (exit 2) naming the event:

- within every group, whatever its trigger: its events act on distinct ends;
- the time-triggered groups in the order the run applies them (by time on the steps' nanosecond grid, then
  by first appearance, as :class:`~tether_ros.core.run.loop.Run` does), up to the first instant a root-triggered
  group (perigee, alignment) could fire, which is after its ``time``; those that come after the run's end
  never come. Among them, a ``sever`` of an end whose sub-span an earlier one cut at its root (``at: 0``) has
  nothing left to cut, and root cuts of both ends leave no tether (both models refuse either when it comes).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from tether_ros.core.errors import EventRefusedError
from tether_ros.core.physics.event_specs import check_distinct_ends
from tether_ros.core.physics.model import EndBody
from tether_ros.core.run.triggers import ARMING_DELAY_S, on_the_step_grid
from tether_ros.core.scenario.keys import event_key
from tether_ros.core.scenario.sections import Event, KeyedValueError


def check_event_order(bodies: tuple[EndBody, EndBody], events: Sequence[Event], duration: float) -> None:
    """Refuse (:class:`KeyedValueError` naming the event) what the schedule makes impossible, as above.

    ``bodies`` are the end bodies at the start (end 1, end 2); ``duration`` the run's, in s.
    """
    groups: dict[str, list[Event]] = {}
    for event in events:
        groups.setdefault(event.group or event.id, []).append(event)
    for name, members in groups.items():
        _check_distinct_ends(name, members)
    earliest_root = min(
        (members[0].time + ARMING_DELAY_S for members in groups.values() if members[0].trigger != "time"),
        default=math.inf,
    )
    timed = [
        (on_the_step_grid(members[0].time), order, members)
        for order, members in enumerate(groups.values())
        if members[0].trigger == "time"
    ]
    held = {1: bodies[0], 2: bodies[1]}
    rooted: dict[int, str] = {}
    """End to the id of the event that cut its sub-span at the root."""
    for time, _, members in sorted(timed, key=lambda item: (item[0], item[1])):
        if not (time < earliest_root and time <= duration):
            break
        for event in members:
            if event.kind == "sever":
                _check_sever(event, rooted)
            core = event.core()
            try:
                held[core.end] = core.body_after(held[core.end])
            except EventRefusedError as error:
                raise KeyedValueError(event_key(event.id), f"at t = {event.time} s: {error.reason}") from None


def _check_distinct_ends(name: str, members: Sequence[Event]) -> None:
    try:
        check_distinct_ends([event.end for event in members])
    except EventRefusedError as error:
        ends = [event.end for event in members]
        again = next(event for index, event in enumerate(members) if event.end in ends[:index])
        raise KeyedValueError(event_key(again.id), f"group {name!r}: {error.reason}") from None


def _check_sever(event: Event, rooted: dict[int, str]) -> None:
    """Refuse a cut of an end already cut at its root, and a root cut that leaves no tether (``rooted`` takes it)."""
    if event.end in rooted:
        raise KeyedValueError(
            f"{event_key(event.id)}.at",
            f"at t = {event.time} s: end {event.end}'s sub-span was cut at its root by event {rooted[event.end]!r}: "
            "nothing is left to cut",
        )
    if event.at == 0.0:
        other = 2 if event.end == 1 else 1
        if other in rooted:
            raise KeyedValueError(
                f"{event_key(event.id)}.at",
                f"at t = {event.time} s: with event {rooted[other]!r}'s cut of end {other} at its root, this cut "
                f"at end {event.end}'s root leaves no tether",
            )
        rooted[event.end] = event.id
