"""The compiled right-hand side: :class:`~tether_ros.core.lumped.forces.LumpedEquations`, point by point.

Each operation is the Python path's, in its order (complex products written out as numpy and CPython form
them), so that the two agree to the last bits but where the Python side reduces with BLAS (the dissipation's
dot product, the outrigger's sums). The Python kernels stay the reference (``tests/core/lumped/compiled``).
"""

from __future__ import annotations

import math

import numpy as np

from tether_ros.core.lumped.clamp import CLAMP_GAIN
from tether_ros.core.lumped.compiled.arithmetic import (
    IntArray,
    complex_abs,
    kernel,
    relative_points_into,
    segment_span,
)
from tether_ros.core.lumped.compiled.data import (
    F_CLAMP_CORE_SQUARED,
    F_GRAVITY_SHARE,
    F_MU,
    F_OUTRIGGER_INERTIA,
    F_REST_LENGTH,
    F_ROOT_DAMPING,
    F_ROOT_STIFFNESS,
    F_ROTOR_INERTIA,
    F_SMALLEST_CHORD_SQUARED,
    I_CHORD_NODE,
    I_END1_CLAMPED,
    I_END2_CLAMPED,
    I_FACILITY,
    I_FUSED_ABS,
    I_OUTRIGGER,
    I_REACTION,
    LVLH,
    OUTRIGGER,
    P_COORDINATES,
    P_DAMPING,
    P_FLOATS,
    P_INTEGERS,
    P_INVERSE_MASSES,
    P_POSITIONS,
    P_RATES,
    P_RIGGER_MU_MASSES,
    P_RIGGER_OFFSETS,
    P_SCALARS,
    P_STIFFNESS,
    P_VELOCITIES,
    PACKED_FLOAT_BOUNDS,
    S_AXIAL_WORK,
    S_CHORD_ANGLE,
    S_DISSIPATED,
    S_MOTOR_WORK,
    S_OUTRIGGER_ANGLE,
    S_OUTRIGGER_RATE,
    S_ROTOR_ANGLE,
    S_ROTOR_RATE,
    S_THETA,
)
from tether_ros.core.records.arrays import FloatArray


@kernel
def clamp(side: float, x: float, y: float, vx: float, vy: float, cos_r: float, sin_r: float, rotor_rate: float,
          k_root: float, c_root: float, core_squared: float
          ) -> tuple[float, float, float, float, float, float, float, float]:  # fmt: skip
    """:func:`~tether_ros.core.lumped.clamp.clamp`: (deflection, rate, hold, moment, force x, force y, energy,
    dissipation)."""
    deflection = math.atan2(side * (cos_r * y - sin_r * x), side * (cos_r * x + sin_r * y))
    radius_squared = x * x + y * y
    rate = (x * vy - y * vx) / radius_squared - rotor_rate
    total = radius_squared + core_squared
    hold = CLAMP_GAIN * radius_squared / total
    ungated = k_root * deflection + c_root * rate
    across = -ungated * CLAMP_GAIN / total
    radial = -k_root * deflection**2 * CLAMP_GAIN * (total - radius_squared) / total**2
    return (
        deflection, rate, hold, ungated * hold, across * -y + radial * x, across * x + radial * y,
        0.5 * k_root * deflection**2 * hold, c_root * hold * rate * rate,
    )  # fmt: skip


@kernel
def segment_tension(stiffness: float, damping: float, rest_length: float, length: float, length_rate: float
                    ) -> tuple[float, float]:  # fmt: skip
    """:func:`~tether_ros.core.lumped.forces.tension_law` of one segment: (elastic, with the damper)."""
    stretch = length - rest_length
    elastic = max(stiffness * stretch, 0.0)
    tension = max(elastic + damping * length_rate, 0.0)
    if not stretch > 0.0:
        tension *= 0.0
    return elastic, tension


WORK_ROWS = 8
"""The per-point vectors of one evaluation: offsets and rates (4), forces (2), accelerations (2)."""


