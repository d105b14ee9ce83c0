"""Invariants of the lumped model: energies (elastic included) and angular momentum about Earth's centre.

Of the tether (the points joined to the facility, ``Chain.attached``): a free chain cut off by a ``sever`` is
summed apart (:mod:`~tether_ros.core.lumped.pieces`).
"""

from __future__ import annotations

import math

import numpy as np

from tether_ros.core.lumped.chain import Chain
from tether_ros.core.lumped.clamp import clamp
from tether_ros.core.lumped.forces import segments
from tether_ros.core.lumped.layout import LumpedState


def kinetic_energy(chain: Chain, state: LumpedState) -> float:
    """J, of the points, the rotor and the outrigger's rotation."""
    attached = chain.attached
    velocities = state.velocities[attached]
    energy = float(chain.point_masses[attached] @ (velocities[:, 0] ** 2 + velocities[:, 1] ** 2))
    energy += chain.rotor_inertia * state.rotor_rate**2
    if chain.outrigger is not None:
        energy += chain.outrigger.inertia * state.outrigger_rate**2
    return 0.5 * energy


def gravity_energy(chain: Chain, state: LumpedState) -> float:
    """J, point-mass gravity of every point and of the outrigger's points."""
    attached = chain.attached
    positions = state.positions[attached]
    masses = chain.point_masses.copy()
    outrigger = chain.outrigger
    if outrigger is not None:
        masses[chain.facility_index] = chain.own_facility_mass
    energy = float(masses[attached] @ (1.0 / np.sqrt(positions[:, 0] ** 2 + positions[:, 1] ** 2)))
    if outrigger is not None:
        along = np.array([math.cos(state.outrigger_angle), math.sin(state.outrigger_angle)])
        points = state.facility_position + outrigger.offsets[:, None] * along
        energy += float(outrigger.masses @ (1.0 / np.sqrt(points[:, 0] ** 2 + points[:, 1] ** 2)))
    return -chain.mu * energy


def segment_elastic_energy(chain: Chain, state: LumpedState) -> float:
    """J, strain energy of the taut segments, ``EA (L - L0)^2 / (2 L0)``."""
    parts = segments(chain, state.offsets, state.offset_rates)
    attached = chain.attached_segments
    stretch = np.maximum(parts.lengths[attached] - chain.rest_length, 0.0)
    return 0.5 * float(chain.segment_stiffness[attached] @ (stretch * stretch))


def clamp_elastic_energy(chain: Chain, state: LumpedState) -> float:
    """J, of both root clamps, ``k_root delta^2 g / 2`` each (:func:`~tether_ros.core.lumped.forces.clamp`)."""
    rotor = (math.cos(state.rotor_angle), math.sin(state.rotor_angle))
    energy = 0.0
    for side, node in chain.clamped:
        energy += clamp(chain, side, state.offsets[node], state.offset_rates[node], rotor, state.rotor_rate).energy
    return energy


def elastic_energy(chain: Chain, state: LumpedState) -> float:
    """J, segments and clamps."""
    return segment_elastic_energy(chain, state) + clamp_elastic_energy(chain, state)


def potential_energy(chain: Chain, state: LumpedState) -> float:
    """J, gravity plus elastic energy."""
    return gravity_energy(chain, state) + elastic_energy(chain, state)


def angular_momentum(chain: Chain, state: LumpedState) -> float:
    """kg m^2/s about Earth's centre: the points' orbital moments, the rotor's and the outrigger's spin."""
    attached = chain.attached
    positions, velocities = state.positions[attached], state.velocities[attached]
    moment = float(
        chain.point_masses[attached] @ (positions[:, 0] * velocities[:, 1] - positions[:, 1] * velocities[:, 0])
    )
    moment += chain.rotor_inertia * state.rotor_rate
    if chain.outrigger is not None:
        moment += chain.outrigger.inertia * state.outrigger_rate
    return moment
