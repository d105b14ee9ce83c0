"""A tether that breaks by itself (the lumped model at its strength, ``tether.break_at_strength``, issue 27): a
plant that declares a watch, which the run adds to its scheduled triggers, and the events it applies when the
watch fires (a ``sever`` where the line broke), reported under :data:`STRENGTH_BREAK_ID`."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

from tether_ros.core.physics.event_specs import PayloadEvent
from tether_ros.core.run.triggers import ConditionTrigger

STRENGTH_BREAK_ID = "strength_break"
"""The id of a break at the line's strength (its released body's is ``strength_break.end1``); a second break
in one run is ``strength_break_2``, and so on."""


def break_id(earlier: int) -> str:
    """The id of a break after ``earlier`` others."""
    return STRENGTH_BREAK_ID if earlier == 0 else f"{STRENGTH_BREAK_ID}_{earlier + 1}"


@runtime_checkable
class BreakingPlant(Protocol):
    """A plant whose line can break by itself."""

    def strength_watch(self) -> ConditionTrigger | None:
        """The trigger whose root is a break (the same object for the plant's life), or None: it does not break.
        Its condition is the line's largest stress over its strength, less 1 (:class:`StrengthPeak` reads it)."""
        ...

    def strength_breaks(self, state: Any) -> Sequence[PayloadEvent]:
        """The events of the break located at ``state``."""
        ...


@dataclass
class StrengthPeak:
    """The largest stress over strength of a run's line (issue 27's sweeps: how near each case came to breaking).

    Below the strength, its strength watches' values wherever the solver evaluated them: at the end of every
    natural step and at the points the location of a trigger tries inside one (so the step that carries the
    run past a located event, before the run goes back to its instant, counts too: at most one solver step of
    the motion without the event). A value at or past the strength is a break's crossing, which the run
    locates and applies: the peak is then the strength itself, at the break (:meth:`broke`). The peak between
    two steps is not seen, as the break itself does not see it.
    """

    ratio: float = -math.inf
    """1, the largest stress over the strength (-inf: never evaluated; 1: the line broke)."""
    time: float = math.nan
    """s, when (the first break's instant once it broke)."""

    @property
    def seen(self) -> bool:
        return self.ratio > -math.inf

    def broke(self, time: float) -> None:
        """The line broke at ``time`` (s): its stress reached the strength there."""
        if self.ratio < 1.0:
            self.ratio, self.time = 1.0, time


def peak_watched(watch: ConditionTrigger, peak: StrengthPeak) -> ConditionTrigger:
    """``watch`` with its values below the strength kept in ``peak`` when they are its largest."""
    condition = watch.condition

    def watched(state: Any) -> float:
        value = condition(state)
        if value < 0.0 and value + 1.0 > peak.ratio:  # at or past 0: a crossing, located and applied as a break
            peak.ratio, peak.time = value + 1.0, float(state.time)
        return value

    return ConditionTrigger(watched, watch.direction, watch.after)
