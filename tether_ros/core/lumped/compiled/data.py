"""What the compiled kernels are given: one chain's numbers and one layout's indices, as plain arrays.

Scalars go in two small arrays, floats and integers, at the positions the ``F_*`` and ``I_*`` constants name
(numba reads module constants as compile-time constants); the vector's indices come from the layout
(:attr:`~tether_ros.core.lumped.layout.LumpedLayout.kernel_indices`), the point order (facility, tips) from
the chain. This module does not import numba.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from tether_ros.core.lumped.chain import Chain
from tether_ros.core.lumped.clamp import CLAMP_CORE
from tether_ros.core.lumped.forces import CHORD_FLOOR
from tether_ros.core.lumped.layout import KernelIndices, LumpedLayout
from tether_ros.core.physics.model import MotorReaction
from tether_ros.core.records.arrays import FloatArray

REACTION_CODES = {MotorReaction.INERTIAL: 0, MotorReaction.LVLH: 1, MotorReaction.OUTRIGGER: 2}
"""The motor reaction as the kernels branch on it."""
INERTIAL = REACTION_CODES[MotorReaction.INERTIAL]
LVLH = REACTION_CODES[MotorReaction.LVLH]
OUTRIGGER = REACTION_CODES[MotorReaction.OUTRIGGER]

# Positions in KernelData.floats.
F_MU, F_REST_LENGTH, F_ROOT_STIFFNESS, F_ROOT_DAMPING, F_ROTOR_INERTIA, F_OUTRIGGER_INERTIA = range(6)
F_GRAVITY_SHARE, F_SMALLEST_CHORD_SQUARED, F_CLAMP_CORE_SQUARED, F_TOTAL_MASS = range(6, 10)
FLOAT_COUNT = 10
# Positions in KernelData.integers.
I_FACILITY, I_CHORD_NODE, I_END2_TIP, I_REACTION, I_OUTRIGGER, I_FUSED_ABS = range(6)
I_END1_TIP, I_END1_CLAMPED, I_END2_CLAMPED = range(6, 9)
"""The tether's points run from end 2's tip to end 1's (all of them uncut); a clamp is held unless its root
segment is cut (``Chain.attached``, ``Chain.clamped``); the chord node is ``Chain.chord``'s."""
INTEGER_COUNT = 9
# Positions in KernelIndices.scalars (layout.SCALAR_COMPONENTS).
S_ROTOR_ANGLE, S_ROTOR_RATE, S_OUTRIGGER_ANGLE, S_OUTRIGGER_RATE = range(4)
S_THETA, S_CHORD_ANGLE, S_MOTOR_WORK, S_AXIAL_WORK, S_DISSIPATED = range(4, 9)
# The right-hand side's arrays packed (KernelData.packed): parts of the integer array, then of the float one.
P_POSITIONS, P_VELOCITIES, P_COORDINATES, P_RATES, P_SCALARS, P_INTEGERS = range(6)
P_FLOATS, P_INVERSE_MASSES, P_STIFFNESS, P_DAMPING, P_RIGGER_MU_MASSES, P_RIGGER_OFFSETS = range(6)
PACKED_FLOAT_BOUNDS = 7
"""Where the float parts' boundaries start in the packed integer array (after the integer parts' seven)."""


