"""The compiled lumped kernels against the Python ones at generated states (issue 25's surface, issue 23's rule).

hypothesis draws a lumped tether, its bent state and the motor torque (tests.fuzz.lumped_states); the right-hand
side, the Jacobian and the per-step sums must agree to 1e-12 of each component group (the groups and the tolerance
of tests/core/lumped/compiled). `HYPOTHESIS_PROFILE=campaign` draws many more.
"""

from __future__ import annotations

from hypothesis import given

from tether_ros.core.lumped.compiled import CompiledEquations, CompiledJacobian, compiled_point_sums, kernel_data
from tether_ros.core.lumped.forces import LumpedEquations
from tether_ros.core.lumped.jacobian import LumpedJacobian
from tether_ros.core.lumped.outputs import point_sums
from tether_ros.core.records.controls import Controls

from tests.core.lumped.compiled.test_kernels import failing, matrix_errors, vector_errors
from tests.core.lumped.compiled.test_sums import RELATIVE_TOLERANCE, relative_error
from tests.fuzz.lumped_states import GeneratedTether, generated_tethers
from tests.fuzz.profiles import examples

MAX_SEGMENTS = 6


@examples(8, 500)
@given(tether=generated_tethers(MAX_SEGMENTS))
def test_the_compiled_kernels_equal_the_python_ones_at_generated_states(tether: GeneratedTether) -> None:
    lumped, state = tether.build()
    torque = tether.torque
    vector = lumped.layout.pack(state)
    data = kernel_data(lumped.chain, lumped.layout)
    controls = Controls(motor_torque=torque)
    python_rhs = LumpedEquations(lumped.chain, lumped.layout, controls)(0.0, vector)
    compiled_rhs = CompiledEquations(data, controls)(0.0, vector)
    assert failing(vector_errors(lumped, vector, python_rhs, compiled_rhs)) == {}
    reference = LumpedJacobian(lumped.chain, lumped.layout)
    compiled = CompiledJacobian(data, reference).dense(vector, torque)
    assert failing(matrix_errors(lumped, vector, reference.dense(vector, torque), compiled)) == {}
    expected, given_sums = point_sums(lumped.chain, state), compiled_point_sums(data, state)
    for name in expected._fields:
        assert relative_error(getattr(expected, name), getattr(given_sums, name)) <= RELATIVE_TOLERANCE, name
