"""One scenario being run, a control step at a time: the loop the dynamics node and the headless runner share.

The run owns the configuration (which payload events replace), the motion state and the step counter.
Step ``k`` (1-based) integrates from ``(k - 1) * control_step`` to ``k * control_step`` (the last step ends
at the scenario's duration) with the command for step ``k`` held; payload events whose trigger falls
inside the step are applied at their exact instants and the integration goes on from there.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

from tether_ros.core.constants import NANOSECONDS_PER_SECOND
from tether_ros.core.errors import CoreError, EventRefusedError, IntegrationFailedError
from tether_ros.core.physics.model import Configuration
from tether_ros.core.physics.released import ReleasedBody
from tether_ros.core.records.controls import Controls
from tether_ros.core.records.outputs import TetherOutputs
from tether_ros.core.records.reports import EventReport
from tether_ros.core.records.start import StartingMotion
from tether_ros.core.run.breaking import BreakingPlant, StrengthPeak, break_id, peak_watched
from tether_ros.core.run.control import ControllerConfig
from tether_ros.core.run.feedback import ControlInputs
from tether_ros.core.run.integrator import Stepper, StepStatus
from tether_ros.core.run.plant import Plant
from tether_ros.core.run.schedule import EventGroup, joined
from tether_ros.core.run.settings import IntegratorSettings, RunSettings
from tether_ros.core.run.triggers import ConditionTrigger, TimeTrigger, first_triggers

STEP_COUNT_ROUNDING = 1e-9
"""Control steps a duration may exceed a whole number of by rounding and still count as that number
(``4.2 / 0.7`` is 6.000000000000001 steps: 6, not 7)."""


@dataclass(frozen=True)
class RunSetup:
    """Everything a run needs from its scenario, as core objects (the edge keeps the scenario itself)."""

    configuration: Configuration
    start: StartingMotion
    """The motion the run starts from, as the scenario gives it; every model builds its state on it."""
    plant: Plant[Any]
    """The tether model (``tether.model``) bound to the initial configuration."""
    plant_state: Any
    """The plant's initial state (built on ``start``)."""
    integrator: IntegratorSettings
    controller: ControllerConfig
    settings: RunSettings
    events: tuple[EventGroup, ...]
    """The scenario's event groups, in the order their first events appear."""

    @property
    def step_count(self) -> int:
        """Control steps in the run (the last one may be shorter when duration is not a multiple)."""
        return math.ceil(self.settings.duration / self.settings.control_step - STEP_COUNT_ROUNDING)


class RunStatus(StrEnum):
    RUNNING = "running"
    COMPLETED = "completed"
    """Every control step of the scenario was integrated."""
    END_STOP = "end_stop"
    """The facility reached an axial end stop; the simulator never integrates past one."""
    EVENT_REFUSED = "event_refused"
    """An event could not be applied when its trigger came: the run would no longer be the one asked for."""
    INTEGRATION_FAILED = "integration_failed"
    """The solver gave up, or took more than ``integrator.max_steps`` steps in one control step: the run
    ends at the last state it accepted."""
    TETHER_BROKEN = "tether_broken"
    """The line broke at its strength where no tether is left (its second root): the facility flies on alone,
    which the model does not integrate, so the run ends at that instant, the break not applied."""


EARLY_END_CHECKS = {
    RunStatus.END_STOP: "end_stop",
    RunStatus.EVENT_REFUSED: "event_refused",
    RunStatus.INTEGRATION_FAILED: "integration",
    RunStatus.TETHER_BROKEN: "tether_broken",
}
"""The /diagnostics check that reports, as an ERROR with :func:`stop_description`, a run ended early this way
(the dynamics node publishes it; ``tether bag summary`` reads it back from a DDS bag)."""


class RunFinishedError(CoreError, RuntimeError):
    """A step was asked of a run that has already ended."""


@dataclass(frozen=True)
class EventRefusal:
    """A scheduled or requested event that could not be applied when its trigger came."""

    id: str
    time: float
    reason: str


@dataclass(frozen=True)
class Sample:
    """A state inside a control step (a burst's), with the plant that was integrating it."""

    plant: Plant[Any]
    state: Any


@dataclass(frozen=True)
class StepReport:
    step: int
    """The control step that ended here."""
    time_ns: int
    """Simulation time at the end of the step."""
    outputs: TetherOutputs
    status: RunStatus
    nfev: int
    """Right-hand-side evaluations spent on the step."""
    events: tuple[EventReport, ...] = ()
    """Events applied during the step, in order."""
    released: tuple[ReleasedBody, ...] = ()
    """Bodies that left the tether during the step."""
    refusals: tuple[EventRefusal, ...] = ()
    samples: tuple[Sample, ...] = ()
    """States inside the step at the instants of the settings' ``shape_burst``, in time order."""


