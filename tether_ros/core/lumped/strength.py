"""Breaking at strength (``tether.break_at_strength``, issue 27): a segment whose stress reaches the line's
strength breaks at that instant, as a cut (:mod:`~tether_ros.core.lumped.sever`).

The run watches ``max_k(T_k / A_k) / sigma - 1`` over the tether's segments (those still joined to the
facility; a free chain's are not watched) as a root trigger, rising through 0: the integrator locates the
instant to rounding like any trigger's (``core/run/integrator.py``), and there the segment with the largest
stress breaks, a ``sever`` at its end and place (``at`` the middle of that segment along what is left of its
sub-span), reported with the run's id for a break (``core/run/breaking.py``).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from tether_ros.core.lumped.chain import Chain
from tether_ros.core.lumped.layout import LumpedState
from tether_ros.core.physics.event_specs import Sever
from tether_ros.core.records.arrays import FloatArray

if TYPE_CHECKING:
    from tether_ros.core.lumped.plant import LumpedPlant


def stresses(chain: Chain, tensions: FloatArray) -> FloatArray:
    """Pa, each of the tether's segments' (``Chain.attached_segments``) tension over its cross-section."""
    attached = chain.attached_segments
    stress: FloatArray = tensions[attached] / chain.segment_areas[attached]
    return stress


def overstress(plant: LumpedPlant, state: LumpedState, strength: float) -> float:
    """1, the tether's largest stress over ``strength``, less 1: its root is the break."""
    return float(np.max(stresses(plant.chain, plant.point_sums(state).tensions))) / strength - 1.0


def weakest(plant: LumpedPlant, state: LumpedState) -> tuple[int, float]:
    """The segment (in point order) with the largest stress, and that stress, Pa."""
    chain = plant.chain
    stress = stresses(chain, plant.point_sums(state).tensions)
    index = int(np.argmax(stress))
    return chain.attached_segments.start + index, float(stress[index])


def break_at(chain: Chain, segment: int) -> Sever:
    """The cut that breaks ``segment``: its end, and ``at`` its middle along what is left of that sub-span (the
    ``floor(at n)``-th of its ``n`` segments, :func:`~tether_ros.core.lumped.sever.severed_segment`)."""
    facility = chain.facility_index
    end = 1 if segment >= facility else 2
    count = abs(chain.tip_indices[end] - facility)
    along = segment - facility if end == 1 else facility - 1 - segment
    at = (along + 0.5) / count
    assert math.floor(at * count) == along  # a half-integer over count: far from the floor's steps
    return Sever(end, at)
