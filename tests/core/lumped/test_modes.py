"""docs/flexible.md section 6, F1, F3 and F4 at reduced size: the first longitudinal mode, the spin stretch and
the libration period, against their analytic references."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.optimize import brentq

from tether_ros.core.lumped.jacobian import LumpedJacobian
from tether_ros.core.lumped.layout import LumpedState
from tether_ros.core.lumped.plant import LumpedPlant
from tether_ros.core.physics.tether import UniformTether
from tether_ros.core.records.arrays import FloatArray
from tether_ros.core.records.controls import Controls
from tether_ros.core.run.settings import IntegratorSettings

from tests.core.cases import circular_state, small_config
from tests.core.lumped.cases import IMPLICIT, lumped_start, plant, run

FREE_SPACE_MU = 1.0e-6
"""m^3/s^2: gravity too weak to matter (mu / R^3 ~ 1e-27 s^-2)."""
HEAVY_FACILITY_KG = 1.0e9
"""F1's fixed root: a facility 10^7 times the tether."""
TIP_KG = 100.0
MASS_RATIO = 1.6
"""m / M of F1, as flexible.md quotes its errors for."""
F1_TETHER = UniformTether(half_length=1000.0, material_density=16_000.0, cross_section_area=1.0e-5)
"""160 kg per sub-span: m / M = 1.6."""
F1_MODULUS_PA = 1.6e10
"""c = sqrt(E / rho) = 1,000 m/s: omega_1 = beta c / l is about 1 rad/s."""
QUOTED_ERRORS = {1: (-6.51e-2, 5e-5), 2: (-1.69e-2, 5e-5), 5: (-0.274e-2, 5e-6), 10: (-0.0685e-2, 5e-7)}
"""N: (the relative error of the lumped first mode flexible.md quotes, half a unit of its last digit)."""


def _bar_frequency() -> float:
    """rad/s, the fixed-free bar with a tip mass: beta tan(beta) = m / M, omega_1 = beta c / l."""
    beta = brentq(lambda b: b * math.tan(b) - MASS_RATIO, 1e-6, 0.5 * math.pi - 1e-9)
    return beta * math.sqrt(F1_MODULUS_PA / F1_TETHER.material_density) / F1_TETHER.half_length


def _f1_plant(segments: int) -> LumpedPlant:
    config = small_config(F1_TETHER, end_masses=(TIP_KG, TIP_KG), mu=FREE_SPACE_MU, facility_mass=HEAVY_FACILITY_KG)
    return plant(config, segments=segments, modulus=F1_MODULUS_PA)


def _at_rest_stretched(lumped: LumpedPlant, strain: float) -> LumpedState:
    """The tether straight along x, at rest, every segment stretched by ``strain`` (taut, so it has a stiffness)."""
    start = lumped_start(lumped, circular_state(lumped.configuration))
    distances = lumped.chain.material_coordinates * (1.0 + strain)
    offsets = np.stack([distances, np.zeros_like(distances)], axis=1)
    return replace(start, offsets=offsets, offset_rates=np.zeros_like(offsets), rotor_angle=0.0, rotor_rate=0.0)


def _first_longitudinal_mode(lumped: LumpedPlant) -> tuple[float, FloatArray]:
    """rad/s and the shape (end 1's nodes, tip 1), from the Jacobian: the axial (x) block of end 1's nodes,
    ``x'' = A x``, has eigenvalues -omega^2."""
    state = _at_rest_stretched(lumped, 1e-9)
    layout, chain = lumped.layout, lumped.chain
    jacobian = LumpedJacobian(chain, layout).dense(layout.pack(state), 0.0)
    nodes = [layout.index(f"end1_node{j}_dx") for j in range(1, chain.segments_per_span + 1)]
    rates = [layout.index(f"end1_node{j}_dx_dot") for j in range(1, chain.segments_per_span + 1)]
    eigenvalues, vectors = np.linalg.eig(jacobian[np.ix_(rates, nodes)])
    first = int(np.argmax(eigenvalues.real))
    shape = vectors[:, first].real
    return float(math.sqrt(-float(eigenvalues[first].real))), shape / shape[-1]


def _first_longitudinal_frequency(lumped: LumpedPlant) -> float:
    return _first_longitudinal_mode(lumped)[0]


@pytest.mark.parametrize("segments", sorted(QUOTED_ERRORS))
def test_f1_the_first_longitudinal_mode_has_the_lumping_error_flexible_md_quotes(segments: int) -> None:
    error = _first_longitudinal_frequency(_f1_plant(segments)) / _bar_frequency() - 1.0
    quoted, half_unit = QUOTED_ERRORS[segments]
    assert abs(error - quoted) <= half_unit


def test_f1_the_lumping_error_shrinks_as_one_over_n_squared() -> None:
    errors = {n: _first_longitudinal_frequency(_f1_plant(n)) / _bar_frequency() - 1.0 for n in (10, 20, 40)}
    assert errors[10] / errors[20] == pytest.approx(4.0, rel=0.02)
    assert errors[20] / errors[40] == pytest.approx(4.0, rel=0.02)


