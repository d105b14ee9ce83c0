"""The lumped model's Jacobian ``d f / d y``, analytic and sparse, for the implicit solvers (Radau, BDF).

The right-hand side of :mod:`~tether_ros.core.lumped.forces` is differentiated term by term: each taut
segment's tension (stiffness and damper: 2 x 2 blocks on its two points), the root clamps' couples and the
rotor, point-mass gravity (the tidal tensor), the ``lvlh`` reaction on the facility and the outrigger.
Absolute accelerations are differentiated first; a node's row is then its own minus the facility's, since the
vector holds node offsets and rates relative to the facility. Of the integrals, theta's row and the motor
power's are exact; the chord angle's and the dissipation's are left at 0: nothing depends on them, and the
solver's Newton iteration converges on them as soon as it has on the rest.

The matrix is sparse (a node couples to its neighbours, to the facility and, through the facility's
acceleration, to the root nodes and the rotor) and its pattern is fixed for a plant: it is laid out once,
and each evaluation only computes the entries' values and sums them into the compressed columns (or, for
the dense matrix, straight into its places, in the same order).
"""

from __future__ import annotations

import math
from typing import cast

import numpy as np
import scipy.sparse
from numpy.typing import NDArray

from tether_ros.core.lumped.chain import Chain
from tether_ros.core.lumped.clamp import CLAMP_GAIN, clamp, clamp_hold
from tether_ros.core.lumped.forces import segments
from tether_ros.core.lumped.layout import LumpedLayout
from tether_ros.core.physics.model import MotorReaction
from tether_ros.core.records.arrays import FloatArray
from tether_ros.core.records.controls import Controls
from tether_ros.core.run.plant import JacobianFunction

IndexArray = NDArray[np.intp]

DENSE_UP_TO = 128
"""Components of the vector up to which the solvers get the Jacobian dense: LAPACK's LU of a 95 x 95 matrix (N = 10)
beats SuperLU's (BDF on S4 over 2 h: 1,399x real time against 1,084x); at N = 20 (175) they are even, at N = 40
(335) the sparse one is twice as fast for BDF and five times for Radau."""
QUARTER_TURN = np.array([[0.0, -1.0], [1.0, 0.0]])
"""Turns a vector +90 degrees: ``perp(x) = QUARTER_TURN @ x``."""
IDENTITY = np.eye(2)
QUARTER_TURN_ROWS = ((0.0, -1.0), (1.0, 0.0))
IDENTITY_ROWS = ((1.0, 0.0), (0.0, 1.0))
"""The same two matrices as Python floats, for the clamp's scalar arithmetic."""
PAIR_RANGE = range(2)
PAIR = np.arange(2)
ZERO_PAIR = np.zeros(2)
BY_ROTOR_ANGLE = np.array([-1.0, 0.0])
"""d delta / d (rotor angle, rotor rate)."""
BY_ROTOR_RATE = np.array([0.0, -1.0])
"""d delta' / d (rotor angle, rotor rate)."""
for _constant in (QUARTER_TURN, IDENTITY, PAIR, ZERO_PAIR, BY_ROTOR_ANGLE, BY_ROTOR_RATE):
    _constant.flags.writeable = False


def _tidal(mu: float, positions: FloatArray) -> FloatArray:
    """(k, 2, 2): ``d g / d P`` of point-mass gravity ``g = -mu P / |P|^3`` at each position."""
    radius_squared = positions[:, 0] ** 2 + positions[:, 1] ** 2
    inverse_cube = 1.0 / (radius_squared * np.sqrt(radius_squared))
    outer = positions[:, :, None] * positions[:, None, :]
    tensor = 3.0 * outer / radius_squared[:, None, None] - IDENTITY
    result: FloatArray = mu * inverse_cube[:, None, None] * tensor
    return result


def _blocks(row_starts: IndexArray, column_starts: IndexArray) -> tuple[IndexArray, IndexArray]:
    """Rows and columns of 2 x 2 blocks at (row_start + i, column_start + j), block after block, i then j."""
    rows = np.broadcast_to(row_starts[:, None, None] + PAIR[None, :, None], (row_starts.size, 2, 2))
    columns = np.broadcast_to(column_starts[:, None, None] + PAIR[None, None, :], (row_starts.size, 2, 2))
    return rows.ravel(), columns.ravel()


