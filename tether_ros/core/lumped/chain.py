"""The lumping of one configuration (docs/flexible.md section 1): points, segments, root clamps and rotor.

Points run in the order of ``TetherShape.msg``: from end 2's tip (material coordinate ``-l``) through the
facility (``0``, point ``N``) to end 1's tip (``+l``); segment ``k`` joins points ``k`` and ``k + 1``. Each
segment's mass (the integral of the line density over it) goes half to each of its points; the facility
point carries the facility, the outrigger's translational mass and the root halves of both root segments;
each tip point carries its end body.

A cut (a ``sever``, :mod:`~tether_ros.core.lumped.sever`) leaves the points and their masses as they were and
breaks one segment: its stiffness and damping are 0 from then on, so its tension is exactly 0 both ways and its
Jacobian entries too, and the points outboard of it fly on as a free chain beside the tether, integrated in the
same vector (the layout and its band do not change). The tether is then the points between the innermost
breaks (:attr:`Chain.attached`); a root segment's break also lets go of its clamp.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np

from tether_ros.core.lumped.settings import LumpedParameterError, LumpedSettings
from tether_ros.core.physics.model import Configuration, EndBody, MotorReaction
from tether_ros.core.physics.tether import line_moments
from tether_ros.core.records.arrays import FloatArray

CLAMP_DEFLECTION_AT_TAU_MAX = 1e-3
"""rad, the default root clamp deflects less than this at ``tau_max`` (flexible.md section 2)."""
TORQUE_STEP_OVERSHOOT = 2.0
"""A torque step on an undamped clamp swings it to twice its static deflection; the default allows for it."""


def default_root_stiffness(root_axial_stiffness: float, rest_length: float, tau_max: float) -> float:
    """N m/rad, the root clamp's spring when the scenario does not give one.

    ``max(EA_1 L0, 2 tau_max / 1e-3 rad)``: the clamp holds the first node sideways at least as stiffly as the
    root segment holds it along its length (``k_root / L0^2 >= EA_1 / L0``), so it adds no slower mode than the
    segments have, and it deflects less than 1e-3 rad at ``tau_max`` even when one clamp carries the whole
    torque and a torque step doubles the static deflection. With ``tau_max`` unlimited only the first term
    applies.
    """
    stiffness = root_axial_stiffness * rest_length * rest_length
    if math.isfinite(tau_max):
        stiffness = max(stiffness, TORQUE_STEP_OVERSHOOT * tau_max / CLAMP_DEFLECTION_AT_TAU_MAX)
    return stiffness


ROOT_SWING_DAMPING_RATIO = 0.5
"""Of the root segments' swing on their clamps, with the default damper."""


def default_root_damping(
    root_stiffness: float, rotor_inertia: float, root_node_mass: float, rest_length: float
) -> float:
    """N m s/rad, the root clamp's damper when the scenario does not give one.

    ``max(sqrt(2 k_root I_r), 2 zeta sqrt(k_root m_1) L0)``, zeta = 0.5: the larger of the dampers that make the
    clamps' two modes no lighter than that. The rotor on its two clamps (stiffness ``2 k_root``, inertia
    ``I_r``) would ring at ``sqrt(2 k_root / I_r)``, about 10^4 rad/s for S4, after every change of torque; the
    root segments swing on their clamps (the first node, mass ``m_1``, ``L0`` out) at ``sqrt(k_root / (m_1 L0^2))``,
    2.3 rad/s for S4 at N = 10, and scarcely anything else damps that swing (the segments' dampers act along
    them). Left ringing, either mode holds an implicit solver to steps of a fraction of its period for the
    whole run: measured on S4 at N = 10 (BDF, rtol 1e-6), a damped swing takes 4,500 steps an hour where the
    rotor's damper alone takes 16,500. The rotor, far lighter than the tether, then follows its root segments
    overdamped, within ``c_root / k_root`` (about 0.5 s). Give ``tether.root_damping: 0`` for an undamped clamp.
    """
    rotor = math.sqrt(2.0 * root_stiffness * rotor_inertia)
    swing = 2.0 * ROOT_SWING_DAMPING_RATIO * math.sqrt(root_stiffness * root_node_mass) * rest_length
    return max(rotor, swing)


