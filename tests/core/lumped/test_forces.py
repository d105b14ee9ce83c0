"""The right-hand side against an independent sympy derivation, and the Jacobian against differences.

The reference takes every point's inertial position as a coordinate, writes the potential (point-mass gravity,
the segments' strain energy, the clamps' ``k delta^2 g / 2`` with ``delta`` from atan2 and the hold
``g = G r^2 / (r^2 + r0^2)``), the Rayleigh function of the dampers (the clamps' ``c g delta'^2 / 2``) and
the motor's virtual work (``tau`` on the rotor; ``-tau`` on the facility's polar angle for ``lvlh``, on the
outrigger's angle for ``outrigger``), and differentiates them symbolically; the kinetic energy is diagonal in
these coordinates. It is evaluated in 30-digit arithmetic (mpmath).
"""

from __future__ import annotations

import math

import mpmath  # type: ignore[import-untyped]
import numpy as np
import pytest
import scipy.sparse
import sympy  # type: ignore[import-untyped]

from tether_ros.core.lumped.clamp import CLAMP_CORE, clamp
from tether_ros.core.lumped.forces import segments, tension_law
from tether_ros.core.lumped.jacobian import DENSE_UP_TO, LumpedJacobian
from tether_ros.core.lumped.layout import LumpedState
from tether_ros.core.lumped.plant import LumpedPlant
from tether_ros.core.lumped.settings import LumpedKernels
from tether_ros.core.physics.model import MotorReaction, Outrigger
from tether_ros.core.physics.tether import TaperedTether
from tether_ros.core.records.arrays import FloatArray
from tether_ros.core.records.controls import Controls

from tests.core.cases import circular_state, small_config
from tests.core.lumped.cases import lumped_start, plant

TORQUE_NM = 3.0e4
RANDOM_STATES = 3
TEST_STRAIN = 1e-2
"""Each segment's stretch before the random offsets (of about 0.5 % of a segment): every one stays taut."""


def _random_state(lumped: LumpedPlant, seed: int) -> LumpedState:
    """A taut, bent, moving tether: the pre-stretched start with random offsets, rates and rotor angle."""
    start = lumped_start(lumped, circular_state(lumped.configuration, psi=0.4, psi_dot=0.01))
    rng = np.random.default_rng(seed)
    chain = lumped.chain
    offsets = start.offsets * (1.0 + TEST_STRAIN) + rng.normal(0.0, 20.0, start.offsets.shape)
    rates = start.offset_rates + rng.normal(0.0, 0.3, start.offsets.shape)
    offsets[chain.facility_index] = 0.0
    rates[chain.facility_index] = 0.0
    state = LumpedState(
        time=0.0, facility_position=start.facility_position, facility_velocity=start.facility_velocity,
        offsets=offsets, offset_rates=rates, rotor_angle=start.rotor_angle + rng.normal(0.0, 0.01),
        rotor_rate=start.rotor_rate + rng.normal(0.0, 0.01),
        outrigger_angle=start.outrigger_angle + (0.3 if chain.outrigger is not None else 0.0),
        outrigger_rate=start.outrigger_rate + (0.002 if chain.outrigger is not None else 0.0),
        theta=start.theta, chord_angle=start.chord_angle,
    )  # fmt: skip
    parts = segments(chain, state.offsets, state.offset_rates)
    assert np.all(parts.tensions > 0.0)  # the reference has no slack rule
    return state


