"""The compiled kernels against the Python reference on a cut tether (issue 27): a broken segment mid-span, a
root segment cut (its clamp let go) and both at once, at the random states of the intact tests, every reaction,
taper and damping. The broken segment's tension is exactly 0 in both, and so are the Jacobian's entries that
would join its two points."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from tether_ros.core.lumped.chain import Cut
from tether_ros.core.lumped.compiled import CompiledEquations, CompiledJacobian, compiled_point_sums, kernel_data
from tether_ros.core.lumped.forces import LumpedEquations
from tether_ros.core.lumped.jacobian import LumpedJacobian
from tether_ros.core.lumped.outputs import point_sums
from tether_ros.core.lumped.plant import LumpedPlant
from tether_ros.core.physics.model import EndBody
from tether_ros.core.records.controls import Controls

from tests.core.lumped.compiled.states import SEGMENTS, combinations, make_plant, random_state
from tests.core.lumped.compiled.test_kernels import RELATIVE_TOLERANCE, TORQUE_NM, failing, matrix_errors, vector_errors
from tests.core.lumped.compiled.test_sums import relative_error

SEED = 27
STATES = 4
NO_BODY = EndBody(0.0, 0.0, 0.0)
MID_SPAN = SEGMENTS + 2
"""End 1's third segment (between points N + 2 and N + 3): no root node on either side."""
CUTS: dict[str, tuple[tuple[int, int], ...]] = {
    "mid-span": ((MID_SPAN, 1),),
    "end 2's root": ((SEGMENTS - 1, 2),),
    "both": ((MID_SPAN, 1), (SEGMENTS - 1, 2)),
}
"""(segment, end) of each cut."""


def cut_plant(reaction: str, taper: str, damping_ratio: float, cuts: str) -> tuple[LumpedPlant, LumpedPlant]:
    """The cut plant (each cut end's body gone with its free chain) and the intact one (whose start the random
    states bend)."""
    lumped = make_plant(reaction, taper, damping_ratio)
    config = lumped.configuration
    broken = tuple(Cut(segment, end, config.end_body(end)) for segment, end in CUTS[cuts])
    bodies = {end: NO_BODY if end in {end for _, end in CUTS[cuts]} else config.end_body(end) for end in (1, 2)}
    return replace(lumped, configuration=replace(config, end1=bodies[1], end2=bodies[2]), cuts=broken), lumped


CASES = [(*combination, cuts) for combination in combinations() for cuts in CUTS]


@pytest.mark.parametrize(("reaction", "taper", "damping_ratio", "cuts"), CASES)
def test_the_compiled_kernels_equal_the_python_ones_to_1e_12_on_a_cut_tether(
    reaction: str, taper: str, damping_ratio: float, cuts: str
) -> None:
    lumped, intact = cut_plant(reaction, taper, damping_ratio, cuts)
    chain, layout = lumped.chain, lumped.layout
    controls = Controls(motor_torque=TORQUE_NM)
    data = kernel_data(chain, layout)
    python = LumpedEquations(chain, layout, controls)
    compiled = CompiledEquations(data, controls)
    python_jacobian = LumpedJacobian(chain, layout)
    compiled_jacobian = CompiledJacobian(data, python_jacobian)
    rng = np.random.default_rng([SEED, len(reaction), len(taper), int(10 * damping_ratio), len(cuts)])
    for _ in range(STATES):
        state, _kinds = random_state(intact, rng)
        vector = layout.pack(state)
        assert failing(vector_errors(lumped, vector, python(0.0, vector), compiled(0.0, vector))) == {}
        reference = python_jacobian.dense(vector, TORQUE_NM)
        assert failing(matrix_errors(lumped, vector, reference, compiled_jacobian.dense(vector, TORQUE_NM))) == {}
        expected, given = point_sums(chain, state), compiled_point_sums(data, state)
        errors = {name: relative_error(getattr(expected, name), getattr(given, name)) for name in expected._fields}
        assert {name: error for name, error in errors.items() if not error <= RELATIVE_TOLERANCE} == {}
        for segment in chain.broken:
            assert expected.tensions[segment] == given.tensions[segment] == 0.0
        if cuts == "mid-span":  # nothing joins the broken segment's two points but the facility's terms, 0 here
            velocities, positions = layout.kernel_indices.velocities, layout.kernel_indices.positions
            inner, outer = MID_SPAN, MID_SPAN + 1
            for matrix in (reference, compiled_jacobian.dense(vector, TORQUE_NM)):
                assert not matrix[np.ix_(velocities[outer], positions[inner])].any()
                assert not matrix[np.ix_(velocities[outer], velocities[inner])].any()
                assert not matrix[np.ix_(velocities[inner], positions[outer])].any()


def test_a_cut_root_lets_go_of_its_clamp_and_the_tether_is_the_points_between_the_cuts() -> None:
    chain = cut_plant("inertial", "uniform", 0.0, "both")[0].chain
    assert chain.tips == (MID_SPAN, SEGMENTS)
    assert chain.clamped == ((1.0, SEGMENTS + 1),)
    assert chain.free_chains() == ((0, SEGMENTS - 1), (MID_SPAN + 1, 2 * SEGMENTS))
    assert chain.chord == (MID_SPAN, 1.0)
    intact = make_plant("inertial", "uniform", 0.0).chain
    np.testing.assert_array_equal(chain.point_masses, intact.point_masses)  # the points keep their masses
    assert (chain.root_stiffness, chain.root_damping) == (intact.root_stiffness, intact.root_damping)
