"""The compiled Jacobian: :class:`~tether_ros.core.lumped.jacobian.LumpedJacobian`'s entries, summed into the dense
matrix or the sparse one's data in the Python path's order.

The Python path lists every entry (segment blocks, clamps, gravity, the reactions, then each node's copy of the
facility's row with the opposite sign, the identity, theta's and the motor power's rows) and sums them into
their places with ``bincount``; this kernel adds the same values in the same order, so the sums agree to the
last bits but where the Python side reduces with BLAS or einsum (the outrigger's sums, a clamp's ``x @ x``).
The sparse matrix, above ``DENSE_UP_TO`` components, has the Python path's pattern.
"""

from __future__ import annotations

import math

import numpy as np

from tether_ros.core.lumped.clamp import CLAMP_GAIN
from tether_ros.core.lumped.compiled.arithmetic import IntArray, kernel, relative_points, segment_span
from tether_ros.core.lumped.compiled.data import (
    F_CLAMP_CORE_SQUARED,
    F_GRAVITY_SHARE,
    F_MU,
    F_OUTRIGGER_INERTIA,
    F_REST_LENGTH,
    F_ROOT_DAMPING,
    F_ROOT_STIFFNESS,
    F_ROTOR_INERTIA,
    I_END1_CLAMPED,
    I_END2_CLAMPED,
    I_FACILITY,
    I_OUTRIGGER,
    I_REACTION,
    LVLH,
    OUTRIGGER,
    S_MOTOR_WORK,
    S_OUTRIGGER_ANGLE,
    S_OUTRIGGER_RATE,
    S_ROTOR_ANGLE,
    S_ROTOR_RATE,
    S_THETA,
)
from tether_ros.core.lumped.compiled.rhs import clamp, segment_tension
from tether_ros.core.records.arrays import FloatArray

FACILITY_ENTRIES = 96
"""At least the entries of the facility's rows (70 with an outrigger), which every node's row repeats."""


@kernel
def clamp_derivatives(side: float, x0: float, x1: float, v0: float, v1: float, cos_r: float, sin_r: float,
                      rotor_rate: float, k_root: float, c_root: float, core_squared: float, force: FloatArray,
                      moment: FloatArray) -> None:  # fmt: skip
    """``LumpedJacobian._clamp_values``: ``force`` (2 x 6, the couple on the node) and ``moment`` (6, on the
    rotor) over (node x, node v, rotor angle, rotor rate), not yet divided by the masses and the inertia."""
    held = clamp(side, x0, x1, v0, v1, cos_r, sin_r, rotor_rate, k_root, c_root, core_squared)
    delta = held[0]
    rate = held[1]
    radius_squared = x0 * x0 + x1 * x1
    total = radius_squared + core_squared
    hold = CLAMP_GAIN * radius_squared / total
    gain = CLAMP_GAIN
    core = total - radius_squared
    turned = (-x1, x0)
    point = (x0, x1)
    cross = x0 * v1 - x1 * v0
    radius_fourth = radius_squared**2
    total_squared = total**2
    total_cubed = math.pow(total, 3.0)  # Python's float ** 3 is C's pow, not two products
    d_delta = (turned[0] / radius_squared, turned[1] / radius_squared, 0.0, 0.0, -1.0, 0.0)
    d_rate = (
        v1 / radius_squared - 2.0 * cross * x0 / radius_fourth,
        -v0 / radius_squared - 2.0 * cross * x1 / radius_fourth,
        turned[0] / radius_squared, turned[1] / radius_squared, 0.0, -1.0,
    )  # fmt: skip
    d_total = (2.0 * x0, 2.0 * x1, 0.0, 0.0, 0.0, 0.0)
    ungated = k_root * delta + c_root * rate
    across = -ungated * gain / total
    radial_scale = -k_root * gain * core
    radial = -k_root * delta**2 * gain * core / total_squared
    hold_scale = gain * 2.0 * core / total_squared
    for column in range(6):
        d_ungated = k_root * d_delta[column] + c_root * d_rate[column]
        d_across = -gain * d_ungated / total + ungated * gain * d_total[column] / total_squared
        d_radial = radial_scale * (
            2.0 * delta * d_delta[column] / total_squared - 2.0 * delta**2 * d_total[column] / total_cubed
        )
        for row in range(2):
            force[row, column] = turned[row] * d_across + point[row] * d_radial
        d_hold = hold_scale * x0 if column == 0 else (hold_scale * x1 if column == 1 else hold_scale * 0.0)
        moment[column] = hold * d_ungated + ungated * d_hold
    force[0, 0] += radial
    force[0, 1] += -across
    force[1, 0] += across
    force[1, 1] += radial


