"""The lumped model's rule for a cut (docs/flexible.md section 3): the segment the cut falls in breaks for good,
so a sub-span keeps whole segments and a cut of its root segment (an ``at`` below ``1/n``) is a root cut, after
which no event is taken at that end. :mod:`~tether_ros.core.lumped.sever` cuts the chain with it, and the
load-time replay of a scenario's events (:class:`LumpedCuts`, the model's ``cut_rule``) follows it.

Light (no numpy): the scenario schema reads it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from tether_ros.core.errors import EventRefusedError
from tether_ros.core.lumped.settings import LumpedParameterError
from tether_ros.core.physics.cut_rules import CONTINUOUS_CUTS, CutRule
from tether_ros.core.physics.event_specs import Sever
from tether_ros.core.physics.model import EndBody

if TYPE_CHECKING:
    from tether_ros.core.lumped.spec import LumpedTether

FACILITY_COORDINATE_M = 0.0
"""The lumped facility sits at the tether's middle (``core/lumped/initial.py`` refuses another ``z``)."""


def cut_segment(at: float, count: int) -> int:
    """The segment a cut at ``at`` breaks, counted from the root (0) of the ``count`` segments its sub-span has
    left: the ``floor(at n)``-th, which is also how many segments are left after it."""
    return min(math.floor(at * count), count - 1)


def check_joined(end: int, count: int) -> None:
    """Refuse an event at end ``end`` whose sub-span has ``count`` = 0 segments left: it was cut at its root."""
    if count == 0:
        raise EventRefusedError("end", f"end {end}'s sub-span was cut at its root: no tether is left at end {end}")


@dataclass(frozen=True)
class LumpedCuts:
    """The rule on the replay's material coordinates: a sub-span of ``|tip|`` m holds ``|tip| / rest_length``
    whole segments."""

    segments: int
    """Per sub-span, uncut (N)."""
    rest_length: float
    """m, a segment's (``half_length / N``)."""

    def _count(self, tip: float) -> int:
        return round(abs(tip - FACILITY_COORDINATE_M) / self.rest_length)

    def check_joined(self, end: int, z: float, tip: float) -> None:
        check_joined(end, self._count(tip))

    def cut_coordinate(self, sever: Sever, z: float, tip: float, body: EndBody) -> float:
        count = self._count(tip)
        check_joined(sever.end, count)
        left = cut_segment(sever.at, count)
        return FACILITY_COORDINATE_M + left / count * (tip - FACILITY_COORDINATE_M)

    def cuts_root(self, sever: Sever) -> bool:
        return cut_segment(sever.at, self.segments) == 0  # then on any shorter sub-span too


def lumped_cuts(section: LumpedTether) -> CutRule:
    """The rule of ``section``'s tether: its segments per sub-span and their rest length. Settings the model
    refuses (``segments: 0``) are refused by the build, naming the key; until then the line is cut where ``at``
    says."""
    try:
        segments = section.settings().segments
    except LumpedParameterError:
        return CONTINUOUS_CUTS
    return LumpedCuts(segments, section.half_length / segments)