@dataclass(frozen=True)
class OutriggerPoints:
    """The outrigger's gravity points: masses and signed distances from the facility along its arm."""

    masses: FloatArray
    """kg."""
    offsets: FloatArray
    """m."""
    inertia: float
    """kg m^2, J_o about the facility."""


@dataclass(frozen=True)
class Cut:
    """A broken segment: its index in point order, the end whose sub-span it cut, and the end body that left
    with the chain outboard of it (it stays on the tip point it sat on)."""

    segment: int
    end: int
    body: EndBody


@dataclass(frozen=True)
class Chain:
    """Point masses, segments, clamp, rotor and outrigger of one configuration; arrays in point order."""

    segments_per_span: int
    """N."""
    rest_length: float
    """m, L0 = l / N of every segment."""
    material_coordinates: FloatArray = field(repr=False)
    """m, u of each of the 2N + 1 points."""
    point_masses: FloatArray = field(repr=False)
    """kg, of each point."""
    own_facility_mass: float
    """kg, the facility point's mass without the outrigger (whose gravity acts at its own points)."""
    segment_masses: FloatArray = field(repr=False)
    """kg, of each of the 2N segments."""
    segment_areas: FloatArray = field(repr=False)
    """m^2, cross-section at each segment's material midpoint."""
    segment_stiffness: FloatArray = field(repr=False)
    """N/m, EA_k / L0."""
    youngs_modulus: float
    """Pa, E: the segments' stiffness is proportional to it (what a refusal of a too-soft line names)."""
    segment_damping: FloatArray = field(repr=False)
    """N s/m, c_k = 2 zeta sqrt(EA_k / L0 m_k)."""
    root_area: float
    """m^2, cross-section at the facility (the root stress divides by it)."""
    root_stiffness: float
    """N m/rad, k_root of each clamp."""
    root_damping: float
    """N m s/rad, c_root of each clamp."""
    rotor_inertia: float
    """kg m^2, I_r: the facility's spin inertia, turned by the motor."""
    mu: float
    """m^3/s^2."""
    reaction: MotorReaction
    outrigger: OutriggerPoints | None
    broken: tuple[int, ...] = ()
    """The broken segments (cuts), in the order they broke."""
    tips: tuple[int, int] = (-1, -1)
    """End 1's and end 2's tip points: the outermost points still joined to the facility (2N and 0 uncut)."""

    @property
    def facility_index(self) -> int:
        """The facility's point, N."""
        return self.segments_per_span

    @property
    def point_count(self) -> int:
        """2N + 1."""
        return 2 * self.segments_per_span + 1

    @property
    def tip_indices(self) -> dict[int, int]:
        """End (1 or 2) to its tip point (the facility's, N, after a cut at that end's root)."""
        return {1: self.tips[0], 2: self.tips[1]}

    @property
    def attached(self) -> slice:
        """The points of the tether (joined to the facility): all of them but the free chains' after a cut."""
        return slice(self.tips[1], self.tips[0] + 1)

    @property
    def attached_segments(self) -> slice:
        """The segments of the tether, between its points (:attr:`attached`)."""
        return slice(self.tips[1], self.tips[0])

    @property
    def clamped(self) -> tuple[tuple[float, int], ...]:
        """(side, root node) of each root clamp still holding a segment: end 1's (+1), then end 2's (-1)."""
        facility = self.facility_index
        return tuple(
            (side, node) for side, node, end in ((1.0, facility + 1, 0), (-1.0, facility - 1, 1))
            if self.tips[end] != facility
        )  # fmt: skip

    @property
    def chord(self) -> tuple[int, float]:
        """(point, sign) of the chord that gives the tether's ``psi``: +1 towards end 1's tip; after a cut of end
        1's sub-span at its root, -1 towards end 2's tip (the same line, turned half a turn)."""
        if self.tips[0] != self.facility_index:
            return self.tips[0], 1.0
        return self.tips[1], -1.0

    def free_chains(self) -> tuple[tuple[int, int], ...]:
        """The points ``(first, last)`` of each free chain (cut off the tether), end 2's side first."""
        cuts = sorted(self.broken)
        ends = [0, *(segment + 1 for segment in cuts)]
        lasts = [*cuts, self.point_count - 1]
        return tuple(
            (first, last) for first, last in zip(ends, lasts, strict=True) if not first <= self.facility_index <= last
        )

    @property
    def root_segments(self) -> dict[int, int]:
        """End (1 or 2) to the segment at its root."""
        return {1: self.segments_per_span, 2: self.segments_per_span - 1}

    def span_segments(self, end: int) -> slice:
        """The segments of the sub-span to ``end`` (up to its tip: what a cut left of it)."""
        count = self.segments_per_span
        return slice(count, self.tips[0]) if end == 1 else slice(self.tips[1], count)

    @classmethod
    def of(cls, configuration: Configuration, settings: LumpedSettings, cuts: tuple[Cut, ...] = ()) -> Chain:
        """The lumping of ``configuration``; refuses what the model cannot lump (naming the scenario key).

        ``cuts``: the segments broken so far, in order; each cut's departed end body stays on the tip point it
        sat on, and ``configuration``'s end bodies sit on the tips the cuts left.
        """
        model = configuration.model
        rotor_inertia = model.facility.spin_inertia
        if rotor_inertia <= 0.0:
            raise LumpedParameterError(
                "facility.radius",
                model.facility.radius,
                "must be > 0 with the lumped model: the motor turns a "
                "rotor of inertia M r^2 / 2, which holds the root clamps",
            )
        count = settings.segments
        length = configuration.half_length
        rest = length / count
        edges = np.linspace(-length, length, 2 * count + 1)
        tether = model.tether
        masses = np.array([line_moments(tether, float(a), float(b)).mass for a, b in itertools.pairwise(edges)])
        areas = tether.area(np.abs(0.5 * (edges[:-1] + edges[1:])))
        stiffness = settings.youngs_modulus * areas / rest
        damping = 2.0 * settings.damping_ratio * np.sqrt(stiffness * masses)
        points = np.zeros(2 * count + 1)
        points[:-1] += 0.5 * masses
        points[1:] += 0.5 * masses
        tips = [2 * count, 0]
        if not cuts:
            points[0] += configuration.end2.mass
            points[-1] += configuration.end1.mass
        else:
            for cut in cuts:
                points[tips[cut.end - 1]] += cut.body.mass
                tips[cut.end - 1] = cut.segment if cut.end == 1 else cut.segment + 1
            points[tips[1]] += configuration.end2.mass
            points[tips[0]] += configuration.end1.mass
        own_facility = float(points[count]) + model.facility.mass
        outrigger = None
        points[count] = own_facility
        if model.outrigger is not None:
            rigger = model.outrigger
            points[count] += rigger.mass
            outrigger = _outrigger_points(configuration)
        root_axial = float(stiffness[count])
        k_root = settings.root_stiffness
        if k_root is None:
            k_root = default_root_stiffness(root_axial, rest, model.limits.tau_max)
        c_root = settings.root_damping
        if c_root is None:
            root_node_mass = float(min(points[count - 1], points[count + 1]))
            c_root = default_root_damping(k_root, rotor_inertia, root_node_mass, rest)
        broken = tuple(cut.segment for cut in cuts)
        if broken:  # after the defaults, which are the whole line's
            stiffness[list(broken)] = 0.0
            damping[list(broken)] = 0.0
        for array in (edges, points, masses, areas, stiffness, damping):
            array.flags.writeable = False
        return cls(
            segments_per_span=count,
            rest_length=rest,
            material_coordinates=edges,
            point_masses=points,
            own_facility_mass=own_facility,
            segment_masses=masses,
            segment_areas=areas,
            segment_stiffness=stiffness,
            youngs_modulus=settings.youngs_modulus,
            segment_damping=damping,
            root_area=float(tether.area(np.array([0.0]))[0]),
            root_stiffness=float(k_root),
            root_damping=float(c_root),
            rotor_inertia=rotor_inertia,
            mu=model.earth.mu,
            reaction=model.motor_reaction,
            outrigger=outrigger,
            broken=broken,
            tips=(tips[0], tips[1]),
        )


def _outrigger_points(configuration: Configuration) -> OutriggerPoints:
    """The rigid model's outrigger gravity points (its elements per arm and the counter-masses)."""
    mass = configuration.mass
    return OutriggerPoints(
        masses=mass.outrigger_gravity_masses, offsets=mass.outrigger_gravity_offsets, inertia=mass.outrigger_inertia
    )
