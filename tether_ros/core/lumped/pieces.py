"""The free chains a cut leaves (a ``sever``, :mod:`~tether_ros.core.lumped.sever`): their sums and their
released body.

A free chain is the points outboard of a broken segment (``Chain.free_chains``): they stay in the state and the
right-hand side moves them under gravity and their own segments' tensions, beside the tether, but the tether's
sums (energies, momenta, centre of mass, spin inertia: ``energies``, ``kinematics``, ``outputs``) leave them out.
The balances of all pieces add these (``tests/core/lumped/test_sever.py``); ``/tether/orbit`` carries each free
chain as a released body, the two-body orbit of its centre of mass at the cut.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tether_ros.core.lumped.chain import Chain
from tether_ros.core.lumped.layout import LumpedState
from tether_ros.core.physics.released import ReleasedBody
from tether_ros.core.records.arrays import FloatArray


@dataclass(frozen=True)
class PieceSums:
    """The sums of one free chain at one instant (frame "eci")."""

    mass: float
    """kg."""
    com_position: FloatArray
    """m."""
    com_velocity: FloatArray
    """m/s."""
    angular_momentum: float
    """kg m^2/s about Earth's centre."""
    kinetic_energy: float
    """J."""
    gravity_energy: float
    """J, point-mass gravity of its points."""
    elastic_energy: float
    """J, of its own segments."""
    spin_inertia: float
    """kg m^2, about its centre of mass."""
    spin_rate: float
    """rad/s, its angular momentum about its centre of mass over its spin inertia."""

    @property
    def energy(self) -> float:
        """J, kinetic plus potential (gravity and elastic)."""
        return self.kinetic_energy + self.gravity_energy + self.elastic_energy


def piece_sums(chain: Chain, state: LumpedState, points: tuple[int, int]) -> PieceSums:
    """The sums of the points ``first..last`` (inclusive) and the segments between them."""
    first, last = points
    span = slice(first, last + 1)
    masses = chain.point_masses[span]
    positions, velocities = state.positions[span], state.velocities[span]
    mass = float(masses.sum())
    com_r, com_v = masses @ positions / mass, masses @ velocities / mass
    relative, relative_rates = positions - com_r, velocities - com_v
    inertia = float(masses @ (relative[:, 0] ** 2 + relative[:, 1] ** 2))
    own = float(masses @ (relative[:, 0] * relative_rates[:, 1] - relative[:, 1] * relative_rates[:, 0]))
    vectors = np.diff(state.offsets[span], axis=0)
    stretch = np.maximum(np.hypot(vectors[:, 0], vectors[:, 1]) - chain.rest_length, 0.0)
    return PieceSums(
        mass=mass,
        com_position=com_r,
        com_velocity=com_v,
        angular_momentum=float(masses @ (positions[:, 0] * velocities[:, 1] - positions[:, 1] * velocities[:, 0])),
        kinetic_energy=0.5 * float(masses @ (velocities[:, 0] ** 2 + velocities[:, 1] ** 2)),
        gravity_energy=-chain.mu * float(masses @ (1.0 / np.hypot(positions[:, 0], positions[:, 1]))),
        elastic_energy=0.5 * float(chain.segment_stiffness[first:last] @ (stretch * stretch)),
        spin_inertia=inertia,
        spin_rate=own / inertia if inertia > 0.0 else 0.0,
    )


def free_chain_sums(chain: Chain, state: LumpedState) -> tuple[PieceSums, ...]:
    """The sums of every free chain of ``chain`` (``Chain.free_chains``' order)."""
    return tuple(piece_sums(chain, state, points) for points in chain.free_chains())


def released_chain(chain: Chain, state: LumpedState, points: tuple[int, int], end: int, body_id: str) -> ReleasedBody:
    """The free chain ``points`` cut off end ``end``'s sub-span, as a released body: its mass, its centre of
    mass's position and velocity, its axis (from the centre to its outer tip), spin and spin inertia about its
    centre, and its material length (from the broken segment's middle to the tip)."""
    sums = piece_sums(chain, state, points)
    first, last = points
    outer = last if end == 1 else first
    axis = state.positions[outer] - sums.com_position
    return ReleasedBody(
        id=body_id,
        end=end,
        mass=sums.mass,
        release_time=state.time,
        position=sums.com_position,
        velocity=sums.com_velocity,
        mu=chain.mu,
        attitude=math.atan2(float(axis[1]), float(axis[0])),
        attitude_rate=sums.spin_rate,
        length=(last - first + 0.5) * chain.rest_length,
        spin_inertia=sums.spin_inertia,
    )
