"""A tether that breaks by itself (the lumped model at its strength, ``tether.break_at_strength``, issue 27): a
plant that declares a watch, which the run adds to its scheduled triggers, and the events it applies when the
watch fires (a ``sever`` where the line broke), reported under :data:`STRENGTH_BREAK_ID`."""

from __future__ import annotations

from collections.abc import Sequence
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
        """The trigger whose root is a break (the same object for the plant's life), or None: it does not break."""
        ...

    def strength_breaks(self, state: Any) -> Sequence[PayloadEvent]:
        """The events of the break located at ``state``."""
        ...
