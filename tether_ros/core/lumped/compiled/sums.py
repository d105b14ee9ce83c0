"""The compiled per-step sums over points and segments: what :func:`~tether_ros.core.lumped.outputs.point_sums`
computes with numpy (energies, angular momentum, spin inertia, centre of mass, tensions and lengths), in one pass.

The formulas are the Python path's (``energies``, ``kinematics``, ``forces.segments``, ``clamp``), term for term;
its sums are BLAS dot products and numpy's pairwise sums, these are sequential, so the two agree to a few ulps of
the largest term.
"""

from __future__ import annotations

import math

import numpy as np

from tether_ros.core.lumped.compiled.arithmetic import IntArray, kernel
from tether_ros.core.lumped.compiled.data import (
    F_CLAMP_CORE_SQUARED,
    F_MU,
    F_OUTRIGGER_INERTIA,
    F_REST_LENGTH,
    F_ROOT_DAMPING,
    F_ROOT_STIFFNESS,
    F_ROTOR_INERTIA,
    I_END1_CLAMPED,
    I_END1_TIP,
    I_END2_CLAMPED,
    I_END2_TIP,
    I_FACILITY,
    I_OUTRIGGER,
)
from tether_ros.core.lumped.compiled.rhs import clamp, segment_tension
from tether_ros.core.records.arrays import FloatArray

# Positions in the kernel's scalar result.
(R_KINETIC, R_GRAVITY, R_SEGMENT_ELASTIC, R_CLAMP_ELASTIC, R_ANGULAR_MOMENTUM, R_SPIN_INERTIA, R_COM_X, R_COM_Y,
 R_COM_VX, R_COM_VY) = range(10)  # fmt: skip
RESULT_COUNT = 10


@kernel
def stretched_segment(dx: float, dy: float, wx: float, wy: float, stiffness: float, damping: float,
                      rest_length: float) -> tuple[float, float]:  # fmt: skip
    """(length, tension) of a segment spanning ``(dx, dy)`` at the rate ``(wx, wy)``, as the Python path's
    ``forces.segments`` computes them (the root of the squares' sum, not the right-hand side's complex ``abs``):
    the outputs' tensions and the strength watch's (``compiled.stress``)."""
    length = math.sqrt(dx**2 + dy**2)
    _, tension = segment_tension(stiffness, damping, rest_length, length, (dx * wx + dy * wy) / length)
    return length, tension


@kernel
def point_sums(facility_position: FloatArray, facility_velocity: FloatArray, offsets: FloatArray,
               offset_rates: FloatArray, angles: FloatArray, floats: FloatArray, integers: IntArray,
               point_masses: FloatArray, gravity_masses: FloatArray, total_mass: float, stiffness: FloatArray,
               damping: FloatArray, rigger_masses: FloatArray, rigger_offsets: FloatArray
               ) -> tuple[FloatArray, FloatArray, FloatArray]:  # fmt: skip
    """(scalars at the ``R_*`` positions, each segment's tension, each segment's length) of one state.

    ``angles``: rotor angle, rotor rate, outrigger angle, outrigger rate; ``gravity_masses``: the point masses with
    the facility's own (without the outrigger, whose gravity acts at its own points).
    """
    count = offsets.shape[0]
    px, py = facility_position[0], facility_position[1]
    pvx, pvy = facility_velocity[0], facility_velocity[1]
    rotor_rate = angles[1]
    rigged = integers[I_OUTRIGGER] != 0
    kinetic = 0.0
    gravity = 0.0
    moment = 0.0
    spin = 0.0
    first_x = 0.0
    first_y = 0.0
    first_vx = 0.0
    first_vy = 0.0
    first, last = integers[I_END2_TIP], integers[I_END1_TIP]  # the tether's points (a free chain's are not)
    for point in range(first, last + 1):
        mass = point_masses[point]
        vx = offset_rates[point, 0] + pvx
        vy = offset_rates[point, 1] + pvy
        x = offsets[point, 0] + px
        y = offsets[point, 1] + py
        kinetic += mass * (vx**2 + vy**2)
        gravity += gravity_masses[point] * (1.0 / math.sqrt(x**2 + y**2))
        moment += mass * (x * vy - y * vx)
        spin += mass * (offsets[point, 0] ** 2 + offsets[point, 1] ** 2)
        first_x += mass * offsets[point, 0]
        first_y += mass * offsets[point, 1]
        first_vx += mass * offset_rates[point, 0]
        first_vy += mass * offset_rates[point, 1]
    kinetic += floats[F_ROTOR_INERTIA] * rotor_rate**2
    moment += floats[F_ROTOR_INERTIA] * rotor_rate
    if rigged:
        kinetic += floats[F_OUTRIGGER_INERTIA] * angles[3] ** 2
        moment += floats[F_OUTRIGGER_INERTIA] * angles[3]
        cos_a = math.cos(angles[2])
        sin_a = math.sin(angles[2])
        rigger = 0.0
        for item in range(rigger_offsets.shape[0]):
            qx = px + rigger_offsets[item] * cos_a
            qy = py + rigger_offsets[item] * sin_a
            rigger += rigger_masses[item] * (1.0 / math.sqrt(qx**2 + qy**2))
        gravity += rigger

    rest_length = floats[F_REST_LENGTH]
    tensions = np.empty(count - 1)
    lengths = np.empty(count - 1)
    segment_elastic = 0.0
    for segment in range(count - 1):
        dx = offsets[segment + 1, 0] - offsets[segment, 0]
        dy = offsets[segment + 1, 1] - offsets[segment, 1]
        wx = offset_rates[segment + 1, 0] - offset_rates[segment, 0]
        wy = offset_rates[segment + 1, 1] - offset_rates[segment, 1]
        length, tension = stretched_segment(dx, dy, wx, wy, stiffness[segment], damping[segment], rest_length)
        tensions[segment] = tension
        lengths[segment] = length
        if first <= segment < last:
            stretch = max(length - rest_length, 0.0)
            segment_elastic += stiffness[segment] * (stretch * stretch)

    facility = integers[I_FACILITY]
    cos_r = math.cos(angles[0])
    sin_r = math.sin(angles[0])
    clamp_elastic = 0.0
    for side in (1.0, -1.0):
        if integers[I_END1_CLAMPED if side > 0.0 else I_END2_CLAMPED] == 0:
            continue  # its root segment is cut
        node = facility + 1 if side > 0.0 else facility - 1
        held = clamp(side, offsets[node, 0], offsets[node, 1], offset_rates[node, 0], offset_rates[node, 1], cos_r,
                     sin_r, rotor_rate, floats[F_ROOT_STIFFNESS], floats[F_ROOT_DAMPING],
                     floats[F_CLAMP_CORE_SQUARED])  # fmt: skip
        clamp_elastic += held[6]

    result = np.empty(RESULT_COUNT)
    result[R_KINETIC] = 0.5 * kinetic
    result[R_GRAVITY] = -floats[F_MU] * gravity
    result[R_SEGMENT_ELASTIC] = 0.5 * segment_elastic
    result[R_CLAMP_ELASTIC] = clamp_elastic
    result[R_ANGULAR_MOMENTUM] = moment
    result[R_SPIN_INERTIA] = spin + floats[F_ROTOR_INERTIA]
    result[R_COM_X] = px + first_x / total_mass
    result[R_COM_Y] = py + first_y / total_mass
    result[R_COM_VX] = pvx + first_vx / total_mass
    result[R_COM_VY] = pvy + first_vy / total_mass
    return result, tensions, lengths
