"""The strength watch's largest stress (``tether.break_at_strength``, :mod:`~tether_ros.core.lumped.strength`)
read straight from the integrator's vector, compiled: the driver evaluates it at every solver step, where
unpacking a state and taking all its sums cost more than the step itself.

Each segment's tension is the compiled outputs' (``sums.stretched_segment`` on the offsets ``LumpedLayout.unpack``
gives), so the largest stress equals the one of the state's :func:`~tether_ros.core.lumped.outputs.PointSums` to
the bit.
"""

from __future__ import annotations

import math

import numpy as np

from tether_ros.core.lumped.compiled.arithmetic import IntArray, kernel, relative_points, segment_span
from tether_ros.core.lumped.compiled.data import F_REST_LENGTH, I_END1_TIP, I_END2_TIP, I_FACILITY, KernelData
from tether_ros.core.lumped.compiled.sums import stretched_segment
from tether_ros.core.records.arrays import FloatArray


@kernel
def largest_stress(y: FloatArray, positions: IntArray, velocities: IntArray, floats: FloatArray, integers: IntArray,
                   stiffness: FloatArray, damping: FloatArray, areas: FloatArray) -> float:  # fmt: skip
    """Pa, the largest tension over cross-section of the tether's segments (a free chain's are not) in the state
    ``y`` (nan if any is nan, as numpy's ``max``)."""
    ox, oy, ovx, ovy = relative_points(y, positions, velocities, integers[I_FACILITY])
    rest_length = floats[F_REST_LENGTH]
    largest = -math.inf
    for segment in range(integers[I_END2_TIP], integers[I_END1_TIP]):
        dx, dy, wx, wy = segment_span(ox, oy, ovx, ovy, segment)
        _, tension = stretched_segment(dx, dy, wx, wy, stiffness[segment], damping[segment], rest_length)
        stress = tension / areas[segment]
        if stress > largest or stress != stress:  # a nan stays (nothing compares above it)
            largest = stress
    return largest


class CompiledStress:
    """``vector -> Pa``: :func:`largest_stress` of one plant's kernels and its segments' cross-sections."""

    def __init__(self, data: KernelData, areas: FloatArray) -> None:
        indices = data.indices
        self._arguments = (
            indices.positions, indices.velocities, data.floats, data.integers, data.segment_stiffness,
            data.segment_damping, np.ascontiguousarray(areas, dtype=np.float64),
        )  # fmt: skip

    def __call__(self, vector: FloatArray) -> float:
        return float(largest_stress(vector, *self._arguments))
