"""A scenario's events replayed on its end bodies where their order is known, before anything runs.

The core refuses an impossible event when its trigger comes (a loss of more than an end holds, a release of
an end with no payload, a capture onto a held payload without ``add_mass``, a group acting twice on one
end, a cut with nothing beyond it or leaving no tether, a cut of a tether the facility slides along): the run
then ends ``event_refused`` (exit 1) after everything before it has run. Where the schedule fixes the order,
the same rules (:mod:`tether_ros.core.physics.event_specs`) are applied here to the masses and the
sub-spans' tips alone, with the model's own rule for cuts (its ``cut_rule``,
:mod:`tether_ros.core.physics.cut_rules`: the rigid line is cut where ``at`` says, the lumped one at the segment
the cut falls in; the facility stays where it starts on the tether: a cut needs no axial drive), so such a
scenario is refused at load (exit 2) naming the event:

- every sever that can come (its ``time`` within the run): not with the axial drive;
- within every group, whatever its trigger: its events act on distinct ends; cuts of both roots (by the
  model's rule, whatever came before) leave no tether;
- the time-triggered groups in the order the run applies them (by time on the steps' nanosecond grid, then
  by first appearance, as :class:`~tether_ros.core.run.loop.Run` does), up to the first instant a root-triggered
  group (perigee, alignment) could fire, which is after its ``time``; those that come after the run's end
  never come.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from tether_ros.core.errors import EventRefusedError
from tether_ros.core.physics.cut_rules import CutRule
from tether_ros.core.physics.event_specs import (
    PayloadEvent,
    Sever,
    check_distinct_ends,
    check_held_facility,
    check_tether_left,
)
from tether_ros.core.physics.model import EndBody
from tether_ros.core.run.triggers import ARMING_DELAY_S, on_the_step_grid
from tether_ros.core.scenario.keys import event_key
from tether_ros.core.scenario.sections import Event, KeyedValueError


def check_event_order(
    bodies: tuple[EndBody, EndBody],
    tips: tuple[float, float],
    z: float,
    events: Sequence[Event],
    duration: float,
    axial_drive: bool,
    cuts: CutRule,
) -> None:
    """Refuse (:class:`KeyedValueError` naming the event) what the schedule makes impossible, as above.

    ``bodies`` are the end bodies at the start (end 1, end 2), ``tips`` the material coordinates of the ends of
    their sub-spans (``half_length``, ``-half_length``) and ``z`` the facility's, in m (it stays there: a cut
    needs no axial drive); ``duration`` the run's, in s; ``axial_drive`` the scenario's; ``cuts`` the tether
    model's rule for cuts.
    """
    groups: dict[str, list[Event]] = {}
    for event in events:
        groups.setdefault(event.group or event.id, []).append(event)
        if isinstance(event.core(), Sever) and event.time <= duration:
            _refused_as(event, "", check_held_facility, axial_drive)
    for name, members in groups.items():
        _check_group(name, members, cuts)
    earliest_root = min(
        (members[0].time + ARMING_DELAY_S for members in groups.values() if members[0].trigger != "time"),
        default=math.inf,
    )
    timed = [
        (on_the_step_grid(members[0].time), order, members)
        for order, members in enumerate(groups.values())
        if members[0].trigger == "time"
    ]
    replay = _Replay(cuts, {1: bodies[0], 2: bodies[1]}, {1: tips[0], 2: tips[1]}, z)
    for time, _, members in sorted(timed, key=lambda item: (item[0], item[1])):
        if not (time < earliest_root and time <= duration):
            break
        replay.apply(members)


@dataclass
class _Replay:
    """The end bodies and sub-spans' tips as the timed events leave them, and the cut that took each end's body.

    The tips move by the model's rule (``rule``: the rigid cut's own arithmetic, so that a cut it takes the run
    takes too, to the last bit; the lumped cut's whole segments).
    """

    rule: CutRule
    held: dict[int, EndBody]
    tips: dict[int, float]
    z: float
    cut_by: dict[int, str] = field(default_factory=dict)

    def apply(self, group: Sequence[Event]) -> None:
        """One group's events (all at one instant), each on the bodies and tips left by those before."""
        for event in group:
            core = event.core()
            end = core.end
            try:
                self.rule.check_joined(end, self.z, self.tips[end])
                if isinstance(core, Sever):
                    self.tips[end] = self.rule.cut_coordinate(core, self.z, self.tips[end], self.held[end])
                self.held[end] = core.body_after(self.held[end])
            except EventRefusedError as error:
                raise KeyedValueError(event_key(event.id), f"at t = {event.time} s: {self._why(error, core)}") from None
            if isinstance(core, Sever):
                self.cut_by[end] = event.id
            else:
                self.cut_by.pop(end, None)  # a capture since: what the end holds did not come with the cut
        _refused_as(group[-1], f"at t = {group[-1].time} s: ", check_tether_left, *self.tips.values())

    def _why(self, error: EventRefusedError, core: PayloadEvent) -> str:
        if core.end not in self.cut_by:
            return error.reason
        what = "sub-span and body" if isinstance(core, Sever) else "body"
        return f"{error.reason} (its {what} left with {self.cut_by[core.end]!r})"


def _refused_as(event: Event, prefix: str, rule: Callable[..., None], *arguments: Any) -> None:
    """``rule(*arguments)``; its refusal as a :class:`KeyedValueError` naming ``event``, after ``prefix``."""
    try:
        rule(*arguments)
    except EventRefusedError as error:
        raise KeyedValueError(event_key(event.id), f"{prefix}{error.reason}") from None


def _check_group(name: str, members: Sequence[Event], rule: CutRule) -> None:
    try:
        check_distinct_ends([event.end for event in members])
    except EventRefusedError as error:
        ends = [event.end for event in members]
        again = next(event for index, event in enumerate(members) if event.end in ends[:index])
        raise KeyedValueError(event_key(again.id), f"group {name!r}: {error.reason}") from None
    cuts = {core.end: core for core in (event.core() for event in members) if isinstance(core, Sever)}
    if len(cuts) == 2 and all(rule.cuts_root(cut) for cut in cuts.values()):
        # Whatever the sub-spans were before, cuts of both roots leave the tether [z, z]: none of it.
        _refused_as(members[-1], f"group {name!r}: ", check_tether_left, 0.0, 0.0)
