"""Stepping API for a control loop: advance one zero-order-hold step with scipy's ``solve_ivp``.

A step ends at its full length, at an axial end stop (``|z| = z_max``, never integrated past), or at
the first trigger. Root-located events use solve_ivp's terminal events on its dense output, so their
instants are exact to rounding. :func:`simulate` chains steps for tests and the headless runner.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from enum import StrEnum

from scipy.integrate import solve_ivp

from tether_ros.core.checks import require_finite, require_positive
from tether_ros.core.dynamics import EquationsOfMotion, accelerations, motor_rate
from tether_ros.core.errors import (
    ControlLimitError,
    IntegrationFailedError,
    IntegratorSettingsError,
    StateValueError,
)
from tether_ros.core.model import Configuration
from tether_ros.core.state import Controls, MotionState, StateLayout
from tether_ros.core.tether import FloatArray
from tether_ros.core.triggers import RootTrigger, TimeTrigger, Trigger, arming_time, trigger_condition

METHODS = ("DOP853", "RK45", "RK23", "Radau", "BDF", "LSODA")
"""solve_ivp methods accepted by :class:`IntegratorSettings`."""

LIMIT_SLACK = 1e-12
"""Relative slack on actuator limits, so a command clipped exactly to a limit is accepted."""


@dataclass(frozen=True)
class IntegratorSettings:
    """solve_ivp method and tolerances."""

    method: str = "DOP853"
    rtol: float = 1e-10
    atol: float = 1e-12
    """Absolute tolerance, the same for every component of the state vector (SI units)."""
    max_step: float = math.inf
    """s, largest integrator step."""

    def __post_init__(self) -> None:
        if self.method not in METHODS:
            raise IntegratorSettingsError("integrator.method", self.method, f"must be one of {', '.join(METHODS)}")
        require_positive("integrator.rtol", self.rtol, IntegratorSettingsError)
        if self.rtol >= 1.0:
            raise IntegratorSettingsError("integrator.rtol", self.rtol, "must be < 1")
        require_positive("integrator.atol", self.atol, IntegratorSettingsError)
        if not self.max_step > 0.0:
            raise IntegratorSettingsError("integrator.max_step", self.max_step, "must be > 0 (inf for unlimited)")


class StepStatus(StrEnum):
    """Why a step ended."""

    COMPLETED = "completed"
    """The full step length was integrated."""
    END_STOP = "end_stop"
    """The facility reached an axial end stop moving outwards."""
    TRIGGERED = "triggered"
    """A trigger's condition was met; ``StepResult.trigger`` says which."""


@dataclass(frozen=True)
class StepResult:
    """Outcome of :func:`advance`."""

    state: MotionState
    status: StepStatus
    nfev: int
    """Right-hand-side evaluations."""
    njev: int
    """Jacobian evaluations (implicit methods)."""
    nlu: int
    """LU decompositions (implicit methods)."""
    steps: int
    """Accepted integrator steps."""
    end_stop: int = 0
    """+1 (z = +z_max) or -1 (z = -z_max) for an END_STOP, else 0."""
    trigger: Trigger | None = None
    """The trigger that ended the step."""
    samples: tuple[MotionState, ...] = field(default=(), repr=False)
    """States at the requested sample times inside the step, from the dense output."""


@dataclass
class _Counters:
    nfev: int = 0
    njev: int = 0
    nlu: int = 0
    steps: int = 0


def check_controls(config: Configuration, state: MotionState, controls: Controls) -> None:
    """Refuse commands beyond the actuator limits (torque, power at the present rotor rate, force)."""
    limits = config.model.limits
    torque = abs(controls.motor_torque)
    if torque > limits.tau_max * (1.0 + LIMIT_SLACK):
        raise ControlLimitError("controls.motor_torque", controls.motor_torque, f"|tau| > tau_max = {limits.tau_max}")
    if limits.power_max is not None:
        power = torque * abs(motor_rate(config, state))
        if power > limits.power_max * (1.0 + LIMIT_SLACK):
            raise ControlLimitError(
                "controls.motor_torque", controls.motor_torque, f"motor power {power} W > power_max"
            )
    if abs(controls.axial_force) > limits.force_max * (1.0 + LIMIT_SLACK):
        raise ControlLimitError("controls.axial_force", controls.axial_force, f"|F_z| > force_max = {limits.force_max}")


def _end_stop_now(config: Configuration, state: MotionState, controls: Controls) -> int:
    """+1 or -1 when the facility is at (or beyond) an end stop and would move further out, else 0."""
    z_max = config.model.limits.z_max
    if not config.model.axial_drive or z_max is None or abs(state.z) < z_max:
        return 0
    side = 1 if state.z > 0.0 else -1
    outward_rate = side * state.z_dot
    if outward_rate > 0.0:
        return side
    if outward_rate == 0.0 and side * accelerations(config, controls, state)[3] > 0.0:
        return side
    return 0


EventFunction = Callable[[float, FloatArray], float]