class LumpedJacobian:
    """The Jacobian of :class:`~tether_ros.core.lumped.forces.LumpedEquations` for one plant (any controls).

    Building it lays out the sparse pattern (a few milliseconds at N = 40), so a plant builds it once; a
    solver takes :meth:`bound` to the held controls.
    """

    def __init__(self, chain: Chain, layout: LumpedLayout) -> None:
        self.chain = chain
        self.layout = layout
        count, facility = chain.point_count, chain.facility_index
        self._count, self._facility = count, facility
        share = np.ones(count)
        share[facility] = chain.own_facility_mass / float(chain.point_masses[facility])
        self._gravity_share = share
        indices = layout.kernel_indices
        position_starts, velocity_starts = indices.positions[:, 0], indices.velocities[:, 0]
        self._kernel_indices = indices
        rotor_angle, rotor_rate = layout.index("rotor_angle"), layout.index("rotor_angle_dot")
        rows: list[IndexArray] = []
        columns: list[IndexArray] = []

        def add(block_rows: IndexArray, block_columns: IndexArray) -> None:
            rows.append(np.asarray(block_rows, dtype=np.intp))
            columns.append(np.asarray(block_columns, dtype=np.intp))

        # Segments: point p takes sign_p f, f = T u of segment s; d f / d (x_second - x_first) = K, C for rates.
        first = np.arange(count - 1)
        second = first + 1
        segment_terms: dict[bool, tuple[list[IndexArray], list[FloatArray]]] = {True: ([], []), False: ([], [])}
        for is_position, column_starts in ((True, position_starts), (False, velocity_starts)):
            for row_points, row_sign in ((first, 1.0), (second, -1.0)):
                for column_points, column_sign in ((first, -1.0), (second, 1.0)):
                    keep = column_points != facility  # the facility's offset is 0: it has no column
                    add(*_blocks(velocity_starts[row_points[keep]], column_starts[column_points[keep]]))
                    coefficient = row_sign * column_sign / chain.point_masses[row_points[keep]]
                    which, coefficients = segment_terms[is_position]
                    which.append(np.flatnonzero(keep))
                    coefficients.append(coefficient)
        # Per block matrix (K over positions, then C over rates): its segments' blocks in entry order, and the
        # coefficient of each (sign over the row point's mass), so that one gather and one product make them.
        self._segment_terms = tuple(
            (is_position, np.concatenate(which), np.concatenate(coefficients)[:, None, None])
            for is_position, (which, coefficients) in segment_terms.items()
        )
        # Clamps: the node's and the facility's rows, over the node's position and rate and the rotor.
        self._clamp_nodes = chain.clamped
        for _, node in self._clamp_nodes:
            clamp_columns = np.array([*indices.positions[node], *indices.velocities[node], rotor_angle, rotor_rate])
            for point in (node, facility):
                add(np.repeat(indices.velocities[point], 6), np.tile(clamp_columns, 2))
            add(np.full(6, rotor_rate), clamp_columns)
        # Gravity: every point's row over the facility's position, a node's also over its own offset.
        points = np.arange(count)
        nodes = points[points != facility]
        add(*_blocks(velocity_starts[points], np.full(count, position_starts[facility])))
        add(*_blocks(velocity_starts[nodes], position_starts[nodes]))
        self._nodes = nodes
        facility_block = _blocks(velocity_starts[facility : facility + 1], position_starts[facility : facility + 1])
        if chain.reaction is MotorReaction.LVLH:
            add(*facility_block)
        if chain.outrigger is not None:
            angle = layout.index("outrigger_angle")
            add(*facility_block)
            add(indices.velocities[facility], np.full(2, angle))
            add(np.full(3, layout.index("outrigger_angle_dot")), np.array([*indices.positions[facility], angle]))
        absolute_rows = np.concatenate(rows)
        # Relative rows: a node's acceleration is its own less the facility's.
        facility_rows = np.flatnonzero(np.isin(absolute_rows, indices.velocities[facility]))
        self._facility_entries = facility_rows
        component = absolute_rows[facility_rows] - velocity_starts[facility]
        relative_rows = (velocity_starts[nodes][:, None] + component[None, :]).ravel()
        relative_columns = np.tile(np.concatenate(columns)[facility_rows], nodes.size)
        add(relative_rows, relative_columns)
        # Identity (coordinates' rates), theta and the motor's power.
        coordinates = layout.coordinate_count
        add(indices.coordinates, indices.rates)
        facility_columns = np.array([*indices.positions[facility], *indices.velocities[facility]])
        add(np.full(4, layout.index("theta")), facility_columns)
        power_columns = [rotor_rate]
        if chain.reaction is MotorReaction.LVLH:
            power_columns.extend(facility_columns.tolist())
        elif chain.reaction is MotorReaction.OUTRIGGER:
            power_columns.append(layout.index("outrigger_angle_dot"))
        add(np.full(len(power_columns), layout.index("motor_work")), np.array(power_columns))
        self._identity_values = np.ones(coordinates)
        all_rows, all_columns = np.concatenate(rows), np.concatenate(columns)
        size = layout.size
        keys, slots = np.unique(all_columns * size + all_rows, return_inverse=True)
        self._slots = slots
        self._dense_slots = all_rows * size + all_columns
        """Each entry's place in the dense matrix, row-major: summed there in the same order as into ``_slots``."""
        self._slot_count = keys.size
        self._keys = keys
        self._indices = (keys % size).astype(np.int32)
        self._indptr = np.searchsorted(keys // size, np.arange(size + 1)).astype(np.int32)
        self._shape = (size, size)

    @property
    def shape(self) -> tuple[int, int]:
        return self._shape

    @property
    def pattern(self) -> tuple[NDArray[np.int32], NDArray[np.int32], IndexArray]:
        """The sparse matrix's ``indices`` and ``indptr``, and for each place of the dense matrix (row-major) its
        slot in the sparse matrix's data (-1 off the pattern)."""
        size = self._shape[0]
        slots = np.full(size * size, -1, dtype=np.intp)
        slots[(self._keys % size) * size + self._keys // size] = np.arange(self._keys.size)
        return self._indices, self._indptr, slots

    def _absolute_values(self, y: FloatArray, torque: float) -> list[FloatArray]:
        """Values of the absolute acceleration rows' entries, in the order of the layout built in __init__."""
        chain, layout, facility = self.chain, self.layout, self._facility
        positions = y[self._kernel_indices.positions]
        velocities = y[self._kernel_indices.velocities]
        facility_position = positions[facility].copy()
        offsets = positions.copy()
        offsets[facility] = 0.0
        offset_rates = velocities.copy()
        offset_rates[facility] = 0.0
        values: list[FloatArray] = []

        parts = segments(chain, offsets, offset_rates)
        carrying = parts.tensions > 0.0
        lengths = parts.lengths
        units = parts.vectors / lengths[:, None]
        rates = offset_rates[1:] - offset_rates[:-1]
        across = IDENTITY - units[:, :, None] * units[:, None, :]
        # Times the mask rather than np.where, the same bits: c >= 0 and EA / L0 > 0.
        damping = chain.segment_damping * carrying
        stiffness = chain.segment_stiffness * carrying
        # K = u (k u + c (I - u u) w / L)^T + T (I - u u) / L;  C = c u u^T.
        transverse_rate = np.einsum("kij,kj->ki", across, rates) / lengths[:, None]
        gradient = stiffness[:, None] * units + damping[:, None] * transverse_rate
        block_k = units[:, :, None] * gradient[:, None, :]
        block_k += (parts.tensions / lengths)[:, None, None] * across  # a slack segment's tension is +0
        block_c = damping[:, None, None] * units[:, :, None] * units[:, None, :]
        for is_position, which, coefficient in self._segment_terms:
            block = block_k if is_position else block_c
            values.append((block[which] * coefficient).ravel())

        rotor_angle = float(y[layout.index("rotor_angle")])
        rotor_rate = float(y[layout.index("rotor_angle_dot")])
        rotor = (math.cos(rotor_angle), math.sin(rotor_angle))
        masses = chain.point_masses
        for side, node in self._clamp_nodes:
            values.extend(self._clamp_values(side, offsets[node], offset_rates[node], rotor, rotor_rate))

        tidal = _tidal(chain.mu, offsets + facility_position) * self._gravity_share[:, None, None]
        values.append(tidal.ravel())
        values.append(tidal[self._nodes].ravel())
        facility_mass = float(masses[facility])
        if chain.reaction is MotorReaction.LVLH:
            radius_squared = float(facility_position @ facility_position)
            turned = QUARTER_TURN @ facility_position
            gradient_lvlh = (
                QUARTER_TURN / radius_squared - 2.0 * np.outer(turned, facility_position) / radius_squared**2
            )
            values.append((-torque / facility_mass * gradient_lvlh).ravel())
        if chain.outrigger is not None:
            rigger = chain.outrigger
            angle = float(y[layout.index("outrigger_angle")])
            along = np.array([math.cos(angle), math.sin(angle)])
            turned_along = np.array([-along[1], along[0]])
            points = facility_position + rigger.offsets[:, None] * along
            point_tidal = _tidal(chain.mu, points) * rigger.masses[:, None, None]
            radius_sq = points[:, 0] ** 2 + points[:, 1] ** 2
            pulls = (-chain.mu * rigger.masses / (radius_sq * np.sqrt(radius_sq)))[:, None] * points
            by_angle = np.einsum("kij,j->ki", point_tidal, turned_along) * rigger.offsets[:, None]
            weighted = rigger.offsets[:, None] * turned_along
            values.append((point_tidal.sum(axis=0) / facility_mass).ravel())
            values.append(by_angle.sum(axis=0) / facility_mass)
            angle_row = np.einsum("ki,kij->j", weighted, point_tidal)
            angle_term = -float(rigger.offsets @ (pulls @ along)) + float(np.einsum("ki,ki->", weighted, by_angle))
            values.append(np.append(angle_row, angle_term) / rigger.inertia)
        return values

    def _clamp_values(self, side: float, x: FloatArray, v: FloatArray, rotor: tuple[float, float], rotor_rate: float
                      ) -> tuple[FloatArray, FloatArray, FloatArray]:  # fmt: skip
        """The clamp's node row, facility row and rotor row over (x, v, rotor angle, rotor rate).

        The force on the node is ``F = A perp(x) + B x``, ``A = -(k delta + c delta') G / s``,
        ``B = -k delta^2 G r0^2 / s^2``; the rotor's moment ``m = (k delta + c delta') g``
        (:func:`~tether_ros.core.lumped.forces.clamp`).
        """
        chain = self.chain
        k_root, c_root = chain.root_stiffness, chain.root_damping
        held = clamp(chain, side, x, v, rotor, rotor_rate)
        delta, rate = held.deflection, held.rate
        radius_squared = float(x @ x)
        hold, total = clamp_hold(chain, radius_squared)
        gain = CLAMP_GAIN
        core_squared = total - radius_squared
        # Python floats over the six columns (x, v, rotor angle, rotor rate): numpy's calls on six elements cost
        # four times the arithmetic. Each entry takes the operations, in the order, of the vector form
        # (d_across = -G d_ungated / s + ungated G d_s / s^2, ...), so the bits are the same.
        point = x.tolist()
        turned = (QUARTER_TURN @ x).tolist()
        turned_rate = (QUARTER_TURN @ v).tolist()
        x0, x1 = point
        v0, v1 = v.tolist()
        cross = x0 * v1 - x1 * v0
        radius_fourth = radius_squared**2
        total_squared, total_cubed = total**2, total**3
        d_delta = (turned[0] / radius_squared, turned[1] / radius_squared, 0.0, 0.0, -1.0, 0.0)
        d_rate = (
            -turned_rate[0] / radius_squared - 2.0 * cross * x0 / radius_fourth,
            -turned_rate[1] / radius_squared - 2.0 * cross * x1 / radius_fourth,
            turned[0] / radius_squared, turned[1] / radius_squared, 0.0, -1.0,
        )  # fmt: skip
        d_total = (2.0 * x0, 2.0 * x1, 0.0, 0.0, 0.0, 0.0)
        ungated = k_root * delta + c_root * rate
        d_ungated = [k_root * a + c_root * b for a, b in zip(d_delta, d_rate, strict=True)]
        across = -ungated * gain / total
        d_across = [
            -gain * u / total + ungated * gain * t / total_squared for u, t in zip(d_ungated, d_total, strict=True)
        ]
        radial_scale = -k_root * gain * core_squared
        d_radial = [
            radial_scale * (2.0 * delta * a / total_squared - 2.0 * delta**2 * t / total_cubed)
            for a, t in zip(d_delta, d_total, strict=True)
        ]
        radial = -k_root * delta**2 * gain * core_squared / total_squared
        force = [[turned[i] * a + point[i] * r for a, r in zip(d_across, d_radial, strict=True)] for i in PAIR_RANGE]
        for i in PAIR_RANGE:
            for j in PAIR_RANGE:
                force[i][j] += across * QUARTER_TURN_ROWS[i][j] + radial * IDENTITY_ROWS[i][j]
        hold_scale = gain * 2.0 * core_squared / total_squared
        d_hold = (hold_scale * x0, hold_scale * x1, hold_scale * 0.0, hold_scale * 0.0, hold_scale * 0.0,
                  hold_scale * 0.0)  # fmt: skip
        moment = [hold * u + ungated * h for u, h in zip(d_ungated, d_hold, strict=True)]
        node_mass = float(chain.point_masses[self._facility + (1 if side > 0 else -1)])
        facility_mass = float(chain.point_masses[self._facility])
        inertia = chain.rotor_inertia
        return (
            np.array([value / node_mass for row in force for value in row]),
            np.array([-value / facility_mass for row in force for value in row]),
            np.array([value / inertia for value in moment]),
        )

    def _values(self, y: FloatArray, torque: float) -> FloatArray:
        """Every entry's value, in the layout's order (duplicates summed later)."""
        absolute = np.concatenate(self._absolute_values(y, torque))
        relative = -np.tile(absolute[self._facility_entries], self._nodes.size)
        facility = self._facility
        fx, fy = (float(value) for value in y[self._kernel_indices.positions[facility]])
        vx, vy = (float(value) for value in y[self._kernel_indices.velocities[facility]])
        radius_squared = fx * fx + fy * fy
        theta_rate = (fx * vy - fy * vx) / radius_squared
        theta_row = np.array([
            vy / radius_squared - 2.0 * fx * theta_rate / radius_squared,
            -vx / radius_squared - 2.0 * fy * theta_rate / radius_squared,
            -fy / radius_squared,
            fx / radius_squared,
        ])  # fmt: skip
        power = [torque]
        if self.chain.reaction is MotorReaction.LVLH:
            power.extend((-torque * theta_row).tolist())
        elif self.chain.reaction is MotorReaction.OUTRIGGER:
            power.append(-torque)
        return np.concatenate([absolute, relative, self._identity_values, theta_row, power])

    def matrix(self, y: FloatArray, torque: float) -> scipy.sparse.csc_matrix:
        """``d f / d y`` at ``y`` with the motor torque ``torque`` [N m] held, sparse."""
        data = np.bincount(self._slots, weights=self._values(y, torque), minlength=self._slot_count)
        return scipy.sparse.csc_matrix((data, self._indices, self._indptr), shape=self._shape)

    def dense(self, y: FloatArray, torque: float) -> FloatArray:
        """The same as a dense array, summed straight into it (building the sparse matrix first cost a sixth)."""
        size = self._shape[0]
        flat = np.bincount(self._dense_slots, weights=self._values(y, torque), minlength=size * size)
        return cast(FloatArray, flat.reshape(self._shape))  # weighted: float64

    def bound(self, controls: Controls) -> JacobianFunction:
        """``(t, y) -> d f / d y`` with ``controls`` held, as scipy's implicit solvers call it: dense up to
        :data:`DENSE_UP_TO` components (the solvers then factor it with LAPACK), sparse above."""
        torque = controls.motor_torque
        if self._shape[0] <= DENSE_UP_TO:
            return lambda _time, y: self.dense(y, torque)
        return lambda _time, y: self.matrix(y, torque)
