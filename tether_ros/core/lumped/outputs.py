"""Derived outputs of a lumped state (docs/flexible.md section 4) and what the controller measures of them.

The ``TetherState`` fields keep their meanings: ``r``, ``theta`` and their rates are the facility's; ``psi``,
``psi_dot`` and ``spin_rate`` are read from the chord from the facility to end 1's tip node; ``z`` is 0 (no
axial drive) and ``beta`` the outrigger's angle from the local vertical (0 without one). Root loads are the
tensions of the two root segments; energies include the segments' and clamps' elastic energy.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, NamedTuple

import numpy as np

from tether_ros.core.lumped.chain import Chain
from tether_ros.core.lumped.energies import angular_momentum, elastic_energy, gravity_energy, kinetic_energy
from tether_ros.core.lumped.forces import segments, stator_rate
from tether_ros.core.lumped.kinematics import Chord, PolarState, chord, com_vectors, end_vectors, facility_polar
from tether_ros.core.lumped.layout import LumpedState
from tether_ros.core.physics.model import Configuration
from tether_ros.core.physics.tether import line_moments
from tether_ros.core.records.arrays import FloatArray, vector3
from tether_ros.core.records.controls import Controls
from tether_ros.core.records.loads import RootLoad
from tether_ros.core.records.outputs import TetherOutputs, shared_fields
from tether_ros.core.run.feedback import ControlInputs


class PointSums(NamedTuple):
    """What the outputs need of every point and segment at one state: computed once a step, by
    :func:`point_sums` (numpy) or by the compiled kernels (``compiled.sums``)."""

    kinetic_energy: float
    """J (:func:`~tether_ros.core.lumped.energies.kinetic_energy`)."""
    gravity_energy: float
    """J."""
    elastic_energy: float
    """J, the segments' and the clamps'."""
    angular_momentum: float
    """kg m^2/s about Earth's centre."""
    spin_inertia: float
    """kg m^2 (:func:`spin_inertia`)."""
    com_position: FloatArray
    """m, (x, y) of the centre of mass."""
    com_velocity: FloatArray
    """m/s."""
    tensions: FloatArray
    """N, of each segment."""
    lengths: FloatArray
    """m, of each segment, stretched."""


def point_sums(chain: Chain, state: LumpedState) -> PointSums:
    """The sums of ``state`` with numpy: the reference the compiled kernels are tested against."""
    parts = segments(chain, state.offsets, state.offset_rates)
    com_r, com_v = com_vectors(chain, state)
    return PointSums(
        kinetic_energy(chain, state), gravity_energy(chain, state), elastic_energy(chain, state),
        angular_momentum(chain, state), spin_inertia(chain, state), com_r, com_v, parts.tensions, parts.lengths,
    )  # fmt: skip


def motor_rate(chain: Chain, state: LumpedState, polar: PolarState | None = None) -> float:
    """rad/s, the rotor's rate relative to the stator (the motor's power is the torque times it)."""
    theta_dot = (facility_polar(state) if polar is None else polar).theta_dot
    return state.rotor_rate - stator_rate(chain.reaction, theta_dot, state.outrigger_rate)


def spin_inertia(chain: Chain, state: LumpedState) -> float:
    """kg m^2, of the tether's nodes about the facility, with the rotor's."""
    attached = chain.attached
    offsets = state.offsets[attached]
    return float(chain.point_masses[attached] @ (offsets[:, 0] ** 2 + offsets[:, 1] ** 2)) + chain.rotor_inertia


MEASURED_FIELDS = ("spin_rate", "motor_rate", "spin_inertia", "z", "z_dot", "facility_position", "end1_position")
"""The ``TetherState`` fields the controller reads (:func:`measured_fields`), which every output also carries."""


def measured_fields(chain: Chain, state: LumpedState, inertia: float | None = None, line: Chord | None = None,
                    polar: PolarState | None = None, end1_position: FloatArray | None = None
                    ) -> dict[str, Any]:  # fmt: skip
    """The ``TetherState`` fields the controller reads (:data:`MEASURED_FIELDS`), computed as :func:`lumped_outputs`
    computes them (``inertia``, ``line``, ``polar`` and ``end1_position``: the spin inertia, chord, facility's polar
    state and end 1's position, if already known)."""
    if end1_position is None:
        end1_position, _ = end_vectors(chain, state, 1)
    return {
        "spin_rate": (chord(chain, state) if line is None else line).spin_rate,
        "motor_rate": motor_rate(chain, state, polar),
        "spin_inertia": spin_inertia(chain, state) if inertia is None else inertia,
        "z": 0.0,
        "z_dot": 0.0,
        "facility_position": vector3(state.facility_position),
        "end1_position": vector3(end1_position),
    }