def _reference_accelerations(lumped: LumpedPlant, state: LumpedState, torque: float) -> dict[str, FloatArray]:
    """Absolute point accelerations, rotor and outrigger accelerations, dissipated and motor power (sympy)."""
    chain = lumped.chain
    count, facility = chain.point_count, chain.facility_index
    xs = sympy.symbols(f"x0:{count}", real=True)
    ys = sympy.symbols(f"y0:{count}", real=True)
    vxs = sympy.symbols(f"vx0:{count}", real=True)
    vys = sympy.symbols(f"vy0:{count}", real=True)
    rotor, rotor_rate, rig, rig_rate = sympy.symbols("a a_dot chi chi_dot", real=True)
    mu = chain.mu
    masses = [float(m) for m in chain.point_masses]
    gravity_masses = list(masses)
    gravity_masses[facility] = chain.own_facility_mass
    potential = sum(-mu * gravity_masses[k] / sympy.sqrt(xs[k] ** 2 + ys[k] ** 2) for k in range(count))
    rayleigh = 0
    for k in range(count - 1):
        dx, dy = xs[k + 1] - xs[k], ys[k + 1] - ys[k]
        length = sympy.sqrt(dx**2 + dy**2)
        rate = (dx * (vxs[k + 1] - vxs[k]) + dy * (vys[k + 1] - vys[k])) / length
        potential += float(chain.segment_stiffness[k]) * (length - chain.rest_length) ** 2 / 2
        rayleigh += float(chain.segment_damping[k]) * rate**2 / 2
    for node, side in ((facility + 1, 1), (facility - 1, -1)):
        dx, dy = xs[node] - xs[facility], ys[node] - ys[facility]
        cross = sympy.cos(rotor) * dy - sympy.sin(rotor) * dx
        dot = sympy.cos(rotor) * dx + sympy.sin(rotor) * dy
        deflection = sympy.atan2(side * cross, side * dot)
        rate = sum(sympy.diff(deflection, q) * v for q, v in
                   ((xs[node], vxs[node]), (ys[node], vys[node]), (xs[facility], vxs[facility]),
                    (ys[facility], vys[facility]), (rotor, rotor_rate)))  # fmt: skip
        core = (CLAMP_CORE * chain.rest_length) ** 2
        hold = (1 + CLAMP_CORE**2) * (dx**2 + dy**2) / (dx**2 + dy**2 + core)
        potential += chain.root_stiffness * deflection**2 * hold / 2
        rayleigh += chain.root_damping * hold * rate**2 / 2
    polar = sympy.atan2(ys[facility], xs[facility])
    outrigger = chain.outrigger
    if outrigger is not None:
        for mass, arm in zip(outrigger.masses.tolist(), outrigger.offsets.tolist(), strict=True):
            px = xs[facility] + arm * sympy.cos(rig)
            py = ys[facility] + arm * sympy.sin(rig)
            potential += -mu * mass / sympy.sqrt(px**2 + py**2)
    work = {MotorReaction.INERTIAL: torque * rotor, MotorReaction.LVLH: torque * (rotor - polar),
            MotorReaction.OUTRIGGER: torque * (rotor - rig)}[chain.reaction]  # fmt: skip
    values = {rotor: state.rotor_angle, rotor_rate: state.rotor_rate, rig: state.outrigger_angle,
              rig_rate: state.outrigger_rate}  # fmt: skip
    positions, velocities = state.positions, state.velocities
    for k in range(count):
        values.update({xs[k]: positions[k, 0], ys[k]: positions[k, 1], vxs[k]: velocities[k, 0],
                       vys[k]: velocities[k, 1]})  # fmt: skip
    symbols = list(values)
    numbers = [mpmath.mpf(float(value)) for value in values.values()]

    def evaluate(expression: object) -> float:
        with mpmath.workdps(30):
            return float(sympy.lambdify(symbols, expression, modules="mpmath")(*numbers))

    def generalised_force(coordinate: object, rate: object) -> float:
        return evaluate(-sympy.diff(potential, coordinate) - sympy.diff(rayleigh, rate) + sympy.diff(work, coordinate))

    accelerations = np.array([[generalised_force(xs[k], vxs[k]) / masses[k], generalised_force(ys[k], vys[k])
                               / masses[k]] for k in range(count)])  # fmt: skip
    result = {
        "points": accelerations,
        "rotor": np.array([generalised_force(rotor, rotor_rate) / chain.rotor_inertia]),
        "dissipation": np.array([evaluate(2 * rayleigh)]),
    }
    if outrigger is not None:
        result["outrigger"] = np.array([generalised_force(rig, rig_rate) / outrigger.inertia])
    return result