@kernel
def right_hand_side(y: FloatArray, torque: float, positions: IntArray, velocities: IntArray, coordinates: IntArray,
                    rates: IntArray, scalars: IntArray, floats: FloatArray, integers: IntArray,
                    inverse_masses: FloatArray, stiffness: FloatArray, damping: FloatArray,
                    rigger_mu_masses: FloatArray, rigger_offsets: FloatArray) -> FloatArray:  # fmt: skip
    """``y'`` at ``y`` with the motor torque ``torque`` held (the layout's and chain's arrays: :class:`KernelData`)."""
    derivative = np.empty_like(y)
    right_hand_side_into(np.empty((WORK_ROWS, positions.shape[0])), derivative, y, torque, positions, velocities,
                         coordinates, rates, scalars, floats, integers, inverse_masses, stiffness, damping,
                         rigger_mu_masses, rigger_offsets)  # fmt: skip
    return derivative


@kernel
def integer_part(integers: IntArray, part: int) -> IntArray:
    """Part ``part`` (``P_*``) of a packed integer array (``KernelData.packed``), flat."""
    return integers[integers[part] : integers[part + 1]]


@kernel
def float_part(integers: IntArray, floats: FloatArray, part: int) -> FloatArray:
    """Part ``part`` (``P_*``) of a packed float array, its boundaries read from the packed integer one."""
    bound = PACKED_FLOAT_BOUNDS + part
    return floats[integers[bound] : integers[bound + 1]]


@kernel
def right_hand_side_packed(work: FloatArray, derivative: FloatArray, y: FloatArray, torque: float,
                           integers: IntArray, floats: FloatArray) -> None:  # fmt: skip
    """:func:`right_hand_side_into` on its arrays packed in two (``KernelData.packed``): the call from Python
    (CVODE's, once an evaluation) with six arguments."""
    right_hand_side_into(
        work, derivative, y, torque, integer_part(integers, P_POSITIONS).reshape((-1, 2)),
        integer_part(integers, P_VELOCITIES).reshape((-1, 2)), integer_part(integers, P_COORDINATES),
        integer_part(integers, P_RATES), integer_part(integers, P_SCALARS), float_part(integers, floats, P_FLOATS),
        integer_part(integers, P_INTEGERS), float_part(integers, floats, P_INVERSE_MASSES),
        float_part(integers, floats, P_STIFFNESS), float_part(integers, floats, P_DAMPING),
        float_part(integers, floats, P_RIGGER_MU_MASSES), float_part(integers, floats, P_RIGGER_OFFSETS),
    )  # fmt: skip