@dataclass
class Run:
    setup: RunSetup
    schedule_scenario_events: bool = True
    """False when the events arrive as requests instead (the dynamics node gets them from capture_event_node)."""
    cruise: bool = True
    """Carry one solver across boundaries where nothing changes (:class:`~tether_ros.core.run.integrator.Stepper`);
    False starts :func:`~tether_ros.core.run.integrator.advance` afresh at every step."""
    plant: Plant[Any] = field(init=False)
    """The tether model with the present configuration (events replace it)."""
    state: Any = field(init=False)
    """The plant's state (a :class:`~tether_ros.core.rigid.state.MotionState` for the rigid model)."""
    step: int = 0
    status: RunStatus = RunStatus.RUNNING
    nfev: int = 0
    njev: int = 0
    """Jacobian evaluations (implicit methods), as ``nfev`` summed over the run."""
    solver_steps: int = 0
    """The integrator's accepted steps over the run (the benchmarks' cost per step)."""
    event_count: int = 0
    """Payload events applied since t = 0."""
    controls: Controls = field(default_factory=Controls)
    pending: list[EventGroup] = field(init=False)
    """Event groups whose trigger has not come yet."""
    released: list[ReleasedBody] = field(default_factory=list)
    """Every body that has left the tether, in order."""
    end_stop_side: int = 0
    """+1 (z = +z_max, the end-1 side) or -1 (the end-2 side) once the run ended at an end stop, else 0."""
    refusal: EventRefusal | None = None
    """The event whose refusal ended the run (status EVENT_REFUSED), or the break at strength the model could
    not apply, leaving no tether (status TETHER_BROKEN: its id, instant and why)."""
    failure: IntegrationFailedError | None = None
    """What ended the run's integration (status INTEGRATION_FAILED): when, why, and the state there."""
    burst_after: list[float] = field(default_factory=list)
    """s, when the event groups whose shape burst is not over yet were applied."""
    breaks: int = 0
    """Breaks of the line at its strength so far (``core/run/breaking.py``)."""
    strength_peak: StrengthPeak = field(default_factory=StrengthPeak)
    """The largest stress over strength the plants' strength watches have seen (never seen: no watch)."""
    _watched: tuple[ConditionTrigger, ConditionTrigger] | None = field(default=None, init=False, repr=False)
    """The present plant's watch and its :func:`~tether_ros.core.run.breaking.peak_watched` trigger."""
    _stepper: Stepper[Any] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self.plant, self.state = self.setup.plant, self.setup.plant_state
        end_s = self.step_end_ns(self.step_count) / NANOSECONDS_PER_SECOND
        self._stepper = Stepper(self.setup.integrator, self.setup.settings.control_step, end_s, self.cruise)
        self.pending = []
        if self.schedule_scenario_events:
            self.schedule(self.setup.events)

    def _strength_watch(self) -> ConditionTrigger | None:
        """The plant's watch for a break at its strength, if it has one, keeping its values' peak in
        :attr:`strength_peak` (the same object while the plant is: a carried leg goes on with it)."""
        # getattr, not isinstance with the runtime-checkable BreakingPlant: that costs 10 to 35 us a control step
        strength_watch = getattr(self.plant, "strength_watch", None)
        watch: ConditionTrigger | None = None if strength_watch is None else strength_watch()
        if watch is None:
            return None
        if self._watched is None or self._watched[0] is not watch:
            self._watched = (watch, peak_watched(watch, self.strength_peak))
        return self._watched[1]

    def schedule(self, groups: Sequence[EventGroup]) -> None:
        """Schedule event groups; one with the id of a pending group joins it (keeping its trigger).

        Linear in the groups: each pending group is looked up by its id and rebuilt once, after all have
        joined (a scenario may carry thousands of events).
        """
        position = {group.id: index for index, group in enumerate(self.pending)}
        members: dict[int, list[EventGroup]] = {}
        for group in groups:
            index = position.get(group.id)
            if index is None:
                position[group.id] = len(self.pending)
                self.pending.append(group)
            else:
                members.setdefault(index, []).append(group)
        for index, joining in members.items():
            self.pending[index] = joined(self.pending[index], joining)

    @property
    def step_count(self) -> int:
        return self.setup.step_count

    @property
    def control_step_ns(self) -> int:
        return round(self.setup.settings.control_step * NANOSECONDS_PER_SECOND)

    def step_end_ns(self, step: int) -> int:
        """ns, the end of control step ``step`` (exact multiples of the control step, capped at the duration)."""
        return min(step * self.control_step_ns, round(self.setup.settings.duration * NANOSECONDS_PER_SECOND))

    @property
    def time_ns(self) -> int:
        return self.step_end_ns(self.step)

    def outputs(self) -> TetherOutputs:
        return self.plant.outputs(self.state, self.controls)

    def control_inputs(self) -> ControlInputs:
        return self.plant.control_inputs(self.state)

    def advance(self, controls: Controls) -> StepReport:
        """Integrate the next control step with ``controls`` held."""
        if self.status is not RunStatus.RUNNING:
            raise RunFinishedError(f"the run has ended ({self.status.value}) at step {self.step}")
        target_s = self.step_end_ns(self.step + 1) / NANOSECONDS_PER_SECOND
        spent = 0
        applied: list[EventReport] = []
        released: list[ReleasedBody] = []
        refusals: list[EventRefusal] = []
        samples: list[Sample] = []
        resume = False
        while True:
            watch = self._strength_watch()
            scheduled = [group.trigger for group in self.pending] + ([] if watch is None else [watch])
            triggers = first_triggers(scheduled)  # cheap in their number
            inside = self._burst_times(self.state.time, target_s)
            try:
                result = self._stepper.step(
                    self.plant, self.state, controls, target_s, triggers, resume=resume, sample_times=inside
                )
            except IntegrationFailedError as error:
                self.failure = error
                self.status = RunStatus.INTEGRATION_FAILED
                if error.state is not None:  # the last state the solver accepted: the run ends there
                    self.state = error.state
                break
            resume = True
            spent += result.nfev
            self.njev += result.njev
            self.solver_steps += result.steps
            samples.extend(Sample(self.plant, state) for state in result.samples)
            self.state = result.state
            if result.status is StepStatus.COMPLETED:
                break
            if result.status is StepStatus.END_STOP:
                self.status = RunStatus.END_STOP
                self.end_stop_side = result.end_stop
                break
            broke = watch is not None and result.trigger is watch  # the line broke at its strength
            if broke:
                assert watch is not None
                assert isinstance(self.plant, BreakingPlant)
                group = EventGroup(break_id(self.breaks), watch, tuple(self.plant.strength_breaks(self.state)))
                self.breaks += 1
                self.strength_peak.broke(self.state.time)
            else:
                group = next(group for group in self.pending if group.trigger is result.trigger)
                self.pending.remove(group)
            try:
                outcome = self.plant.apply(self.state, group.events, group.id)
            except EventRefusedError as error:
                if broke:  # not the scenario's event, nor a refusal of it: the model's own limit
                    self.refusal = EventRefusal(group.id, self.state.time, error.reason)
                    self.status = RunStatus.TETHER_BROKEN
                    break
                self.refusal = EventRefusal(group.id, self.state.time, str(error))
                refusals.append(self.refusal)
                self.status = RunStatus.EVENT_REFUSED
                break
            self.plant, self.state = outcome.plant, outcome.state
            self.burst_after.append(self.state.time)
            self.event_count += 1
            applied.append(outcome.report)
            released.extend(outcome.released)
        self.released.extend(released)
        self.controls = controls
        self.step += 1
        self.nfev += spent
        if self.status is RunStatus.RUNNING and self.step >= self.step_count:
            self.status = RunStatus.COMPLETED
        return StepReport(
            step=self.step,
            time_ns=self.time_ns,
            outputs=self.outputs(),
            status=self.status,
            nfev=spent,
            events=tuple(applied),
            released=tuple(released),
            refusals=tuple(refusals),
            samples=tuple(samples),
        )

    def _burst_times(self, start: float, end: float) -> list[float]:
        """The settings' burst instants inside ``(start, end)``: after the events applied, before those pending
        at a known time."""
        burst = self.setup.settings.shape_burst
        if burst is None:
            return []
        self.burst_after = [time for time in self.burst_after if time + burst.span_s > start]
        known = [group.trigger.time for group in self.pending if isinstance(group.trigger, TimeTrigger)]
        return burst.times(self.burst_after, known, start, end)