CASES = {
    "uniform, inertial": lambda: plant(small_config(), segments=2, damping_ratio=0.2, root_damping=3.0e4),
    "uniform, lvlh": lambda: plant(small_config(reaction=MotorReaction.LVLH), segments=2, damping_ratio=0.1),
    "tapered, outrigger, default clamp": lambda: plant(
        small_config(
            TaperedTether(
                half_length=8000.0,
                material_density=1330.0,
                strength=7e9,
                design_tip_speed=1500.0,
                design_tip_mass=300.0,
            ),
            outrigger=Outrigger(counter_mass=200.0, half_length=30.0, line_density=1.0),
        ),
        segments=1,
        damping_ratio=0.05,
    ),  # fmt: skip
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_the_right_hand_side_equals_a_sympy_derivation_at_random_states(case: str) -> None:
    lumped = CASES[case]()
    layout = lumped.layout
    chain = lumped.chain
    for seed in range(RANDOM_STATES):
        state = _random_state(lumped, seed)
        derivative = lumped.equations(Controls(motor_torque=TORQUE_NM), state)(0.0, layout.pack(state))
        reference = _reference_accelerations(lumped, state, TORQUE_NM)
        relative = derivative[layout.kernel_indices.velocities]
        facility_accel = relative[chain.facility_index]
        absolute = relative + facility_accel
        absolute[chain.facility_index] = facility_accel
        # Gravity is about 8 m/s^2 on every point; the tether's own forces are far smaller and are what the
        # comparison is about, so node accelerations are compared relative to the facility's.
        expected = reference["points"] - reference["points"][chain.facility_index]
        internal = relative.copy()
        internal[chain.facility_index] = 0.0
        expected[chain.facility_index] = 0.0
        scale = float(np.abs(expected).max())
        assert np.allclose(internal, expected, rtol=0.0, atol=1e-10 * scale + 1e-13), (case, seed)
        assert np.allclose(facility_accel, reference["points"][chain.facility_index], rtol=1e-13, atol=0.0)
        rotor_accel = derivative[layout.index("rotor_angle_dot")]
        assert math.isclose(rotor_accel, float(reference["rotor"][0]), rel_tol=1e-9, abs_tol=1e-12)
        if "outrigger" in reference:
            outrigger_accel = derivative[layout.index("outrigger_angle_dot")]
            assert math.isclose(outrigger_accel, float(reference["outrigger"][0]), rel_tol=1e-9, abs_tol=1e-15)
        dissipation = derivative[layout.index("dissipated_energy")]
        assert math.isclose(dissipation, float(reference["dissipation"][0]), rel_tol=1e-9, abs_tol=1e-12)


@pytest.mark.parametrize("case", sorted(CASES))
def test_the_jacobian_equals_central_differences_of_the_right_hand_side(case: str) -> None:
    lumped = CASES[case]()
    layout = lumped.layout
    controls = Controls(motor_torque=TORQUE_NM)
    state = _random_state(lumped, 7)
    vector = layout.pack(state)
    equations = lumped.equations(controls, state)
    analytic = LumpedJacobian(lumped.chain, layout).dense(vector, controls.motor_torque)
    numeric = np.zeros_like(analytic)
    for column in range(vector.size):
        step = 1e-5 * max(1.0, abs(float(vector[column])))
        up, down = vector.copy(), vector.copy()
        up[column] += step
        down[column] -= step
        numeric[:, column] = (equations(0.0, up) - equations(0.0, down)) / (2.0 * step)
    for integral in ("chord_angle", "dissipated_energy"):
        numeric[layout.index(integral)] = 0.0  # left out of the Jacobian on purpose (its module docstring)
    row_scale = np.abs(numeric).max(axis=1, keepdims=True) + 1e-300
    assert float(np.max(np.abs(analytic - numeric) / row_scale)) < 1e-6
    sparse = LumpedJacobian(lumped.chain, layout).matrix(vector, controls.motor_torque)
    assert scipy.sparse.issparse(sparse)
    assert sparse.nnz < 0.25 * vector.size**2
    # The plant's Python path hands the solvers this matrix (the compiled one: tests/core/lumped/compiled).
    given = lumped.with_kernels(LumpedKernels.PYTHON).jacobian(controls, state)(0.0, vector)
    assert np.array_equal(given.toarray() if scipy.sparse.issparse(given) else given, analytic)


@pytest.mark.parametrize("damping_ratio", [0.0, 0.3])
def test_the_tension_law_is_the_masked_formula_bit_for_bit_with_positive_zeros_where_slack(
    damping_ratio: float,
) -> None:
    # The law is written without np.where for speed; the masked formula is the spec's, and a slack
    # segment's tension must be +0 (a -0 would change the shape's bits and the Jacobian's mask).
    chain = plant(small_config(), segments=6, damping_ratio=damping_ratio).chain
    rng = np.random.default_rng(11)
    rest = chain.rest_length
    lengths = rest * np.concatenate([[1.0, 1.0 + 1e-12, 1.0 - 1e-12], rng.uniform(0.9, 1.1, chain.point_count - 4)])
    rates = np.concatenate([[-1.0, 0.0, 1.0], rng.normal(0.0, 5.0, chain.point_count - 4)])
    elastic, tensions = tension_law(chain, lengths, rates)
    taut = lengths - rest > 0.0
    expected_elastic = np.where(taut, chain.segment_stiffness * (lengths - rest), 0.0)
    damped = np.maximum(expected_elastic + chain.segment_damping * rates, 0.0)
    expected_tensions = np.where(taut, damped, 0.0)
    assert np.array_equal(elastic, expected_elastic)
    assert np.array_equal(tensions, expected_tensions)
    assert not np.any(np.signbit(elastic))
    assert not np.any(np.signbit(tensions))
    assert 0 < np.count_nonzero(taut) < taut.size  # both branches are exercised


@pytest.mark.parametrize("case", sorted(CASES))
def test_the_dense_jacobian_is_the_sparse_one_bit_for_bit(case: str) -> None:
    # dense() sums the entries straight into the matrix; the order of the sums is the sparse one's.
    lumped = CASES[case]()
    jacobian = LumpedJacobian(lumped.chain, lumped.layout)
    for seed in range(RANDOM_STATES):
        vector = lumped.layout.pack(_random_state(lumped, seed))
        dense = jacobian.dense(vector, TORQUE_NM)
        assert np.array_equal(dense, jacobian.matrix(vector, TORQUE_NM).toarray()), (case, seed)
        assert np.count_nonzero(dense) > vector.size  # more than the identity block: not trivially equal


@pytest.mark.parametrize(("segments", "sparse"), [(10, False), (20, True)])
def test_the_solvers_get_the_jacobian_dense_for_a_short_vector_and_sparse_for_a_long_one(
    segments: int, sparse: bool
) -> None:
    lumped = plant(small_config(), segments=segments)
    state = lumped_start(lumped, circular_state(small_config()))
    vector = lumped.layout.pack(state)
    assert (vector.size > DENSE_UP_TO) is sparse
    given = lumped.jacobian(Controls(motor_torque=TORQUE_NM), state)(0.0, vector)
    assert scipy.sparse.issparse(given) is sparse


def test_a_root_folded_onto_the_facility_meets_a_clamp_that_lets_go_instead_of_a_singular_couple() -> None:
    lumped = plant(small_config(), segments=2, root_damping=0.0)
    chain = lumped.chain
    core = CLAMP_CORE * chain.rest_length
    nominal = clamp(chain, 1.0, (chain.rest_length, 0.0), (0.0, 0.0), (math.cos(0.3), math.sin(0.3)), 0.0)
    assert nominal.hold == pytest.approx(1.0, rel=1e-15)
    assert nominal.energy == pytest.approx(0.5 * chain.root_stiffness * 0.3**2, rel=1e-15)
    strengths = []
    for radius in (1e-2 * core, 1e-4 * core, 1e-8 * core):
        folded = clamp(chain, 1.0, (radius, 0.0), (0.0, 0.5), (math.cos(0.3), math.sin(0.3)), 0.0)
        assert folded.hold == pytest.approx((1.0 + CLAMP_CORE**2) * radius**2 / (radius**2 + core**2), rel=1e-12)
        strengths.append(math.hypot(*folded.force))
    # The spec's couple k delta / r would grow a million-fold over these radii; the hold's stays bounded by
    # k delta G / r0 and falls with the radius (the damper's share, c v G / r0^2, is bounded too).
    assert max(strengths) < 2.0 * chain.root_stiffness * 0.3 / core + 1.0
    assert strengths[-1] <= strengths[0]