@dataclass(frozen=True, eq=False)
class KernelData:
    """The arrays every kernel of one plant takes (read-only)."""

    indices: KernelIndices
    floats: FloatArray
    """At the ``F_*`` positions."""
    integers: NDArray[np.intp]
    """At the ``I_*`` positions."""
    point_masses: FloatArray
    gravity_masses: FloatArray
    """kg, the point masses with the facility's own (an outrigger's gravity acts at its own points)."""
    inverse_masses: FloatArray
    segment_stiffness: FloatArray
    """N/m, EA_k / L0."""
    segment_damping: FloatArray
    rigger_masses: FloatArray
    """kg, the outrigger's gravity points (empty without one)."""
    rigger_mu_masses: FloatArray
    """m^3/s^2, mu times each (the right-hand side's product, computed once as the Python path does)."""
    rigger_offsets: FloatArray

    @classmethod
    def of(cls, chain: Chain, layout: LumpedLayout, fused_abs: bool) -> KernelData:
        """The data of ``chain`` in ``layout``; ``fused_abs``: numpy's complex ``abs`` uses an FMA."""
        facility = chain.facility_index
        rigger = chain.outrigger
        floats = np.zeros(FLOAT_COUNT)
        floats[F_MU] = chain.mu
        floats[F_REST_LENGTH] = chain.rest_length
        floats[F_ROOT_STIFFNESS] = chain.root_stiffness
        floats[F_ROOT_DAMPING] = chain.root_damping
        floats[F_ROTOR_INERTIA] = chain.rotor_inertia
        floats[F_OUTRIGGER_INERTIA] = 0.0 if rigger is None else rigger.inertia
        floats[F_GRAVITY_SHARE] = chain.own_facility_mass / float(chain.point_masses[facility])
        floats[F_SMALLEST_CHORD_SQUARED] = (CHORD_FLOOR * chain.rest_length) ** 2
        floats[F_CLAMP_CORE_SQUARED] = (CLAMP_CORE * chain.rest_length) ** 2
        floats[F_TOTAL_MASS] = float(chain.point_masses[chain.attached].sum())  # numpy's pairwise sum, as com_vectors
        gravity_masses = np.array(chain.point_masses, dtype=np.float64)
        if rigger is not None:
            gravity_masses[facility] = chain.own_facility_mass
        integers = np.zeros(INTEGER_COUNT, dtype=np.intp)
        integers[I_FACILITY] = facility
        integers[I_CHORD_NODE] = chain.chord[0]
        integers[I_END1_TIP] = chain.tip_indices[1]
        integers[I_END2_TIP] = chain.tip_indices[2]
        held = {side for side, _ in chain.clamped}
        integers[I_END1_CLAMPED] = 1.0 in held
        integers[I_END2_CLAMPED] = -1.0 in held
        integers[I_REACTION] = REACTION_CODES[chain.reaction]
        integers[I_OUTRIGGER] = rigger is not None
        integers[I_FUSED_ABS] = fused_abs
        empty = np.zeros(0)
        rigger_masses = empty if rigger is None else np.ascontiguousarray(rigger.masses, dtype=np.float64)
        rigger_offsets = empty if rigger is None else np.ascontiguousarray(rigger.offsets, dtype=np.float64)
        arrays = (
            floats, integers, np.ascontiguousarray(chain.point_masses, dtype=np.float64), gravity_masses,
            1.0 / chain.point_masses,
            np.ascontiguousarray(chain.segment_stiffness, dtype=np.float64),
            np.ascontiguousarray(chain.segment_damping, dtype=np.float64), rigger_masses, chain.mu * rigger_masses,
            rigger_offsets,
        )  # fmt: skip
        return cls(layout.kernel_indices, *arrays)

    @cached_property
    def packed(self) -> tuple[NDArray[np.intp], FloatArray]:
        """The right-hand side's arrays in one integer array and one float one, each part flattened at the
        ``P_*`` positions: a kernel called from Python then takes two arguments instead of twelve (numba's
        dispatcher costs about 0.1 us an argument, half of a call). The integer array starts with the integer
        parts' boundaries in it, then (from :data:`PACKED_FLOAT_BOUNDS`) the float parts' in the float one."""
        indices = self.indices
        integer_parts = (indices.positions, indices.velocities, indices.coordinates, indices.rates, indices.scalars,
                         self.integers)  # fmt: skip
        float_parts = (self.floats, self.inverse_masses, self.segment_stiffness, self.segment_damping,
                       self.rigger_mu_masses, self.rigger_offsets)  # fmt: skip
        header = len(integer_parts) + 1 + len(float_parts) + 1
        integer_bounds = header + np.cumsum([0, *(part.size for part in integer_parts)])
        float_bounds = np.cumsum([0, *(part.size for part in float_parts)])
        integers = np.concatenate([integer_bounds, float_bounds, *(np.ravel(part) for part in integer_parts)])
        floats = np.concatenate([np.ravel(part) for part in float_parts])
        packed = (np.ascontiguousarray(integers, dtype=np.intp), np.ascontiguousarray(floats, dtype=np.float64))
        for array in packed:
            array.flags.writeable = False
        return packed