@kernel
def tidal(mu: float, x: float, y: float, scale: float, out: FloatArray) -> None:
    """``jacobian._tidal`` at one position, times ``scale``: ``out`` (2 x 2) is ``d g / d P``."""
    radius_squared = x**2 + y**2
    inverse_cube = 1.0 / (radius_squared * math.sqrt(radius_squared))
    strength = mu * inverse_cube
    point = (x, y)
    for row in range(2):
        for column in range(2):
            unit = 1.0 if row == column else 0.0
            out[row, column] = strength * (3.0 * (point[row] * point[column]) / radius_squared - unit) * scale


@kernel
def jacobian_entries(y: FloatArray, torque: float, positions: IntArray, velocities: IntArray, coordinates: IntArray,
                   rates: IntArray, scalars: IntArray, floats: FloatArray, integers: IntArray,
                   point_masses: FloatArray, stiffness: FloatArray, damping: FloatArray, rigger_masses: FloatArray,
                   rigger_offsets: FloatArray, out: FloatArray, places: IntArray) -> None:  # fmt: skip
    """``d f / d y`` at ``y`` with ``torque`` held (the arrays of :class:`KernelData`), added into ``out``: the
    entry of row ``i`` and column ``j`` at ``out[places[i * size + j]]`` (``places``: ``arange(size^2)`` for the
    dense matrix, row-major; the sparse matrix's slots for its data)."""
    size = y.shape[0]
    count = positions.shape[0]
    facility = integers[I_FACILITY]
    rest_length = floats[F_REST_LENGTH]
    mu = floats[F_MU]
    # The facility's row entries, in order: component (0, 1), column, value.
    entry_rows = np.empty(FACILITY_ENTRIES, dtype=np.intp)
    entry_columns = np.empty(FACILITY_ENTRIES, dtype=np.intp)
    entry_values = np.empty(FACILITY_ENTRIES)
    entries = 0

    px = y[positions[facility, 0]]
    py = y[positions[facility, 1]]
    ox, oy, ovx, ovy = relative_points(y, positions, velocities, facility)

    # Segment blocks K (over positions) and C (over rates), as segments() and the Python path form them.
    segment_count = count - 1
    block_k = np.empty((segment_count, 2, 2))
    block_c = np.empty((segment_count, 2, 2))
    for segment in range(segment_count):
        dx, dy, wx, wy = segment_span(ox, oy, ovx, ovy, segment)
        length = math.sqrt(dx**2 + dy**2)
        length_rate = (dx * wx + dy * wy) / length
        _, tension = segment_tension(stiffness[segment], damping[segment], rest_length, length, length_rate)
        carrying = 1.0 if tension > 0.0 else 0.0
        unit = (dx / length, dy / length)
        rate = (wx, wy)
        k_taut = stiffness[segment] * carrying
        c_taut = damping[segment] * carrying
        across = ((1.0 - unit[0] * unit[0], 0.0 - unit[0] * unit[1]),
                  (0.0 - unit[1] * unit[0], 1.0 - unit[1] * unit[1]))  # fmt: skip
        gradient = (
            k_taut * unit[0] + c_taut * ((across[0][0] * rate[0] + across[0][1] * rate[1]) / length),
            k_taut * unit[1] + c_taut * ((across[1][0] * rate[0] + across[1][1] * rate[1]) / length),
        )
        pull = tension / length
        for row in range(2):
            for column in range(2):
                block_k[segment, row, column] = unit[row] * gradient[column] + pull * across[row][column]
                block_c[segment, row, column] = c_taut * unit[row] * unit[column]
    for is_position in (True, False):
        blocks = block_k if is_position else block_c
        columns_of = positions if is_position else velocities
        for row_second in (False, True):
            for column_second in (False, True):
                sign = (-1.0 if row_second else 1.0) * (1.0 if column_second else -1.0)
                for segment in range(segment_count):
                    row_point = segment + 1 if row_second else segment
                    column_point = segment + 1 if column_second else segment
                    if column_point == facility:  # the facility's offset is 0: it has no column
                        continue
                    coefficient = sign / point_masses[row_point]
                    for row in range(2):
                        for column in range(2):
                            value = blocks[segment, row, column] * coefficient
                            target = columns_of[column_point, column]
                            out[places[velocities[row_point, row] * size + target]] += value
                            if row_point == facility:
                                entry_rows[entries] = row
                                entry_columns[entries] = target
                                entry_values[entries] = value
                                entries += 1

    # Clamps: the node's row, the facility's row and the rotor's, over (node x, node v, rotor angle, rate).
    rotor_angle = y[scalars[S_ROTOR_ANGLE]]
    rotor_rate = y[scalars[S_ROTOR_RATE]]
    cos_r = math.cos(rotor_angle)
    sin_r = math.sin(rotor_angle)
    force = np.empty((2, 6))
    moment = np.empty(6)
    clamp_columns = np.empty(6, dtype=np.intp)
    facility_mass = point_masses[facility]
    for side in (1.0, -1.0):
        if integers[I_END1_CLAMPED if side > 0.0 else I_END2_CLAMPED] == 0:
            continue  # its root segment is cut
        node = facility + 1 if side > 0.0 else facility - 1
        clamp_derivatives(side, ox[node], oy[node], ovx[node], ovy[node], cos_r, sin_r, rotor_rate,
                          floats[F_ROOT_STIFFNESS], floats[F_ROOT_DAMPING], floats[F_CLAMP_CORE_SQUARED], force,
                          moment)  # fmt: skip
        clamp_columns[0] = positions[node, 0]
        clamp_columns[1] = positions[node, 1]
        clamp_columns[2] = velocities[node, 0]
        clamp_columns[3] = velocities[node, 1]
        clamp_columns[4] = scalars[S_ROTOR_ANGLE]
        clamp_columns[5] = scalars[S_ROTOR_RATE]
        node_mass = point_masses[node]
        for row in range(2):
            for column in range(6):
                out[places[velocities[node, row] * size + clamp_columns[column]]] += force[row, column] / node_mass
        for row in range(2):
            for column in range(6):
                value = -force[row, column] / facility_mass
                out[places[velocities[facility, row] * size + clamp_columns[column]]] += value
                entry_rows[entries] = row
                entry_columns[entries] = clamp_columns[column]
                entry_values[entries] = value
                entries += 1
        for column in range(6):
            out[places[scalars[S_ROTOR_RATE] * size + clamp_columns[column]]] += (
                moment[column] / floats[F_ROTOR_INERTIA]
            )

    # Gravity: every point's row over the facility's position, then each node's over its own offset.
    tensors = np.empty((count, 2, 2))
    for item in range(count):
        share = floats[F_GRAVITY_SHARE] if item == facility else 1.0
        tidal(mu, ox[item] + px, oy[item] + py, share, tensors[item])
    for item in range(count):
        for row in range(2):
            for column in range(2):
                value = tensors[item, row, column]
                out[places[velocities[item, row] * size + positions[facility, column]]] += value
                if item == facility:
                    entry_rows[entries] = row
                    entry_columns[entries] = positions[facility, column]
                    entry_values[entries] = value
                    entries += 1
    for item in range(count):
        if item != facility:
            for row in range(2):
                for column in range(2):
                    out[places[velocities[item, row] * size + positions[item, column]]] += tensors[item, row, column]

    reaction = integers[I_REACTION]
    if reaction == LVLH:
        radius_squared = px * px + py * py
        turned = (-py, px)
        point = (px, py)
        quarter = ((0.0, -1.0), (1.0, 0.0))
        scale = -torque / facility_mass
        for row in range(2):
            for column in range(2):
                gradient_lvlh = (quarter[row][column] / radius_squared
                                 - 2.0 * (turned[row] * point[column]) / radius_squared**2)  # fmt: skip
                value = scale * gradient_lvlh
                out[places[velocities[facility, row] * size + positions[facility, column]]] += value
                entry_rows[entries] = row
                entry_columns[entries] = positions[facility, column]
                entry_values[entries] = value
                entries += 1
    if integers[I_OUTRIGGER] != 0:
        angle_index = scalars[S_OUTRIGGER_ANGLE]
        angle = y[angle_index]
        along = (math.cos(angle), math.sin(angle))
        turned_along = (-along[1], along[0])
        rigger_tidal = np.zeros((2, 2))
        rigger_by_angle = np.zeros(2)
        angle_row = np.zeros(2)
        pulls_along = 0.0
        weighted_by_angle = 0.0
        one = np.empty((2, 2))
        for item in range(rigger_offsets.shape[0]):
            arm = rigger_offsets[item]
            qx = px + arm * along[0]
            qy = py + arm * along[1]
            tidal(mu, qx, qy, 1.0, one)
            for row in range(2):
                for column in range(2):
                    one[row, column] *= rigger_masses[item]
            radius_sq = qx**2 + qy**2
            pull = -mu * rigger_masses[item] / (radius_sq * math.sqrt(radius_sq))
            pulls_along += arm * (pull * qx * along[0] + pull * qy * along[1])
            by_angle = (
                (one[0, 0] * turned_along[0] + one[0, 1] * turned_along[1]) * arm,
                (one[1, 0] * turned_along[0] + one[1, 1] * turned_along[1]) * arm,
            )
            weighted = (arm * turned_along[0], arm * turned_along[1])
            for row in range(2):
                rigger_by_angle[row] += by_angle[row]
                for column in range(2):
                    rigger_tidal[row, column] += one[row, column]
                    angle_row[column] += weighted[row] * one[row, column]
            weighted_by_angle += weighted[0] * by_angle[0]
            weighted_by_angle += weighted[1] * by_angle[1]
        for row in range(2):
            for column in range(2):
                value = rigger_tidal[row, column] / facility_mass
                out[places[velocities[facility, row] * size + positions[facility, column]]] += value
                entry_rows[entries] = row
                entry_columns[entries] = positions[facility, column]
                entry_values[entries] = value
                entries += 1
        for row in range(2):
            value = rigger_by_angle[row] / facility_mass
            out[places[velocities[facility, row] * size + angle_index]] += value
            entry_rows[entries] = row
            entry_columns[entries] = angle_index
            entry_values[entries] = value
            entries += 1
        rigger_row = scalars[S_OUTRIGGER_RATE]
        inertia = floats[F_OUTRIGGER_INERTIA]
        out[places[rigger_row * size + positions[facility, 0]]] += angle_row[0] / inertia
        out[places[rigger_row * size + positions[facility, 1]]] += angle_row[1] / inertia
        out[places[rigger_row * size + angle_index]] += (-pulls_along + weighted_by_angle) / inertia

    # A node's acceleration is its own less the facility's.
    for item in range(count):
        if item != facility:
            for entry in range(entries):
                out[places[velocities[item, entry_rows[entry]] * size + entry_columns[entry]]] += -entry_values[entry]
    for item in range(coordinates.shape[0]):
        out[places[coordinates[item] * size + rates[item]]] += 1.0

    fx, fy = px, py
    vx = y[velocities[facility, 0]]
    vy = y[velocities[facility, 1]]
    radius_squared = fx * fx + fy * fy
    theta_rate = (fx * vy - fy * vx) / radius_squared
    theta_columns = (positions[facility, 0], positions[facility, 1], velocities[facility, 0], velocities[facility, 1])
    theta_row = (
        vy / radius_squared - 2.0 * fx * theta_rate / radius_squared,
        -vx / radius_squared - 2.0 * fy * theta_rate / radius_squared,
        -fy / radius_squared,
        fx / radius_squared,
    )
    for column in range(4):
        out[places[scalars[S_THETA] * size + theta_columns[column]]] += theta_row[column]
    power = scalars[S_MOTOR_WORK]
    out[places[power * size + scalars[S_ROTOR_RATE]]] += torque
    if reaction == LVLH:
        for column in range(4):
            out[places[power * size + theta_columns[column]]] += -torque * theta_row[column]
    elif reaction == OUTRIGGER:
        out[places[power * size + scalars[S_OUTRIGGER_RATE]]] += -torque