def stop_description(run: Run, mode: str = "") -> str:
    """What a user reads when ``run`` ended early ('' if it did not): what happened, when, what to change.

    ``mode`` is the controller's for the last step (a command's ``mode``; '' when it is not known).
    """
    if run.status is RunStatus.END_STOP:
        return _end_stop_description(run, mode)
    if run.status is RunStatus.INTEGRATION_FAILED and run.failure is not None:
        return (
            f"the integration stopped at t = {run.failure.time:,.6f} s (during step {run.step}): "
            f"{run.failure.reason}; the run ends at the last state the solver accepted"
        )
    if run.status is RunStatus.EVENT_REFUSED and run.refusal is not None:
        refusal = run.refusal
        return (
            f"event {refusal.id!r} was refused at t = {refusal.time:,.6f} s (during step {run.step}): "
            f"{refusal.reason}; the run stops there, since going on would no longer run the scenario asked for"
        )
    if run.status is RunStatus.TETHER_BROKEN and run.refusal is not None:
        broken = run.refusal
        return (
            f"the line broke at its strength at t = {broken.time:,.6f} s (during step {run.step}), "
            f"{broken.id!r}: {broken.reason}; with no tether left the facility flies on alone, which the model does "
            f"not integrate: the run ends at that instant, this break not applied (what it would cut off is not "
            f"among the released bodies)"
        )
    return ""


def _end_stop_description(run: Run, mode: str) -> str:
    """When, at which side, what happened, and what to change."""
    stop = next(stop for stop in run.plant.end_stops if stop.side == run.end_stop_side)
    return (
        f"the facility reached the axial end stop at t = {run.state.time:,.3f} s (during step {run.step}) "
        + run.plant.describe_end_stop(run.state, stop, run.controls, mode)
    )
