"""CVODE behind the one driver: the same stops, triggers, samples, budgets and failures as scipy's methods."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from tether_ros.core.enumerations import IntegratorMethod, LinearSolverName
from tether_ros.core.errors import IntegrationBudgetError, IntegrationFailedError, IntegratorSettingsError
from tether_ros.core.lumped.layout import LumpedState
from tether_ros.core.lumped.plant import LumpedPlant
from tether_ros.core.physics.model import Configuration
from tether_ros.core.records.controls import Controls
from tether_ros.core.rigid.plant import RigidPlant
from tether_ros.core.rigid.state import MotionState, StateLayout
from tether_ros.core.run.cvode import CvodeSolver
from tether_ros.core.run.integrator import Stepper, StepStatus, advance
from tether_ros.core.run.plant import IN_PLACE, JacobianFunction, RightHandSide
from tether_ros.core.run.settings import IntegratorSettings
from tether_ros.core.run.triggers import AlignmentTrigger, ConditionTrigger, PerigeeTrigger, RootTrigger, TimeTrigger

from tests.core.cases import cartmell_config, circular_state, hanging_state, s4_state, small_config
from tests.core.lumped.cases import lumped_start, plant
from tests.core.test_integrator import Z_MAX, axial_config
from tests.core.test_integrator_work import HANG_GUARD_S, _BrokenAwayFromStart, runaway_state

CVODE_METHODS: list[IntegratorMethod] = ["CVODE_BDF", "CVODE_ADAMS"]
REFERENCE = IntegratorSettings(method="DOP853", rtol=1e-12, atol=1e-12)
EVENT_TIME_TOLERANCE_S = 1e-5
"""s; where a CVODE run at rtol 1e-10 and the reference find the same root (S4's alignment: 4e-7 s apart)."""
PERIGEE_TIME_TOLERANCE_S = 2e-4
"""s; the perigee is a flat root (the radial velocity's slope is small there): scipy's BDF at the same rtol
finds it 6.6e-5 s from the reference, CVODE's BDF 7.6e-5 s."""


def cvode(method: IntegratorMethod, **changes: object) -> IntegratorSettings:
    return IntegratorSettings(method=method, rtol=1e-10, atol=1e-12, **changes)  # type: ignore[arg-type]


@pytest.mark.parametrize("method", CVODE_METHODS)
def test_a_cvode_control_step_agrees_with_the_reference_to_its_tolerance(method: IntegratorMethod) -> None:
    config = cartmell_config()
    controls = Controls(motor_torque=5e6)
    result = advance(RigidPlant(config), s4_state(), controls, 1000.0, settings=cvode(method))
    reference = advance(RigidPlant(config), s4_state(), controls, 1000.0, settings=REFERENCE)
    assert result.status is StepStatus.COMPLETED
    assert result.state.time == 1000.0
    layout = StateLayout.of(config)
    np.testing.assert_allclose(layout.pack(result.state), layout.pack(reference.state), rtol=1e-7, atol=1e-4)


@pytest.mark.parametrize("method", CVODE_METHODS)
def test_on_cvode_a_step_stops_exactly_at_the_end_stop_where_the_reference_does(method: IntegratorMethod) -> None:
    config = axial_config()
    start = hanging_state(config)
    samples = np.arange(1.0, 5000.0).tolist()
    result = advance(RigidPlant(config), start, Controls(axial_force=-500.0), 5000.0, settings=cvode(method),
                     sample_times=samples)  # fmt: skip
    reference = advance(RigidPlant(config), start, Controls(axial_force=-500.0), 5000.0, settings=REFERENCE)
    assert result.status is StepStatus.END_STOP
    assert result.end_stop == -1
    assert result.state.z == -Z_MAX
    assert result.state.time == pytest.approx(reference.state.time, abs=EVENT_TIME_TOLERANCE_S)
    assert [sample.time for sample in result.samples] == [t for t in samples if t <= result.state.time]
    assert min(sample.z for sample in result.samples) >= -Z_MAX


@pytest.mark.parametrize("method", CVODE_METHODS)
def test_on_cvode_root_triggers_fire_where_the_reference_s_do(method: IntegratorMethod) -> None:
    config = cartmell_config()
    spinning = replace(s4_state(), psi=0.3, psi_dot=0.02)
    cases: list[tuple[Configuration, MotionState, RootTrigger, float, float]] = [  # as in test_integrator
        (config, spinning, AlignmentTrigger(end1_up=True, after=10.0), 2000.0, EVENT_TIME_TOLERANCE_S),
        (cartmell_config(axial_drive=True, end2_payload=500.0), replace(s4_state(), psi_dot=0.01),
         PerigeeTrigger(after=0.0), 20_000.0, PERIGEE_TIME_TOLERANCE_S),
        (config, s4_state(), ConditionTrigger(condition=lambda state: state.r - 7_000_000.0, direction=1), 5000.0,
         EVENT_TIME_TOLERANCE_S),
    ]  # fmt: skip
    for configured, start, trigger, span, tolerance in cases:
        rigid = RigidPlant(configured)
        result = advance(rigid, start, Controls(), span, settings=cvode(method), triggers=[trigger])
        reference = advance(rigid, start, Controls(), span, settings=REFERENCE, triggers=[trigger])
        assert result.status is StepStatus.TRIGGERED
        assert result.trigger == trigger
        assert result.state.time == pytest.approx(reference.state.time, abs=tolerance), trigger
    aligned = advance(RigidPlant(config), spinning, Controls(), 2000.0, settings=cvode(method),
                      triggers=[AlignmentTrigger(end1_up=True, after=10.0)]).state  # fmt: skip
    turns = aligned.psi / (2.0 * math.pi)
    assert abs(turns - round(turns)) * 2.0 * math.pi < 1e-9  # located on the dense output to rounding


@pytest.mark.parametrize("method", CVODE_METHODS)
def test_on_cvode_a_time_trigger_stops_exactly_at_its_time(method: IntegratorMethod) -> None:
    trigger = TimeTrigger(time=123.456)
    result = advance(RigidPlant(cartmell_config()), s4_state(), Controls(), 600.0, settings=cvode(method),
                     triggers=[trigger])  # fmt: skip
    assert result.status is StepStatus.TRIGGERED
    assert result.state.time == 123.456


@pytest.mark.parametrize("method", CVODE_METHODS)
def test_cvode_samples_come_from_its_dense_output_at_the_requested_times(method: IntegratorMethod) -> None:
    config = cartmell_config()
    times = [100.0, 250.0, 599.0]
    result = advance(RigidPlant(config), s4_state(), Controls(), 600.0, settings=cvode(method), sample_times=times)
    assert [sample.time for sample in result.samples] == times
    direct = advance(RigidPlant(config), s4_state(), Controls(), 250.0, settings=REFERENCE).state
    assert result.samples[1].r == pytest.approx(direct.r, rel=1e-9)
    assert result.samples[1].psi == pytest.approx(direct.psi, rel=1e-6)


@pytest.mark.parametrize("method", CVODE_METHODS)
def test_a_carried_cvode_leg_agrees_with_fresh_legs_at_every_control_step(method: IntegratorMethod) -> None:
    plant_ = RigidPlant(cartmell_config())
    carried: Stepper[MotionState] = Stepper(cvode(method), 100.0, 1000.0)
    fresh: Stepper[MotionState] = Stepper(cvode(method), 100.0, 1000.0, carry=False)
    layout = StateLayout.of(plant_.configuration)
    state_a = state_b = s4_state()
    for step in range(1, 11):
        state_a = carried.step(plant_, state_a, Controls(motor_torque=5e6), 100.0 * step).state
        state_b = fresh.step(plant_, state_b, Controls(motor_torque=5e6), 100.0 * step).state
        assert state_a.time == state_b.time == 100.0 * step
    np.testing.assert_allclose(layout.pack(state_a), layout.pack(state_b), rtol=1e-7, atol=1e-4)


class _CountedJacobian(LumpedPlant):
    """The lumped plant, counting the calls of its analytic Jacobian."""

    calls = 0

    def jacobian(self, controls: Controls, state: LumpedState) -> JacobianFunction:
        analytic = super().jacobian(controls, state)

        def counted(time: float, vector: np.ndarray) -> object:
            self.calls += 1
            return analytic(time, vector)

        return counted


@pytest.mark.parametrize("method", CVODE_METHODS)
def test_cvode_reports_its_counters_and_takes_the_plant_s_jacobian(method: IntegratorMethod) -> None:
    rigid = advance(RigidPlant(cartmell_config()), s4_state(), Controls(), 100.0, settings=cvode(method))
    assert rigid.nfev > rigid.steps > 0
    assert rigid.njev > 0  # differenced by CVODE: the rigid model has no Jacobian
    assert rigid.nlu == 0  # scikit-sundae does not expose CVODE's count of factorisations
    config = small_config()
    lumped = _CountedJacobian(plant(config).configuration, plant(config).settings)
    start = lumped_start(lumped, circular_state(config, psi_dot=0.01))
    result = advance(lumped, start, Controls(), 10.0, settings=IntegratorSettings(method=method, rtol=1e-8, atol=1e-6))
    assert result.status is StepStatus.COMPLETED
    assert result.njev == lumped.calls > 0


@pytest.mark.timeout(HANG_GUARD_S)
@pytest.mark.parametrize("method", CVODE_METHODS)
def test_on_cvode_a_fall_through_earth_fails_at_the_time_it_reached_printing_nothing(
    method: IntegratorMethod, capfd: pytest.CaptureFixture[str]
) -> None:
    falling = MotionState(r=7e6, theta=0.0, psi=0.0, r_dot=0.0, theta_dot=0.0, psi_dot=0.0)
    with pytest.raises(IntegrationFailedError) as error:
        advance(RigidPlant(cartmell_config()), falling, Controls(), 3000.0, settings=cvode(method))
    assert 900.0 < error.value.time < 1100.0
    assert isinstance(error.value.state, MotionState)
    assert error.value.state.time == error.value.time
    assert "step size fell below the spacing between numbers" in error.value.reason
    printed = capfd.readouterr()
    assert (printed.out, printed.err) == ("", "")  # SUNDIALS's own messages and warnings are caught


@pytest.mark.timeout(HANG_GUARD_S)
@pytest.mark.filterwarnings("ignore::RuntimeWarning")  # numpy's overflows on the runaway states
@pytest.mark.parametrize("method", CVODE_METHODS)
def test_on_cvode_work_is_bounded_and_failures_are_errors_naming_what_happened(method: IntegratorMethod) -> None:
    lumped, start = runaway_state()
    with pytest.raises(IntegrationFailedError, match="not finite at this state"):
        advance(lumped, start, Controls(), 1.0, settings=cvode(method))
    lumped, start = runaway_state(1e100)
    with pytest.raises(IntegrationFailedError, match="CVODE: Convergence tests failed") as error:
        advance(lumped, start, Controls(), 1.0, settings=cvode(method))
    assert error.value.time < 1e-9
    with pytest.raises(IntegrationBudgetError, match=f"{method} took 5 steps .integrator.max_steps."):
        advance(RigidPlant(cartmell_config()), s4_state(), Controls(), 1000.0, settings=cvode(method, max_steps=5))
    broken = _BrokenAwayFromStart(cartmell_config())
    with pytest.raises(IntegrationFailedError):  # CVODE gives up on its own, within the budget of evaluations
        advance(broken, s4_state(), Controls(), 1000.0, settings=cvode(method, max_steps=10))
    assert 0 < broken.calls <= 700


class _DeclaredBand(LumpedPlant):
    """The lumped plant declaring the bandwidths its Jacobian has in today's layout (nearly full)."""

    def bandwidths(self) -> tuple[int, int]:
        start = lumped_start(self, circular_state(self.configuration, psi_dot=0.01))
        rows, columns = np.nonzero(self.jacobian(Controls(), start)(0.0, self.layout.pack(start)))
        return int(np.max(rows - columns)), int(np.max(columns - rows))


def test_cvode_s_band_solver_on_a_plant_declaring_its_bandwidths_agrees_with_the_dense_one() -> None:
    config = small_config()
    banded = _DeclaredBand(plant(config).configuration, plant(config).settings)
    lower, upper = banded.bandwidths() or (0, 0)
    assert 0 < lower < banded.layout.size - 1 or 0 < upper < banded.layout.size - 1  # a band, if a wide one
    start = lumped_start(banded, circular_state(config, psi_dot=0.01))
    dense = IntegratorSettings(method="CVODE_BDF", rtol=1e-9, atol=1e-7)
    band = replace(dense, linear_solver="band")
    with_band = advance(banded, start, Controls(motor_torque=100.0), 100.0, settings=band)
    with_dense = advance(banded, start, Controls(motor_torque=100.0), 100.0, settings=dense)
    np.testing.assert_allclose(banded.layout.pack(with_band.state), banded.layout.pack(with_dense.state),
                               rtol=1e-9, atol=1e-9)  # fmt: skip


def test_the_band_solver_is_refused_off_cvode_and_on_a_plant_without_bandwidths() -> None:
    with pytest.raises(IntegratorSettingsError, match="CVODE's") as error:
        IntegratorSettings(method="BDF", linear_solver="band")
    assert error.value.parameter == "integrator.linear_solver"
    with pytest.raises(IntegratorSettingsError, match="declares no bandwidths") as error:
        advance(RigidPlant(cartmell_config()), s4_state(), Controls(), 10.0,
                settings=IntegratorSettings(method="CVODE_BDF", linear_solver="band"))  # fmt: skip
    assert error.value.parameter == "integrator.linear_solver"


def test_a_cvode_leg_shorter_than_the_rounding_of_its_time_is_crept_over_in_one_euler_step() -> None:
    """CVODE refuses a bound within 2 eps |t| of the start (CV_TOO_CLOSE): at t = 1e7 s a 1e-9 s leg is one."""
    start = 1.0e7
    bound = start + 1.0e-9
    span = bound - start  # 1.86e-9 s: the spacing of numbers at 1e7 s
    solver = CvodeSolver(lambda _t, y: -y, start, np.array([1.0, 2.0]), bound, method="BDF", rtol=1e-10, atol=1e-12)
    assert solver.step() is None
    assert (solver.status, solver.t) == ("finished", bound)
    np.testing.assert_allclose(solver.y, [1.0 - span, 2.0 - 2.0 * span], rtol=1e-15)
    dense = solver.dense_output()  # no time lies between the two: the ends
    np.testing.assert_allclose(np.array([dense(start), dense(bound)]), np.array([[1.0, 2.0], solver.y]), rtol=1e-15)


NEVER = ConditionTrigger(condition=lambda _state: -1.0, direction=1, after=-1.0)
"""A trigger whose condition never changes sign: watched after every step, it keeps a leg one step at a time."""


@pytest.mark.parametrize("method", CVODE_METHODS)
def test_a_carried_cvode_leg_watching_nothing_goes_to_each_boundary_in_one_call_bit_for_bit(
    method: IntegratorMethod,
) -> None:
    config = small_config()
    lumped = plant(config)
    start = lumped_start(lumped, circular_state(config, psi_dot=0.01))
    settings = IntegratorSettings(method=method, rtol=1e-9, atol=1e-7)
    in_one_call: Stepper[LumpedState] = Stepper(settings, 5.0, 60.0)
    step_by_step: Stepper[LumpedState] = Stepper(settings, 5.0, 60.0)
    a = b = start
    for step in range(1, 13):
        a = in_one_call.step(lumped, a, Controls(), 5.0 * step).state
        b = step_by_step.step(lumped, b, Controls(), 5.0 * step, triggers=(NEVER,)).state
        assert np.array_equal(lumped.layout.pack(a), lumped.layout.pack(b))
        assert in_one_call.leg is not None
        assert step_by_step.leg is not None
        # the size a new leg would start with: the last step's, as the right-hand side saw it
        assert in_one_call.leg.step_size == step_by_step.leg.step_size
    one_call, stepped = in_one_call.leg, step_by_step.leg
    assert one_call is not None
    assert stepped is not None
    assert stepped.steps > 12
    assert one_call.nfev == stepped.nfev
    # counted as CVODE's tries: the accepted steps, and any retried
    assert stepped.steps <= one_call.steps <= stepped.steps * 1.1


@pytest.mark.parametrize("method", CVODE_METHODS)
def test_a_carried_cvode_leg_in_one_call_is_bounded_by_max_steps_and_says_where_it_got(
    method: IntegratorMethod,
) -> None:
    stepper: Stepper[MotionState] = Stepper(cvode(method, max_steps=5), 1000.0, 1000.0)
    with pytest.raises(IntegrationBudgetError, match=f"{method} took 5 steps .integrator.max_steps.") as error:
        stepper.step(RigidPlant(cartmell_config()), s4_state(), Controls(motor_torque=5e6), 1000.0)
    assert 0.0 < error.value.time < 1000.0
    assert isinstance(error.value.state, MotionState)
    assert error.value.state.time == error.value.time


class _Allocating(LumpedPlant):
    """The lumped plant with its kernels' in-place forms hidden: CVODE calls them on copies of its arrays."""

    def equations(self, controls: Controls, state: LumpedState) -> RightHandSide:
        equations = super().equations(controls, state)
        return lambda time, vector: equations(time, vector)

    def jacobian(self, controls: Controls, state: LumpedState) -> JacobianFunction:
        jacobian = super().jacobian(controls, state)
        return lambda time, vector: jacobian(time, vector)


@pytest.mark.parametrize("linear_solver", ["dense", "band"])
def test_on_cvode_the_in_place_kernels_give_the_allocating_kernels_run_bit_for_bit_with_the_same_counts(
    linear_solver: LinearSolverName,
) -> None:
    config = small_config()
    in_place = plant(config, 4, damping_ratio=0.3)
    allocating = _Allocating(in_place.configuration, in_place.settings)
    start = lumped_start(in_place, circular_state(config, psi_dot=0.01))
    assert hasattr(in_place.equations(Controls(), start), IN_PLACE)
    assert hasattr(in_place.jacobian(Controls(), start), IN_PLACE)
    settings = IntegratorSettings(method="CVODE_BDF", rtol=1e-9, atol=1e-7, linear_solver=linear_solver)
    steppers: list[Stepper[LumpedState]] = [Stepper(settings, 5.0, 60.0), Stepper(settings, 5.0, 60.0)]
    states = [start, start]
    counts = [[0, 0], [0, 0]]
    for step in range(1, 13):
        for which, lumped in enumerate((in_place, allocating)):
            result = steppers[which].step(lumped, states[which], Controls(motor_torque=100.0), 5.0 * step)
            states[which] = result.state
            counts[which][0] += result.nfev
            counts[which][1] += result.njev
        assert np.array_equal(in_place.layout.pack(states[0]), in_place.layout.pack(states[1]))
    assert counts[0] == counts[1]
    assert counts[0][1] > 0
