"""The compiled DOP853 (``core/lumped/compiled/dop853.py``) is scipy's DOP853 on the lumped model's compiled kernels.

It cannot agree with scipy's to the bit: scipy sums the stages' combinations and the error estimates with BLAS
dot products, the compiled one stage by stage. The states of one step agree to rounding; the step sizes less
closely, since the error estimate is a cancellation (DOP853's E5 weights sum to zero): a rounding of the stages,
eps |h K|, is 1e-6 of an error held at rtol 1e-11, and the next step size (error^-1/8) moves by ~1e-7, most in
the first steps, whose error is all rounding. Measured on the soft tethers below over 300 steps: first steps
identical to 1 ulp, step sizes within 1.1e-5 relative, the same evaluations (every step accepted or rejected as
scipy's is), states at common times within 1.3e-12 of their scale (max(|y|, 1)); the tolerances have margins.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import DOP853

from tether_ros.core.errors import IntegrationBudgetError, IntegrationFailedError
from tether_ros.core.lumped.compiled.dop853 import CompiledDop853
from tether_ros.core.lumped.layout import LumpedState
from tether_ros.core.lumped.plant import LumpedPlant
from tether_ros.core.lumped.settings import LumpedKernels
from tether_ros.core.physics.model import MotorReaction
from tether_ros.core.records.arrays import FloatArray
from tether_ros.core.records.controls import Controls
from tether_ros.core.run.integrator import EVALUATIONS_MARGIN, EVALUATIONS_PER_STEP, Leg, StepBudget
from tether_ros.core.run.settings import IntegratorSettings

from tests.core.cases import EXPLICIT, SMALL_TETHER, SOFT_ROOT_STIFFNESS, circular_state, small_config
from tests.core.lumped.cases import lumped_start, plant, run
from tests.core.lumped.compiled.states import OUTRIGGER, REACTIONS
from tests.core.test_integrator_work import runaway_state

TORQUE_NM = 200.0
BOUND_S = 1e5
MAX_STEP_S = 5.0
STEPS = 300
FIRST_STEP_RTOL = 1e-15
"""Relative: select_initial_step's arithmetic is elementwise but for its norms (measured 1.1e-16)."""
STEP_SIZE_RTOL = 1e-4
"""Relative, each accepted step's size over :data:`STEPS` steps (measured 1.1e-5)."""
STATE_TOLERANCE = 1e-11
"""Of each component's scale, max(|y|, 1), at common times (measured 1.3e-12 over the steps; 6e-15 in one step)."""
ONE_STEP_TOLERANCE = 1e-13
"""Of each component's scale: one step (and its dense output) from the same state, size and derivative."""


def soft_plant(reaction: str, damping_ratio: float) -> LumpedPlant:
    """Four segments on soft clamps (steps of a few ms at rtol 1e-11), with that motor reaction."""
    config = small_config(
        SMALL_TETHER, reaction=MotorReaction(reaction) if reaction != "outrigger" else MotorReaction.INERTIAL,
        outrigger=OUTRIGGER if reaction == "outrigger" else None, tau_max=5.0e4,
    )  # fmt: skip
    return plant(config, segments=4, damping_ratio=damping_ratio, root_stiffness=SOFT_ROOT_STIFFNESS)


def spinning(lumped: LumpedPlant) -> LumpedState:
    return lumped_start(lumped, circular_state(lumped.configuration, psi_dot=0.01))


def both_solvers(lumped: LumpedPlant, state: LumpedState, first_step: float | None = None
                 ) -> tuple[DOP853, CompiledDop853]:  # fmt: skip
    """scipy's DOP853 and the compiled one from ``state`` on the same equations, tolerances and bounds."""
    controls = Controls(motor_torque=TORQUE_NM)
    equations = lumped.equations(controls, state)
    vector = lumped.layout.pack(state)
    options = {
        "rtol": EXPLICIT.rtol, "atol": EXPLICIT.absolute_tolerance(lumped.layout), "max_step": MAX_STEP_S,
        "first_step": first_step,
    }  # fmt: skip
    compiled = lumped.solver("DOP853", controls)
    assert compiled is not None
    return DOP853(equations, state.time, vector, BOUND_S, **options), compiled(
        equations, state.time, vector, BOUND_S, **options
    )


def relative_to_scale(a: FloatArray, b: FloatArray, scale: FloatArray) -> float:
    return float(np.max(np.abs(a - b) / scale))


CASES = [(reaction, damping) for reaction in REACTIONS for damping in (0.0, 0.3)]


@pytest.mark.parametrize(("reaction", "damping_ratio"), CASES)
def test_the_compiled_dop853_takes_scipys_first_step(reaction: str, damping_ratio: float) -> None:
    scipy_solver, compiled = both_solvers(soft_plant(reaction, damping_ratio), spinning(soft_plant(reaction, 0.0)))
    assert compiled.h_abs == pytest.approx(scipy_solver.h_abs, rel=FIRST_STEP_RTOL, abs=0.0)
    assert compiled.nfev == scipy_solver.nfev == 2


