"""Breaking at strength (``tether.break_at_strength``, issue 27): a segment whose stress reaches the line's
strength breaks at that instant, as a cut (:mod:`~tether_ros.core.lumped.sever`).

The run watches ``max_k(T_k / A_k) / sigma - 1`` over the tether's segments (those still joined to the
facility; a free chain's are not watched) as a root trigger, rising through 0: the integrator locates the
instant to rounding like any trigger's (``core/run/integrator.py``), and there the segment with the largest
stress breaks, a ``sever`` at its end and place (``at`` the middle of that segment along what is left of its
sub-span), reported with the run's id for a break (``core/run/breaking.py``).

The driver evaluates the watch at every solver step, so it reads the stress straight from the integrator's
vector (``ConditionTrigger.on_vector``): with the Python kernels :class:`VectorStress`, with the compiled ones
``compiled.stress``, each the tensions of the plant's ``point_sums`` of the unpacked state, to the bit.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from tether_ros.core.lumped.chain import Chain
from tether_ros.core.lumped.cut_rule import cut_segment
from tether_ros.core.lumped.forces import segments
from tether_ros.core.lumped.layout import LumpedLayout, LumpedState
from tether_ros.core.physics.event_specs import Sever
from tether_ros.core.records.arrays import FloatArray
from tether_ros.core.run.triggers import ARMING_DELAY_S, ConditionTrigger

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


WATCHED_FROM_S = -ARMING_DELAY_S
"""s, the watch's ``after``: armed from t = 0 on. A watch is no event scheduled at an instant, which waits for the
arming delay: armed 1 us into the run, it split the run's first control step there (a new solver from 1 us,
``integrator.advance``), and a line that never broke integrated differently from the same line unwatched."""
LargestStress = Callable[[FloatArray], float]
"""Pa, the tether's largest stress in the state an integrator's vector holds."""


class VectorStress:
    """The tether's largest stress in the state a vector of ``layout`` holds, without unpacking it: the offsets
    ``LumpedLayout.unpack`` gives, through the Python kernels' ``forces.segments`` (as ``outputs.point_sums``)."""

    def __init__(self, chain: Chain, layout: LumpedLayout) -> None:
        indices = layout.kernel_indices
        self._chain = chain
        self._positions, self._velocities = indices.positions, indices.velocities
        self._facility = layout.segments_per_span

    def __call__(self, vector: FloatArray) -> float:
        offsets, rates = vector[self._positions], vector[self._velocities]  # fancy indexing: copies
        offsets[self._facility] = 0.0
        rates[self._facility] = 0.0
        return float(np.max(stresses(self._chain, segments(self._chain, offsets, rates).tensions)))


def strength_watch(plant: LumpedPlant, strength: float, largest: LargestStress) -> ConditionTrigger:
    """The trigger of a break at ``strength``: :func:`overstress` rising through 0, of the state and, with
    ``largest`` (the plant's kernels'), of the integrator's vector."""
    return ConditionTrigger(
        lambda state: overstress(plant, state, strength), direction=1, after=WATCHED_FROM_S,
        on_vector=lambda _time, vector: largest(vector) / strength - 1.0,
    )  # fmt: skip


def weakest(plant: LumpedPlant, state: LumpedState) -> tuple[int, float]:
    """The segment (in point order) with the largest stress, and that stress, Pa."""
    chain = plant.chain
    stress = stresses(chain, plant.point_sums(state).tensions)
    index = int(np.argmax(stress))
    return chain.attached_segments.start + index, float(stress[index])


def break_at(chain: Chain, segment: int) -> Sever:
    """The cut that breaks ``segment``: its end, and ``at`` its middle along what is left of that sub-span (the
    ``floor(at n)``-th of its ``n`` segments, :func:`~tether_ros.core.lumped.cut_rule.cut_segment`)."""
    facility = chain.facility_index
    end = 1 if segment >= facility else 2
    count = abs(chain.tip_indices[end] - facility)
    along = segment - facility if end == 1 else facility - 1 - segment
    at = (along + 0.5) / count
    assert cut_segment(at, count) == along  # a half-integer over count: far from the floor's steps
    return Sever(end, at)
