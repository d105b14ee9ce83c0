"""Small lumped tethers for the tests, built from core objects (no scenario; their configurations and starts:
tests.core.cases), and a stepping helper."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

from tether_ros.core.lumped.layout import LumpedState
from tether_ros.core.lumped.plant import LumpedPlant
from tether_ros.core.lumped.settings import LumpedSettings
from tether_ros.core.physics.model import Configuration
from tether_ros.core.records.controls import Controls
from tether_ros.core.rigid.start import starting_motion
from tether_ros.core.rigid.state import MotionState
from tether_ros.core.run.integrator import Stepper, StepStatus
from tether_ros.core.run.settings import IntegratorSettings

from tests.core.cases import EXPLICIT, SOFT_MODULUS_PA

IMPLICIT = IntegratorSettings(method="Radau", rtol=1e-9, atol=1e-7)


def lumped_start(lumped: LumpedPlant, rigid: MotionState) -> LumpedState:
    """The lumped tether on the rigid state ``rigid`` (as a run builds it: the rigid model's starting motion)."""
    return lumped.initial_state(starting_motion(lumped.configuration, rigid))


def plant(
    config: Configuration,
    segments: int = 3,
    modulus: float = SOFT_MODULUS_PA,
    *,
    damping_ratio: float = 0.0,
    root_stiffness: float | None = None,
    root_damping: float | None = None,
) -> LumpedPlant:
    settings = LumpedSettings(segments, modulus, damping_ratio, root_stiffness, root_damping)
    return LumpedPlant.of(config, settings)


@dataclass(frozen=True)
class Track:
    """States at the end of every control step (the initial one first)."""

    states: tuple[LumpedState, ...]
    nfev: int
    steps: int


def run(lumped: LumpedPlant, start: LumpedState, controls: Controls | Callable[[LumpedState], Controls],
        duration: float, control_step: float, settings: IntegratorSettings = EXPLICIT,
        sample_times: Sequence[float] = ()) -> Track:  # fmt: skip
    """Control steps of ``control_step`` with ``controls`` (fixed or a law), through the run's stepper."""
    law = controls if callable(controls) else (lambda _state: controls)
    end = start.time + duration
    stepper: Stepper[LumpedState] = Stepper(settings, control_step, end)
    states = [start]
    state = start
    nfev = steps = 0
    while state.time < end - 1e-9:
        target = min(state.time + control_step, end)
        result = stepper.step(lumped, state, law(state), target, sample_times=sample_times)
        assert result.status is StepStatus.COMPLETED
        nfev += result.nfev
        steps += result.steps
        states.extend(result.samples)
        state = result.state
        states.append(state)
    return Track(tuple(states), nfev, steps)


def with_time(state: LumpedState, time: float) -> LumpedState:
    return replace(state, time=time)
