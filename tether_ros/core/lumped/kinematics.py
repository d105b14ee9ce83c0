"""Where the lumped tether is: the facility's polar state, the chord angle, the ends and the centre of mass.

Angles are continuous over turns, as the rigid model's are (the alignment triggers watch ``sin(psi / 2)``):
the facility's polar angle and the chord's inertial angle are exact atan2s of the points, on the branches of
their integrated counterparts (``theta`` and ``chord_angle``), which count the turns.

The triggers' two (the tether angle and the centre of mass) are also read straight from the integrator's
vector (:class:`VectorKinematics`), in the same arithmetic on the same numbers as from the unpacked state.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from tether_ros.core.lumped.chain import Chain
from tether_ros.core.lumped.layout import LumpedLayout, LumpedState
from tether_ros.core.records.arrays import FloatArray

TWO_PI = 2.0 * math.pi


def on_branch(angle: float, reference: float) -> float:
    """``angle`` plus the whole turns that bring it within half a turn of ``reference``."""
    return angle + TWO_PI * round((reference - angle) / TWO_PI)


@dataclass(frozen=True)
class PolarState:
    """The facility's polar coordinates (physics.md section 3) and their rates."""

    r: float
    theta: float
    r_dot: float
    theta_dot: float


def facility_polar(state: LumpedState) -> PolarState:
    """R, theta (on the integrated branch), R', theta' of the facility."""
    x, y = float(state.facility_position[0]), float(state.facility_position[1])
    vx, vy = float(state.facility_velocity[0]), float(state.facility_velocity[1])
    radius = math.hypot(x, y)
    return PolarState(
        r=radius,
        theta=on_branch(math.atan2(y, x), state.theta),
        r_dot=(x * vx + y * vy) / radius,
        theta_dot=(x * vy - y * vx) / (radius * radius),
    )


@dataclass(frozen=True)
class Chord:
    """The chord from the facility to end 1's tip node (:attr:`Chain.chord`): the lumped tether's ``psi``."""

    phi: float
    """rad, inertial angle (on the integrated chord angle's branch)."""
    spin_rate: float
    """rad/s, phi'."""
    length: float
    """m."""


def chord(chain: Chain, state: LumpedState) -> Chord:
    """The chord to end 1's tip node (after a cut at end 1's root, from end 2's tip node through the facility)."""
    tip, sign = chain.chord
    offset, rate = state.offsets[tip], state.offset_rates[tip]
    x, y = sign * float(offset[0]), sign * float(offset[1])
    vx, vy = sign * float(rate[0]), sign * float(rate[1])
    length_squared = x * x + y * y
    return Chord(
        phi=on_branch(math.atan2(y, x), state.chord_angle),
        spin_rate=(x * vy - y * vx) / length_squared,
        length=math.sqrt(length_squared),
    )


def tether_angle(chain: Chain, state: LumpedState) -> float:
    """rad, psi: the chord's angle from the facility's local vertical, continuous over turns."""
    return chord(chain, state).phi - facility_polar(state).theta


def end_vectors(chain: Chain, state: LumpedState, end: int) -> tuple[FloatArray, FloatArray]:
    """m, m/s: position and velocity of end ``end``'s tip node (frame "eci")."""
    if end not in (1, 2):
        raise ValueError(f"end must be 1 or 2, not {end!r}")
    tip = chain.tip_indices[end]
    return state.facility_position + state.offsets[tip], state.facility_velocity + state.offset_rates[tip]


def com_vectors(chain: Chain, state: LumpedState) -> tuple[FloatArray, FloatArray]:
    """m, m/s: position and velocity of the centre of mass of the tether's points (the outrigger's centre is
    the facility's; a free chain cut off is not the tether's)."""
    attached = chain.attached
    masses = chain.point_masses[attached]
    total = float(masses.sum())
    return (
        state.facility_position + masses @ state.offsets[attached] / total,
        state.facility_velocity + masses @ state.offset_rates[attached] / total,
    )


def linear_momentum(chain: Chain, state: LumpedState) -> FloatArray:
    """kg m/s, of every body of the tether."""
    attached = chain.attached
    momentum: FloatArray = chain.point_masses[attached] @ state.velocities[attached]
    return momentum


class VectorKinematics:
    """:func:`tether_angle` and :func:`com_vectors` of the state a vector of ``layout`` holds, without unpacking
    it: the driver evaluates the triggers at every solver step, where building a :class:`LumpedState` cost a
    fifth of a run. Equal to them to the bit (the same operations on the same values, ``LumpedLayout.unpack``'s)."""

    def __init__(self, chain: Chain, layout: LumpedLayout) -> None:
        indices = layout.kernel_indices
        self._facility = layout.segments_per_span
        self._positions, self._velocities = indices.positions, indices.velocities
        tip, self._sign = chain.chord
        self._tip = tuple(int(index) for index in indices.positions[tip])
        self._facility_xy = tuple(int(index) for index in indices.positions[self._facility])
        self._theta, self._chord_angle = layout.integral_start, layout.integral_start + 1
        self._attached = chain.attached
        self._masses = chain.point_masses[self._attached]
        self._total = float(self._masses.sum())

    def tether_angle(self, vector: FloatArray) -> float:
        """rad, psi of the state in ``vector`` (:func:`tether_angle`)."""
        sign = self._sign
        x, y = sign * float(vector[self._tip[0]]), sign * float(vector[self._tip[1]])
        phi = on_branch(math.atan2(y, x), float(vector[self._chord_angle]))
        facility_x, facility_y = float(vector[self._facility_xy[0]]), float(vector[self._facility_xy[1]])
        return phi - on_branch(math.atan2(facility_y, facility_x), float(vector[self._theta]))

    def com(self, vector: FloatArray) -> tuple[FloatArray, FloatArray]:
        """m, m/s: :func:`com_vectors` of the state in ``vector``."""
        offsets, rates = vector[self._positions], vector[self._velocities]  # fancy indexing: copies
        facility_position, facility_velocity = offsets[self._facility].copy(), rates[self._facility].copy()
        offsets[self._facility] = 0.0
        rates[self._facility] = 0.0
        attached = self._attached
        return (
            facility_position + self._masses @ offsets[attached] / self._total,
            facility_velocity + self._masses @ rates[attached] / self._total,
        )