@pytest.mark.parametrize(("reaction", "damping_ratio"), CASES)
def test_one_step_and_its_dense_output_agree_with_scipys_to_rounding(reaction: str, damping_ratio: float) -> None:
    lumped = soft_plant(reaction, damping_ratio)
    start = spinning(lumped)
    scale = np.maximum(np.abs(lumped.layout.pack(start)), 1.0)
    scipy_solver, compiled = both_solvers(lumped, start, first_step=2e-4)
    scipy_solver.step()
    compiled.step()
    assert compiled.t == scipy_solver.t
    assert relative_to_scale(compiled.y, scipy_solver.y, scale) < ONE_STEP_TOLERANCE
    scipy_dense, compiled_dense = scipy_solver.dense_output(), compiled.dense_output()
    for fraction in (0.0, 0.3, 0.5, 0.9, 1.0):
        time = scipy_solver.t_old + fraction * (scipy_solver.t - scipy_solver.t_old)
        assert relative_to_scale(compiled_dense(time), scipy_dense(time), scale) < ONE_STEP_TOLERANCE
    assert compiled.nfev == scipy_solver.nfev


@pytest.mark.parametrize(("reaction", "damping_ratio"), CASES)
def test_the_compiled_dop853_follows_scipys_steps_and_states(reaction: str, damping_ratio: float) -> None:
    lumped = soft_plant(reaction, damping_ratio)
    start = spinning(lumped)
    scale = np.maximum(np.abs(lumped.layout.pack(start)), 1.0)
    scipy_solver, compiled = both_solvers(lumped, start)
    for _ in range(STEPS):
        scipy_solver.step()
        compiled.step()
        assert compiled.step_size == pytest.approx(scipy_solver.step_size, rel=STEP_SIZE_RTOL)
        assert compiled.nfev == scipy_solver.nfev  # the same steps rejected
        time = min(scipy_solver.t, compiled.t)
        along = relative_to_scale(compiled.dense_output()(time), scipy_solver.dense_output()(time), scale)
        assert along < STATE_TOLERANCE
    assert compiled.status == scipy_solver.status == "running"


def test_only_a_compiled_plant_running_dop853_or_cvode_brings_its_own_solver() -> None:
    lumped = soft_plant("inertial", 0.0)
    controls = Controls(motor_torque=TORQUE_NM)
    assert lumped.solver("DOP853", controls) is not None
    assert lumped.solver("RK45", controls) is None
    assert lumped.solver("CVODE_BDF", controls) is not None  # CVODE on the kernels' C callbacks
    assert lumped.with_kernels(LumpedKernels.PYTHON).solver("CVODE_BDF", controls) is None
    assert lumped.with_kernels(LumpedKernels.PYTHON).solver("DOP853", controls) is None


def test_a_run_on_the_compiled_dop853_agrees_with_the_reference_path() -> None:
    """The driver's control steps (carried legs, dense output at each boundary) on both paths."""
    lumped = soft_plant("lvlh", 0.3)
    start = spinning(lumped)
    scale = np.maximum(np.abs(lumped.layout.pack(start)), 1.0)
    controls = Controls(motor_torque=TORQUE_NM)
    compiled = run(lumped, start, controls, 2.0, 0.25)
    reference = run(lumped.with_kernels(LumpedKernels.PYTHON), start, controls, 2.0, 0.25)
    layout = lumped.layout
    for ours, theirs in zip(compiled.states, reference.states, strict=True):
        assert ours.time == theirs.time
        assert relative_to_scale(layout.pack(ours), layout.pack(theirs), scale) < STATE_TOLERANCE
    assert compiled.steps == reference.steps
    assert compiled.nfev == reference.nfev


def test_a_compiled_leg_from_a_state_whose_derivative_is_not_finite_names_the_components() -> None:
    lumped, start = runaway_state()
    with pytest.raises(IntegrationFailedError) as error:
        Leg(lumped, start, Controls(), EXPLICIT, 1.0).locate()
    assert "the equations of motion are not finite at this state (the derivatives of end" in error.value.reason
    assert error.value.time == start.time


@pytest.mark.timeout(60)
@pytest.mark.parametrize("kernels", list(LumpedKernels))
def test_a_compiled_step_that_rejects_forever_stops_at_the_evaluation_budget(kernels: LumpedKernels) -> None:
    """A NaN step size: every try is rejected and the size stays NaN (scipy's DOP853 loops inside ``step()``)."""
    lumped = soft_plant("inertial", 0.0).with_kernels(kernels)
    settings = IntegratorSettings(method="DOP853", rtol=EXPLICIT.rtol, atol=EXPLICIT.atol, max_steps=10)
    budget = StepBudget(settings, 0.0)
    leg = Leg(lumped, spinning(lumped), Controls(), settings, 1.0, first_step=math.nan, budget=budget)
    with pytest.raises(IntegrationBudgetError) as error:
        leg.locate()
    limit = EVALUATIONS_PER_STEP * 10 + EVALUATIONS_MARGIN
    assert f"spent {limit:,} right-hand-side evaluations" in error.value.reason
    assert "rejects step after step" in error.value.reason
    assert limit < budget.evaluations <= limit + DOP853.n_stages  # the compiled one stops after its try
