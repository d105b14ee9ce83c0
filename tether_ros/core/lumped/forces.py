"""The lumped model's right-hand side (docs/flexible.md section 2), vectorised over points and segments.

Forces on the points: gravity of a point mass on each, each segment's tension along it (``T = EA (L - L0) / L0
+ c L'`` while taut, never compressive, 0 while slack), and the root clamps' force couples. The rotor turns
under the motor torque against the clamps' moments. Where the motor's reaction goes:

- ``inertial``: nowhere modelled (the stator's coupling to the orbit is neglected, as in the rigid model);
- ``lvlh``: the stator is held at the facility's local vertical, so ``-tau`` acts on the facility's orbit, a
  tangential force ``-tau / R``; the motor's power is ``tau (rotor rate - theta')``: physics.md's
  ``Q_psi = tau, Q_theta = 0``;
- ``outrigger``: ``-tau`` turns the outrigger, a rigid body centred on the facility with its own angle.

The dissipated power is ``(T - T_elastic) L'`` per segment (>= 0 also where the no-compression rule cuts the
damper's push) plus each clamp's (:mod:`~tether_ros.core.lumped.clamp`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from tether_ros.core.lumped.chain import Chain
from tether_ros.core.lumped.clamp import clamp
from tether_ros.core.lumped.layout import LumpedLayout
from tether_ros.core.physics.model import MotorReaction
from tether_ros.core.records.arrays import FloatArray
from tether_ros.core.records.controls import Controls

ComplexArray = npt.NDArray[np.complex128]
"""Points or their rates as complex numbers ``x + i y``."""

CHORD_FLOOR = 1e-3
"""Of a segment's rest length: below it the chord angle's rate is taken at this length. The integrated angle
only picks the branch of the chord's (exact) atan2, so near the facility it need only stay within half a turn."""


@dataclass(frozen=True)
class Segments:
    """Geometry and forces of every segment at one instant, in segment order."""

    vectors: FloatArray
    """m, 2N x 2, from point k to point k + 1."""
    lengths: FloatArray
    """m, stretched lengths L."""
    length_rates: FloatArray
    """m/s, L'."""
    elastic_tensions: FloatArray
    """N, EA (L - L0) / L0 while taut, else 0."""
    tensions: FloatArray
    """N, with the damper, never negative."""


def tension_law(chain: Chain, lengths: FloatArray, length_rates: FloatArray) -> tuple[FloatArray, FloatArray]:
    """N, each segment's elastic tension and its tension with the damper (flexible.md section 2).

    ``EA (L - L0) / L0`` and ``EA (L - L0) / L0 + c L'`` while taut, the latter never below 0 (a string does
    not push); both 0 while slack.
    """
    stretch = lengths - chain.rest_length
    taut = stretch > 0.0
    # Without np.where (slow on a few tens of elements), the same bits: EA / L0 > 0, so the product is
    # <= 0 exactly where the stretch is, and a tension >= 0 times 0 or 1 is itself or +0.
    elastic = np.maximum(chain.segment_stiffness * stretch, 0.0)
    tensions = np.maximum(elastic + chain.segment_damping * length_rates, 0.0)
    tensions *= taut
    return elastic, tensions


def segments(chain: Chain, offsets: FloatArray, offset_rates: FloatArray) -> Segments:
    """The segments of points at ``offsets`` moving at ``offset_rates`` (any common origin)."""
    vectors = offsets[1:] - offsets[:-1]
    rates = offset_rates[1:] - offset_rates[:-1]
    lengths = np.sqrt(vectors[:, 0] ** 2 + vectors[:, 1] ** 2)
    length_rates = (vectors[:, 0] * rates[:, 0] + vectors[:, 1] * rates[:, 1]) / lengths
    elastic, tensions = tension_law(chain, lengths, length_rates)
    return Segments(vectors, lengths, length_rates, elastic, tensions)


def stator_rate(reaction: MotorReaction, theta_rate: float, outrigger_rate: float) -> float:
    """rad/s, inertial rate of the motor's stator: 0 (inertial), the facility's polar rate, or the outrigger's."""
    if reaction is MotorReaction.LVLH:
        return theta_rate
    if reaction is MotorReaction.OUTRIGGER:
        return outrigger_rate
    return 0.0