def _zero_crossings(times: FloatArray, values: FloatArray) -> FloatArray:
    """Times where ``values`` changes sign, by linear interpolation."""
    signs = np.sign(values)
    where = np.flatnonzero(signs[:-1] * signs[1:] < 0.0)
    fraction = values[where] / (values[where] - values[where + 1])
    crossings: FloatArray = times[where] + fraction * (times[where + 1] - times[where])
    return crossings


def test_f1_a_plucked_spinning_tether_rings_at_the_lumped_first_mode() -> None:
    segments, spin = 5, 0.01  # the spin (1 % of omega_1) keeps it taut and shifts the mode by about 1e-4
    lumped = _f1_plant(segments)
    frequency, shape = _first_longitudinal_mode(lumped)
    start = lumped_start(lumped, circular_state(lumped.configuration, psi_dot=spin))
    chain = lumped.chain
    tip = chain.tip_indices[1]
    equilibrium = float(np.linalg.norm(start.offsets[tip]))
    offsets = start.offsets.copy()
    # A pluck in the first mode's shape, 2 mm at the tip: a tenth of the static stretch of the sub-span.
    outward = offsets[tip] / equilibrium
    offsets[chain.facility_index + 1 :] += 2e-3 * shape[:, None] * outward
    samples = [0.01 * k for k in range(1, 3001)]
    settings = IntegratorSettings(method="Radau", rtol=1e-11, atol=1e-9)
    track = run(lumped, replace(start, offsets=offsets), Controls(), 30.0, 30.0, settings, samples)
    times = np.array([state.time for state in track.states[1:-1]])
    radius = np.array([float(np.linalg.norm(state.offsets[tip])) for state in track.states[1:-1]])
    crossings = _zero_crossings(times, radius - equilibrium - 0.5 * (radius.max() + radius.min() - 2 * equilibrium))
    period = 2.0 * float(np.mean(np.diff(crossings)))
    assert 2.0 * math.pi / period == pytest.approx(frequency, rel=1e-3)


def _first_order_stretch(tether: UniformTether, tip_mass: float, spin: float, modulus: float) -> float:
    """m, F3: integral of T(s) / EA, T(s) = M w^2 l + integral_s^l lam w^2 s' ds' (unstretched radii)."""
    length, line = tether.half_length, tether.material_density * tether.cross_section_area
    return spin**2 / (modulus * tether.cross_section_area) * (tip_mass * length**2 + line * length**3 / 3.0)


@pytest.mark.parametrize("segments", [5, 10, 20])
def test_f3_a_steady_spin_stretches_each_sub_span_by_the_integral_to_order_one_over_n_squared(segments: int) -> None:
    spin, modulus = 0.05, 1e14  # strain 4e-6: the stretch's own effect on the radii is below the lumping's
    tether = F1_TETHER
    config = small_config(tether, end_masses=(TIP_KG, 40.0), mu=FREE_SPACE_MU, facility_mass=HEAVY_FACILITY_KG)
    lumped = plant(config, segments, modulus)  # the facility heavy enough not to circle the centre of mass
    outputs = lumped.outputs(lumped_start(lumped, circular_state(lumped.configuration, psi_dot=spin)), Controls())
    for end, tip_mass in ((1, TIP_KG), (2, 40.0)):
        stretch = getattr(outputs, f"end{end}_stretched_length") - tether.half_length
        expected = _first_order_stretch(tether, tip_mass, spin, modulus)
        # The half-masses at the nodes load each segment a little more than the line does: an excess of
        # 0.174 / N^2 with this tip mass, 0.286 / N^2 with the lighter one, at the lumping's order (docs/flexible.md
        # section 7 quotes them; tests/validation/test_flexible_doc_numbers.py computes them again).
        assert 0.1 < (stretch / expected - 1.0) * segments**2 < 0.4


def test_f4_a_hanging_tether_librates_with_the_period_two_pi_over_root_three_n() -> None:
    config = small_config()
    lumped = plant(config, segments=4, modulus=1e11, damping_ratio=0.3)
    start = lumped_start(lumped, circular_state(config, psi=0.01))
    mean_motion = math.sqrt(config.model.earth.mu / circular_state(config).r ** 3)
    expected = 2.0 * math.pi / (math.sqrt(3.0) * mean_motion)
    samples = [10.0 * k for k in range(1, 420)]
    track = run(lumped, start, Controls(), 4200.0, 4200.0, IMPLICIT, samples)
    times = np.array([state.time for state in track.states])
    psi = np.array([lumped.tether_angle(state) for state in track.states])
    crossings = _zero_crossings(times, psi)
    assert len(crossings) >= 2
    assert 2.0 * float(np.mean(np.diff(crossings))) == pytest.approx(expected, rel=1e-2)