def control_inputs_from_fields(configuration: Configuration, fields: Mapping[str, Any]) -> ControlInputs:
    """What the controller measures of a lumped tether, from ``TetherState`` fields (vectors as (x, y, z)).

    The dynamics node and the headless runner both come here (the node with a decoded message), so they
    command the same torque to the bit. The tip-speed target's radius is the chord to end 1's tip node.
    """
    mass = configuration.mass
    facility, tip = fields["facility_position"], fields["end1_position"]
    return ControlInputs(
        spin_rate=float(fields["spin_rate"]),
        motor_rate=float(fields["motor_rate"]),
        spin_inertia=float(fields["spin_inertia"]),
        z=float(fields["z"]),
        z_dot=float(fields["z_dot"]),
        facility_mass=configuration.total_mass - mass.carried_mass,
        carried_mass=mass.carried_mass,
        carried_first_moment=mass.first_moment,
        tip_radius=math.hypot(float(tip[0]) - float(facility[0]), float(tip[1]) - float(facility[1])),
    )


def root_loads(chain: Chain, configuration: Configuration, state: LumpedState, tensions: FloatArray | None = None,
               psi_dot: float | None = None) -> dict[int, RootLoad]:  # fmt: skip
    """The tension of each root segment, its stress, and the papers' formula at the chord's ``psi'``
    (``tensions``, every segment's, and ``psi_dot``, if already computed)."""
    if tensions is None:
        tensions = segments(chain, state.offsets, state.offset_rates).tensions
    if psi_dot is None:
        psi_dot = chord(chain, state).spin_rate - facility_polar(state).theta_dot
    loads = {}
    for end, segment in chain.root_segments.items():
        tension = float(tensions[segment])
        tip = configuration.end_coordinate(end)  # +-l, or where a cut left the sub-span
        lower, upper = (0.0, tip) if end == 1 else (tip, 0.0)
        line = line_moments(configuration.model.tether, lower, upper)
        papers = (configuration.end_body(end).mass * abs(tip) + abs(line.first_moment)) * psi_dot**2
        loads[end] = RootLoad(load=tension, stress=tension / chain.root_area, papers_load=papers)
    return loads


def lumped_outputs(chain: Chain, configuration: Configuration, state: LumpedState, controls: Controls,
                   sums: PointSums | None = None) -> TetherOutputs:  # fmt: skip
    """Every derived output at ``state``; ``controls`` are those held over the step ending there; ``sums`` those of
    ``state`` (:func:`point_sums` if not given)."""
    if sums is None:
        sums = point_sums(chain, state)
    mu = chain.mu
    polar = facility_polar(state)
    line = chord(chain, state)
    psi = line.phi - polar.theta
    facility_r, facility_v = state.facility_position, state.facility_velocity
    com_r, com_v = sums.com_position, sums.com_velocity
    ends = {end: end_vectors(chain, state, end) for end in (1, 2)}
    loads = root_loads(chain, configuration, state, sums.tensions, line.spin_rate - polar.theta_dot)
    kinetic = sums.kinetic_energy
    elastic = sums.elastic_energy
    potential = sums.gravity_energy + elastic
    along = np.array([math.cos(line.phi), math.sin(line.phi)])
    rigged = chain.outrigger is not None
    measured = measured_fields(chain, state, sums.spin_inertia, line, polar, ends[1][0])
    shared = shared_fields(configuration, state, controls, mu, (facility_r, facility_v), (com_r, com_v), ends, loads,
                           kinetic, potential)  # fmt: skip
    return TetherOutputs(
        **shared,
        r=polar.r,
        theta=polar.theta,
        psi=psi,
        z=0.0,
        beta=state.outrigger_angle - polar.theta if rigged else 0.0,
        r_dot=polar.r_dot,
        theta_dot=polar.theta_dot,
        psi_dot=measured["spin_rate"] - polar.theta_dot,
        z_dot=0.0,
        beta_dot=state.outrigger_rate - polar.theta_dot if rigged else 0.0,
        spin_rate=measured["spin_rate"],
        com_offset=float((com_r - facility_r) @ along),
        angular_momentum=sums.angular_momentum,
        axial_force=0.0,
        motor_rate=measured["motor_rate"],
        spin_inertia=measured["spin_inertia"],
        elastic_energy=elastic,
        dissipated_energy=state.dissipated_energy,
        max_tension=float(sums.tensions[chain.attached_segments].max()),
        end1_stretched_length=float(sums.lengths[chain.span_segments(1)].sum()),
        end2_stretched_length=float(sums.lengths[chain.span_segments(2)].sum()),
    )
