"""The solver's work is bounded: a state it cannot step from, rejected steps and a runaway state end the step.

Each case hung or tracebacked before (issue 23: a lumped tether's non-finite start looped inside one DOP853
``step()``, since ``integrator.max_steps`` counts only accepted steps); the timeouts make a hang a failure.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from tether_ros.core.enumerations import IntegratorMethod
from tether_ros.core.errors import IntegrationBudgetError, IntegrationFailedError
from tether_ros.core.lumped.layout import LumpedState
from tether_ros.core.lumped.plant import LumpedPlant
from tether_ros.core.records.arrays import FloatArray
from tether_ros.core.records.controls import Controls
from tether_ros.core.rigid.plant import RigidPlant
from tether_ros.core.rigid.state import MotionState
from tether_ros.core.run.integrator import EVALUATIONS_MARGIN, EVALUATIONS_PER_STEP, Stepper, advance
from tether_ros.core.run.plant import RightHandSide
from tether_ros.core.run.settings import IntegratorSettings

from tests.core.cases import EXPLICIT, cartmell_config, circular_state, s4_state, small_config
from tests.core.lumped.cases import IMPLICIT, lumped_start, plant

HANG_GUARD_S = 60
"""s; each case below ends in well under a second when bounded."""
RUNAWAY_DISTANCE_M = 1e170
"""m, a node this far out (and as fast as the spin takes it there): its segment's strain rate overflows."""


def runaway_state(distance_m: float = RUNAWAY_DISTANCE_M) -> tuple[LumpedPlant, LumpedState]:
    """A small lumped tether whose end-1 tip node has run away (as a diverged pre-stretch put it, issue 23):
    the state is finite, its derivative is not."""
    config = small_config()
    lumped = plant(config)
    start = lumped_start(lumped, circular_state(config, psi_dot=0.01))
    offsets, rates = start.offsets.copy(), start.offset_rates.copy()
    scale = distance_m / float(np.linalg.norm(offsets[-1]))
    offsets[-1] *= scale
    rates[-1] *= scale
    return lumped, replace(start, offsets=offsets, offset_rates=rates)


@pytest.mark.timeout(HANG_GUARD_S)
@pytest.mark.parametrize("settings", [EXPLICIT, IMPLICIT], ids=["DOP853", "Radau"])
def test_a_state_whose_derivative_is_not_finite_fails_at_once_naming_the_components(
    settings: IntegratorSettings,
) -> None:
    lumped, start = runaway_state()
    with pytest.raises(IntegrationFailedError) as error:
        advance(lumped, start, Controls(), 1.0, settings=settings)
    assert error.value.time == start.time
    assert error.value.state is not None
    assert "not finite at this state" in error.value.reason
    assert "the derivatives of" in error.value.reason


@pytest.mark.timeout(HANG_GUARD_S)
@pytest.mark.parametrize("method", ["Radau", "BDF"])
def test_a_runaway_state_an_implicit_solver_cannot_factor_fails_without_a_traceback(method: IntegratorMethod) -> None:
    """1e100 m: the derivative is finite but so large that the first step is 0 and ``I / h - J`` infinite."""
    lumped, start = runaway_state(1e100)
    with pytest.raises(IntegrationFailedError, match="could not go on from this state") as error:
        advance(lumped, start, Controls(), 1.0, settings=IntegratorSettings(method=method))
    assert error.value.time < 1e-9
    assert error.value.state is not None


@pytest.mark.timeout(HANG_GUARD_S)
def test_a_carried_leg_from_a_runaway_state_fails_rather_than_hangs() -> None:
    lumped, start = runaway_state()
    stepper: Stepper[LumpedState] = Stepper(EXPLICIT, 1.0, 10.0)
    with pytest.raises(IntegrationFailedError, match="not finite at this state"):
        stepper.step(lumped, start, Controls(), 1.0)


class _BrokenAwayFromStart(RigidPlant):
    """The rigid model with a right-hand side that is not finite anywhere but at the step's start: every
    step the solver tries is rejected, so it never accepts one (what ``max_steps`` alone cannot bound)."""

    calls = 0
    """Evaluations the solver asked of this plant."""

    def equations(self, controls: Controls, state: MotionState) -> RightHandSide:
        real = super().equations(controls, state)
        start = state.time

        def broken(time: float, vector: FloatArray) -> FloatArray:
            self.calls += 1
            derivative = real(time, vector)
            return derivative if time == start else np.full_like(derivative, math.nan)

        return broken


@pytest.mark.timeout(HANG_GUARD_S)
def test_a_control_step_that_rejects_every_step_stops_at_its_evaluation_budget() -> None:
    broken = _BrokenAwayFromStart(cartmell_config())
    with pytest.raises(IntegrationBudgetError) as error:
        advance(broken, s4_state(), Controls(), 1000.0, settings=IntegratorSettings(max_steps=10))
    limit = EVALUATIONS_PER_STEP * 10 + EVALUATIONS_MARGIN
    assert broken.calls == limit  # the evaluation past the limit is refused before it reaches the plant
    assert error.value.time == 0.0
    for words in (f"spent {limit:,} right-hand-side evaluations", "after 0 accepted steps", "rejects step after step"):
        assert words in error.value.reason


def test_the_evaluation_budget_leaves_a_shipped_kind_of_step_alone() -> None:
    """S4's spin-up over 1000 s takes its steps well inside the budget of evaluations."""
    result = advance(RigidPlant(cartmell_config()), s4_state(), Controls(motor_torque=5e6), 1000.0)
    assert result.nfev < EVALUATIONS_PER_STEP * result.steps / 2