@kernel
def right_hand_side_into(work: FloatArray, derivative: FloatArray, y: FloatArray, torque: float, positions: IntArray,
                         velocities: IntArray, coordinates: IntArray, rates: IntArray, scalars: IntArray,
                         floats: FloatArray, integers: IntArray, inverse_masses: FloatArray, stiffness: FloatArray,
                         damping: FloatArray, rigger_mu_masses: FloatArray, rigger_offsets: FloatArray
                         ) -> None:  # fmt: skip
    """:func:`right_hand_side` into ``derivative`` (every component written), with ``work`` (``WORK_ROWS`` x the
    points) for its per-point vectors: a solver's stages allocate nothing."""
    count = positions.shape[0]
    facility = integers[I_FACILITY]
    fused = integers[I_FUSED_ABS] != 0
    rest_length = floats[F_REST_LENGTH]
    mu = floats[F_MU]
    px = y[positions[facility, 0]]
    py = y[positions[facility, 1]]
    pvx = y[velocities[facility, 0]]
    pvy = y[velocities[facility, 1]]
    ox, oy, ovx, ovy, fx, fy, ax, ay = work[0], work[1], work[2], work[3], work[4], work[5], work[6], work[7]
    relative_points_into(y, positions, velocities, facility, ox, oy, ovx, ovy)

    fx[:] = 0.0
    fy[:] = 0.0
    segment_dissipation = 0.0
    for segment in range(count - 1):
        dx, dy, wx, wy = segment_span(ox, oy, ovx, ovy, segment)
        length = complex_abs(dx, dy, fused)
        length_rate = (dx * wx - -dy * wy) / length
        elastic, tension = segment_tension(stiffness[segment], damping[segment], rest_length, length, length_rate)
        scale = tension / length
        fx[segment] += scale * dx
        fy[segment] += scale * dy
        fx[segment + 1] -= scale * dx
        fy[segment + 1] -= scale * dy
        segment_dissipation += (tension - elastic) * length_rate

    rotor_angle = y[scalars[S_ROTOR_ANGLE]]
    rotor_rate = y[scalars[S_ROTOR_RATE]]
    cos_r = math.cos(rotor_angle)
    sin_r = math.sin(rotor_angle)
    clamp_moment = 0.0
    clamp_dissipation = 0.0
    facility_fx = fx[facility]
    facility_fy = fy[facility]
    for side in (1.0, -1.0):
        if integers[I_END1_CLAMPED if side > 0.0 else I_END2_CLAMPED] == 0:
            continue  # its root segment is cut
        node = facility + 1 if side > 0.0 else facility - 1
        held = clamp(side, ox[node], oy[node], ovx[node], ovy[node], cos_r, sin_r, rotor_rate,
                     floats[F_ROOT_STIFFNESS], floats[F_ROOT_DAMPING], floats[F_CLAMP_CORE_SQUARED])  # fmt: skip
        fx[node] += held[4]
        fy[node] += held[5]
        facility_fx -= held[4]
        facility_fy -= held[5]
        clamp_moment += held[3]
        clamp_dissipation += held[7]
    fx[facility] = facility_fx
    fy[facility] = facility_fy

    rigged = integers[I_OUTRIGGER] != 0
    for point in range(count):
        bx = ox[point] + px
        by = oy[point] + py
        radius = complex_abs(bx, by, fused)
        pull = -mu / (radius * radius * radius)
        gx = pull * bx
        gy = pull * by
        if rigged and point == facility:
            gx *= floats[F_GRAVITY_SHARE]
            gy *= floats[F_GRAVITY_SHARE]
        ax[point] = fx[point] * inverse_masses[point] + gx
        ay[point] = fy[point] * inverse_masses[point] + gy

    radius_sq = px**2 + py**2
    theta_rate = (pvx * -py + pvy * px) / radius_sq
    reaction = integers[I_REACTION]
    inverse_facility = inverse_masses[facility]
    facility_ax = ax[facility]
    facility_ay = ay[facility]
    if reaction == LVLH:
        scale = -torque / radius_sq * inverse_facility
        facility_ax += -(scale * py)
        facility_ay += scale * px
    outrigger_rate = 0.0
    outrigger_accel = 0.0
    if rigged:
        angle = y[scalars[S_OUTRIGGER_ANGLE]]
        outrigger_rate = y[scalars[S_OUTRIGGER_RATE]]
        cos_a = math.cos(angle)
        sin_a = math.sin(angle)
        sum_x = 0.0
        sum_y = 0.0
        gravity_torque = 0.0
        for item in range(rigger_offsets.shape[0]):
            arm = rigger_offsets[item]
            qx = px + arm * cos_a
            qy = py + arm * sin_a
            rigger_radius = complex_abs(qx, qy, fused)
            pull = -rigger_mu_masses[item] / (rigger_radius * rigger_radius * rigger_radius)
            pull_x = pull * qx
            pull_y = pull * qy
            sum_x += pull_x
            sum_y += pull_y
            gravity_torque += arm * (pull_x * -sin_a + pull_y * cos_a)
        facility_ax += sum_x * inverse_facility
        facility_ay += sum_y * inverse_facility
        outrigger_accel = (gravity_torque - torque) / floats[F_OUTRIGGER_INERTIA]

    for item in range(coordinates.shape[0]):
        derivative[coordinates[item]] = y[rates[item]]
    for point in range(count):
        derivative[velocities[point, 0]] = ax[point] - facility_ax
        derivative[velocities[point, 1]] = ay[point] - facility_ay
    derivative[velocities[facility, 0]] = facility_ax
    derivative[velocities[facility, 1]] = facility_ay
    derivative[scalars[S_ROTOR_RATE]] = (torque + clamp_moment) / floats[F_ROTOR_INERTIA]
    if rigged:
        derivative[scalars[S_OUTRIGGER_RATE]] = outrigger_accel
    derivative[scalars[S_THETA]] = theta_rate
    tip = integers[I_CHORD_NODE]
    tx, ty = ox[tip], oy[tip]
    chord_squared = max(tx * tx + ty * ty, floats[F_SMALLEST_CHORD_SQUARED])
    derivative[scalars[S_CHORD_ANGLE]] = (ovx[tip] * -ty + ovy[tip] * tx) / chord_squared
    stator = 0.0
    if reaction == LVLH:
        stator = theta_rate
    elif reaction == OUTRIGGER:
        stator = outrigger_rate
    derivative[scalars[S_MOTOR_WORK]] = torque * (rotor_rate - stator)
    derivative[scalars[S_AXIAL_WORK]] = 0.0
    derivative[scalars[S_DISSIPATED]] = segment_dissipation + clamp_dissipation