class LumpedEquations:
    """``y' = f(t, y)`` in the layout of :class:`LumpedLayout` with ``controls`` held."""

    def __init__(self, chain: Chain, layout: LumpedLayout, controls: Controls) -> None:
        self.chain = chain
        self.layout = layout
        self.torque = controls.motor_torque
        self._count = chain.point_count
        self._facility = chain.facility_index
        self._inverse_masses = 1.0 / chain.point_masses
        self._inverse_facility_mass = float(self._inverse_masses[chain.facility_index])
        self._gravity_share = chain.own_facility_mass / float(chain.point_masses[chain.facility_index])
        self._mu = chain.mu
        indices = layout.kernel_indices
        self._positions = indices.positions
        self._velocities = indices.velocities
        self._coordinates = indices.coordinates
        self._rates = indices.rates
        self._rotor_angle = layout.index("rotor_angle")
        self._rotor_rate = layout.index("rotor_angle_dot")
        self._outrigger = (
            (layout.index("outrigger_angle"), layout.index("outrigger_angle_dot")) if layout.outrigger else None
        )
        self._theta = layout.index("theta")
        self._chord_angle = layout.index("chord_angle")
        self._motor_work = layout.index("motor_work")
        self._axial_work = layout.index("axial_work")
        self._dissipated = layout.index("dissipated_energy")
        self._tip = chain.chord[0]
        self._smallest_chord_squared = (CHORD_FLOOR * chain.rest_length) ** 2
        self._clamped = chain.clamped
        """(side, root node) of each clamp: end 1's, then end 2's (a root segment cut off lets go of its clamp)."""
        outrigger = chain.outrigger
        self._rigger = (
            None if outrigger is None else (chain.mu * outrigger.masses, outrigger.offsets, outrigger.inertia)
        )

    def __call__(self, time: float, y: FloatArray) -> FloatArray:
        # Points as complex numbers x + i y (a view of the vector's (x, y) pairs): half the numpy calls of
        # (n, 2) arrays, whose cost per call, not per element, is what a chain of tens of points pays. For the
        # same reason the scalars (clamps, rotor, integrals) are Python floats, not numpy scalars.
        facility = self._facility
        points = y[self._positions].view(np.complex128)[:, 0]  # fancy indexing: copies, (x, y) rows
        rates_all = y[self._velocities].view(np.complex128)[:, 0]
        facility_position = complex(points[facility])
        facility_velocity = complex(rates_all[facility])
        offsets = points
        offsets[facility] = 0.0
        offset_rates = rates_all
        offset_rates[facility] = 0.0

        forces, length_rates, elastic, tensions = self.segment_forces(offsets, offset_rates)
        rotor_angle, rotor_rate = float(y[self._rotor_angle]), float(y[self._rotor_rate])
        clamp_moment, clamp_dissipation = self.add_clamps(forces, offsets, offset_rates, rotor_angle, rotor_rate)
        accelerations = self.with_gravity(forces, offsets, facility_position)

        radius_sq = facility_position.real**2 + facility_position.imag**2
        theta_rate = (facility_velocity * facility_position.conjugate()).imag / radius_sq
        facility_acceleration = self.lvlh_reaction(complex(accelerations[facility]), facility_position, radius_sq)
        outrigger_rate = 0.0
        outrigger_accel = 0.0
        if self._outrigger is not None:
            angle, outrigger_rate = float(y[self._outrigger[0]]), float(y[self._outrigger[1]])
            facility_acceleration, outrigger_accel = self.outrigger(facility_acceleration, facility_position, angle)

        derivative = np.empty_like(y)
        derivative[self._coordinates] = y[self._rates]
        relative = accelerations - facility_acceleration
        relative[facility] = facility_acceleration
        derivative[self._velocities] = relative.view(np.float64).reshape(-1, 2)
        self.rotor(derivative, clamp_moment, outrigger_accel)
        self.integrals(derivative, offsets, offset_rates, (theta_rate, rotor_rate, outrigger_rate))
        segment_dissipation = float((tensions - elastic) @ length_rates)
        derivative[self._dissipated] = segment_dissipation + clamp_dissipation
        return derivative

    def segment_forces(
        self, offsets: ComplexArray, offset_rates: ComplexArray
    ) -> tuple[ComplexArray, FloatArray, FloatArray, FloatArray]:
        """N on each point from the segments' tensions, with each segment's L', elastic tension and tension."""
        vectors = offsets[1:] - offsets[:-1]
        lengths = np.abs(vectors)
        length_rates = (vectors.conj() * (offset_rates[1:] - offset_rates[:-1])).real / lengths
        elastic, tensions = tension_law(self.chain, lengths, length_rates)
        pull = tensions / lengths * vectors
        forces = np.zeros(self._count, dtype=np.complex128)
        forces[:-1] += pull
        forces[1:] -= pull
        return forces, length_rates, elastic, tensions

    def add_clamps(
        self,
        forces: ComplexArray,
        offsets: ComplexArray,
        offset_rates: ComplexArray,
        rotor_angle: float,
        rotor_rate: float,
    ) -> tuple[float, float]:
        """Adds the root clamps' force couples to ``forces`` (root nodes and facility); their moment on the
        rotor and their dissipated power."""
        facility = self._facility
        rotor = (math.cos(rotor_angle), math.sin(rotor_angle))
        clamp_moment = 0.0
        clamp_dissipation = 0.0
        facility_force = complex(forces[facility])
        for side, node in self._clamped:
            root, root_rate = complex(offsets[node]), complex(offset_rates[node])
            held = clamp(self.chain, side, (root.real, root.imag), (root_rate.real, root_rate.imag), rotor, rotor_rate)
            couple = complex(*held.force)
            forces[node] += couple
            facility_force -= couple
            clamp_moment += held.moment
            clamp_dissipation += held.dissipation
        forces[facility] = facility_force
        return clamp_moment, clamp_dissipation

    def with_gravity(self, forces: ComplexArray, offsets: ComplexArray, facility_position: complex) -> ComplexArray:
        """m/s^2, each point's absolute acceleration: ``forces`` (turned into it in place) over the mass, plus
        point-mass gravity (the facility's own share of it with an outrigger, whose gravity is its own)."""
        absolute = offsets + facility_position
        radius = np.abs(absolute)
        gravity = -self._mu / (radius * radius * radius) * absolute
        if self._rigger is not None:
            gravity[self._facility] *= self._gravity_share
        accelerations = forces
        accelerations *= self._inverse_masses
        accelerations += gravity
        return accelerations

    def lvlh_reaction(self, facility_acceleration: complex, facility_position: complex, radius_sq: float) -> complex:
        """The facility's acceleration with the motor's reaction when the stator is held at the local vertical."""
        if self.chain.reaction is MotorReaction.LVLH:
            # -tau about Earth's centre: a force -tau / R along the facility's transverse direction e_theta.
            facility_acceleration += -self.torque / radius_sq * self._inverse_facility_mass * 1j * facility_position
        return facility_acceleration

    def outrigger(
        self, facility_acceleration: complex, facility_position: complex, angle: float
    ) -> tuple[complex, float]:
        """The facility's acceleration with the outrigger's gravity, and the outrigger's angular acceleration
        (its gravity-gradient torque less the motor's)."""
        assert self._rigger is not None
        mu_masses, arm, inertia = self._rigger
        along = complex(math.cos(angle), math.sin(angle))
        rigger_points = facility_position + arm * along
        rigger_radius = np.abs(rigger_points)
        pulls = -mu_masses / (rigger_radius * rigger_radius * rigger_radius) * rigger_points
        facility_acceleration += complex(pulls.sum()) * self._inverse_facility_mass
        gravity_torque = float(arm @ (pulls * along.conjugate()).imag)
        return facility_acceleration, (gravity_torque - self.torque) / inertia

    def rotor(self, derivative: FloatArray, clamp_moment: float, outrigger_accel: float) -> None:
        """The rotor's angular acceleration (motor torque and the clamps' moment) and the outrigger's, into
        ``derivative``."""
        derivative[self._rotor_rate] = (self.torque + clamp_moment) / self.chain.rotor_inertia
        if self._outrigger is not None:
            derivative[self._outrigger[1]] = outrigger_accel

    def integrals(
        self,
        derivative: FloatArray,
        offsets: ComplexArray,
        offset_rates: ComplexArray,
        rates: tuple[float, float, float],
    ) -> None:
        """The rates of the integrated angles and works into ``derivative``: theta, the chord angle (to end 1's
        tip, :attr:`Chain.chord`), the motor's and the axial drive's work; ``rates`` are theta', the rotor's and
        the outrigger's."""
        theta_rate, rotor_rate, outrigger_rate = rates
        derivative[self._theta] = theta_rate
        tip, tip_rate = complex(offsets[self._tip]), complex(offset_rates[self._tip])
        chord_squared = max(tip.real * tip.real + tip.imag * tip.imag, self._smallest_chord_squared)
        derivative[self._chord_angle] = (tip_rate * tip.conjugate()).imag / chord_squared
        stator = stator_rate(self.chain.reaction, theta_rate, outrigger_rate)
        derivative[self._motor_work] = self.torque * (rotor_rate - stator)
        derivative[self._axial_work] = 0.0