def _event(function: EventFunction, direction: int) -> EventFunction:
    function.terminal = True  # type: ignore[attr-defined]
    function.direction = direction  # type: ignore[attr-defined]
    return function


def _end_stop_events(config: Configuration) -> list[tuple[int, EventFunction]]:
    z_max = config.model.limits.z_max
    if not config.model.axial_drive or z_max is None:
        return []
    return [
        (1, _event(lambda _t, y: float(y[3]) - z_max, 1)),
        (-1, _event(lambda _t, y: float(y[3]) + z_max, -1)),
    ]


def _trigger_event(
    trigger: RootTrigger, config: Configuration, layout: StateLayout, held: MotionState
) -> EventFunction:
    condition, direction = trigger_condition(trigger, config)
    return _event(lambda t, y: condition(layout.unpack(t, y, held)), direction)


def _settings_arguments(settings: IntegratorSettings) -> dict[str, object]:
    return {"method": settings.method, "rtol": settings.rtol, "atol": settings.atol, "max_step": settings.max_step}


def advance(
    config: Configuration,
    state: MotionState,
    controls: Controls,
    dt: float,
    *,
    settings: IntegratorSettings | None = None,
    triggers: Sequence[Trigger] = (),
    sample_times: Sequence[float] = (),
) -> StepResult:
    """Integrate one control step of length ``dt`` with ``controls`` held constant.

    Stops early, exactly at the instant, at an axial end stop (status END_STOP) or at the first
    trigger (status TRIGGERED; a :class:`TimeTrigger` whose time has come fires without integrating).
    ``sample_times`` inside the step are returned as ``samples``.
    """
    settings = settings or IntegratorSettings()
    require_positive("dt", dt, StateValueError)
    check_controls(config, state, controls)
    layout = StateLayout.of(config)
    layout.check(state)
    start = state.time
    counters = _Counters()

    def result(
        final: MotionState,
        status: StepStatus,
        samples: list[MotionState],
        end_stop: int = 0,
        trigger: Trigger | None = None,
    ) -> StepResult:
        return StepResult(
            final, status, counters.nfev, counters.njev, counters.nlu, counters.steps, end_stop, trigger, tuple(samples)
        )

    timed = sorted((t for t in triggers if isinstance(t, TimeTrigger)), key=lambda t: t.time)
    if timed and timed[0].time <= start:
        return result(state, StepStatus.TRIGGERED, [], trigger=timed[0])
    side = _end_stop_now(config, state, controls)
    if side:
        return result(state, StepStatus.END_STOP, [], end_stop=side)

    end = start + dt
    due = [t for t in timed if t.time <= end]
    if due:
        end = due[0].time
    rooted = [t for t in triggers if not isinstance(t, TimeTrigger)]
    boundaries = sorted({arming_time(t) for t in rooted if start < arming_time(t) < end} | {end})
    equations = EquationsOfMotion(config, controls, state.z)
    stop_events = _end_stop_events(config)
    wanted = sorted(require_finite("sample_times", t, StateValueError) for t in sample_times)
    samples: list[MotionState] = []
    vector = layout.pack(state)
    segment_start = start
    for segment_end in boundaries:
        armed = [t for t in rooted if arming_time(t) <= segment_start]
        events = [function for _, function in stop_events]
        events += [_trigger_event(t, config, layout, state) for t in armed]
        in_segment = [t for t in wanted if segment_start < t <= segment_end]
        solution = solve_ivp(
            equations,
            (segment_start, segment_end),
            vector,
            events=events or None,
            dense_output=bool(in_segment),
            **_settings_arguments(settings),
        )
        counters.nfev += int(solution.nfev)
        counters.njev += int(solution.njev)
        counters.nlu += int(solution.nlu)
        counters.steps += len(solution.t) - 1
        if solution.status == -1:
            raise IntegrationFailedError(str(solution.message), float(solution.t[-1]))
        reached = float(solution.t[-1])
        samples.extend(layout.unpack(t, solution.sol(t), state) for t in in_segment if t <= reached)
        if solution.status == 1:
            hit = min((float(times[0]), index) for index, times in enumerate(solution.t_events) if len(times))
            event_time, index = hit
            final = layout.unpack(event_time, solution.y_events[index][0], state)
            if index < len(stop_events):
                stop_side = stop_events[index][0]
                z_max = config.model.limits.z_max
                assert z_max is not None  # stop events exist only with end stops
                # The root is exact to rounding; report the contact at exactly the stop.
                snapped = replace(final, z=stop_side * z_max)
                return result(snapped, StepStatus.END_STOP, samples, end_stop=stop_side)
            return result(final, StepStatus.TRIGGERED, samples, trigger=armed[index - len(stop_events)])
        vector = solution.y[:, -1]
        segment_start = segment_end
    final = layout.unpack(end, vector, state)
    if due:
        return result(final, StepStatus.TRIGGERED, samples, trigger=due[0])
    return result(final, StepStatus.COMPLETED, samples)
