"""One scenario being run, a control step at a time: the loop the dynamics node and the headless runner share.

The run owns the configuration (which payload events replace), the motion state and the step counter.
Step ``k`` (1-based) integrates from ``(k - 1) * control_step`` to ``k * control_step`` (the last step ends
at the scenario's duration) with the command for step ``k`` held; payload events whose trigger falls
inside the step are applied at their exact instants and the integration goes on from there.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from enum import StrEnum

from tether_ros.core.build import RunSetup
from tether_ros.core.control import ControlInputs
from tether_ros.core.cruise import Cruise
from tether_ros.core.dynamics import motor_rate
from tether_ros.core.errors import EventRefusedError
from tether_ros.core.events import EventReport
from tether_ros.core.integrator import StepStatus, advance
from tether_ros.core.model import Configuration
from tether_ros.core.outputs import TetherOutputs, derived_outputs
from tether_ros.core.released import ReleasedBody
from tether_ros.core.scenario import Event
from tether_ros.core.schedule import EventGroup, apply_group, group_events
from tether_ros.core.state import Controls, MotionState
from tether_ros.core.triggers import TimeTrigger

TIME_RESOLUTION_S = 1e-9
"""s; a step whose remaining length is below this is complete (simulation time is kept in ns)."""


class RunStatus(StrEnum):
    RUNNING = "running"
    COMPLETED = "completed"
    """Every control step of the scenario was integrated."""
    END_STOP = "end_stop"
    """The facility reached an axial end stop; the simulator never integrates past one."""
    EVENT_REFUSED = "event_refused"
    """An event could not be applied when its trigger came: the run would no longer be the one asked for."""


class RunFinishedError(RuntimeError):
    """A step was asked of a run that has already ended."""


@dataclass(frozen=True)
class EventRefusal:
    """A scheduled or requested event that could not be applied when its trigger came."""

    id: str
    time: float
    reason: str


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


@dataclass
class Run:
    setup: RunSetup
    schedule_scenario_events: bool = True
    """False when the events arrive as requests instead (the dynamics node gets them from capture_event_node)."""
    cruise: bool = True
    """Carry one solver across boundaries where nothing changes (:mod:`tether_ros.core.cruise`); False starts
    :func:`advance` afresh at every step."""
    configuration: Configuration = field(init=False)
    state: MotionState = field(init=False)
    step: int = 0
    status: RunStatus = RunStatus.RUNNING
    nfev: int = 0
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
    """The event whose refusal ended the run (status EVENT_REFUSED)."""
    _cruise: Cruise | None = field(default=None, init=False, repr=False)

    def __post_init__(self) -> None:
        self.configuration = self.setup.configuration
        self.state = self.setup.initial_state
        self.pending = []
        if self.schedule_scenario_events:
            self.request(self.setup.scenario.events)

    def request(self, events: Sequence[Event]) -> None:
        """Schedule events; one that names the group of a pending group joins it.

        Linear in the events: each group is looked up by its id and rebuilt once, after all have joined
        (a scenario may carry thousands of events).
        """
        position = {group.id: index for index, group in enumerate(self.pending)}
        members: dict[int, list[Event]] = {}
        for event in events:
            key = event.group or event.id
            index = position.get(key)
            if index is None:
                position[key] = len(self.pending)
                self.pending.append(group_events([event])[0])
            else:
                members.setdefault(index, list(self.pending[index].events)).append(event)
        for index, group_members in members.items():
            (self.pending[index],) = group_events(group_members)

    @property
    def step_count(self) -> int:
        return self.setup.step_count

    @property
    def control_step_ns(self) -> int:
        return round(self.setup.scenario.control_step * 1e9)

    def step_end_ns(self, step: int) -> int:
        """ns, the end of control step ``step`` (exact multiples of the control step, capped at the duration)."""
        return min(step * self.control_step_ns, round(self.setup.scenario.duration * 1e9))

    @property
    def time_ns(self) -> int:
        return self.step_end_ns(self.step)

    def outputs(self) -> TetherOutputs:
        return derived_outputs(self.configuration, self.state, self.controls)

    def control_inputs(self) -> ControlInputs:
        return control_inputs(self.configuration, self.state)

    def advance(self, controls: Controls) -> StepReport:
        """Integrate the next control step with ``controls`` held."""
        if self.status is not RunStatus.RUNNING:
            raise RunFinishedError(f"the run has ended ({self.status.value}) at step {self.step}")
        target_s = self.step_end_ns(self.step + 1) / 1e9
        spent = 0
        applied: list[EventReport] = []
        released: list[ReleasedBody] = []
        refusals: list[EventRefusal] = []
        spent, cruised = self._cruise_to(target_s, controls)
        if cruised is not None:
            self.state = cruised
        while cruised is None:
            triggers = [group.trigger for group in self.pending]
            remaining = target_s - self.state.time
            if remaining < TIME_RESOLUTION_S and not self._due_now():
                break
            result = advance(
                self.configuration,
                self.state,
                controls,
                max(remaining, TIME_RESOLUTION_S),
                settings=self.setup.integrator,
                triggers=triggers,
            )
            spent += result.nfev
            self.state = result.state
            if result.status is StepStatus.END_STOP:
                self.status = RunStatus.END_STOP
                self.end_stop_side = result.end_stop
                break
            if result.status is StepStatus.TRIGGERED:
                group = next(group for group in self.pending if group.trigger is result.trigger)
                self.pending.remove(group)
                try:
                    outcome = apply_group(self.configuration, self.state, group)
                except EventRefusedError as error:
                    self.refusal = EventRefusal(group.id, self.state.time, str(error))
                    refusals.append(self.refusal)
                    self.status = RunStatus.EVENT_REFUSED
                    break
                self.configuration, self.state = outcome.configuration, outcome.state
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
            self.step, self.time_ns, self.outputs(), self.status, spent, tuple(applied), tuple(released),
            tuple(refusals),
        )  # fmt: skip

    def _cruise_to(self, target_s: float, controls: Controls) -> tuple[int, MotionState | None]:
        """RHS evaluations spent and the state at ``target_s`` from the cruise (None: use :func:`advance`).

        The cruise (module :mod:`tether_ros.core.cruise`) goes on while the controls, the configuration and
        the pending root triggers are those it was started with and no time trigger falls before
        ``target_s``; otherwise a new one starts here, or :func:`advance` takes the step.
        """
        timed = [group.trigger for group in self.pending if isinstance(group.trigger, TimeTrigger)]
        if not self.cruise or any(trigger.time <= target_s for trigger in timed):
            self._cruise = None
            return 0, None
        roots = tuple(group.trigger for group in self.pending if not isinstance(group.trigger, TimeTrigger))
        cruise = self._cruise
        if (
            cruise is None
            or cruise.controls != controls
            or cruise.configuration is not self.configuration
            or cruise.triggers != roots
        ):
            end_s = self.step_end_ns(self.step_count) / 1e9
            control_step = self.setup.scenario.control_step
            # A new command changes the forces a little: the last step size is a better start than the
            # solver's own guess, which costs two evaluations and usually starts far too small.
            last_step = None if cruise is None else cruise.step_size
            first_step = None if last_step is None else min(last_step, end_s - self.state.time)
            cruise = Cruise(
                self.configuration, self.state, controls, self.setup.integrator, end_s, control_step, roots, first_step
            )  # fmt: skip
        before = cruise.nfev
        state = cruise.reach(target_s)
        self._cruise = None if state is None else cruise
        return cruise.nfev - before, state

    def _due_now(self) -> bool:
        """A time-triggered group is due at the present instant (the end of the step counts)."""
        return any(
            isinstance(group.trigger, TimeTrigger) and group.trigger.time <= self.state.time for group in self.pending
        )


def stop_description(run: Run) -> str:
    """What a user reads when ``run`` ended early ('' if it did not): what happened, when, what to change."""
    if run.status is RunStatus.END_STOP:
        return _end_stop_description(run)
    if run.status is RunStatus.EVENT_REFUSED and run.refusal is not None:
        refusal = run.refusal
        return (
            f"event {refusal.id!r} was refused at t = {refusal.time:,.6f} s (during step {run.step}): "
            f"{refusal.reason}; the run stops there, since going on would no longer run the scenario asked for"
        )
    return ""


def _end_stop_description(run: Run) -> str:
    """When, at which side, and what to change."""
    z_max = run.configuration.model.limits.z_max
    side = "end-1" if run.end_stop_side > 0 else "end-2"
    return (
        f"the facility reached the axial end stop at t = {run.state.time:,.3f} s (during step {run.step}) on the "
        f"{side} side, z = {run.state.z:+,.3f} m against z_max = {z_max:,.3f} m; the simulator does not integrate "
        f"past an end stop. To stay clear of it, add axial_reset to controller.modes (it holds the facility at the "
        f"centre of mass), lower controller.axial_force, or raise actuators.z_max (it must stay below "
        f"tether.half_length = {run.configuration.half_length:,.1f} m)"
    )


def control_inputs(configuration: Configuration, state: MotionState) -> ControlInputs:
    """What the controller measures, from the configuration it knows and the state it is sent."""
    mass = configuration.mass
    facility_mass = configuration.total_mass - mass.carried_mass
    return ControlInputs(
        spin_rate=state.spin_rate,
        motor_rate=motor_rate(configuration, state),
        spin_inertia=mass.second_moment_about_facility(state.z) + mass.spin_inertia,
        z=state.z,
        z_dot=state.z_dot,
        facility_mass=facility_mass,
        carried_mass=mass.carried_mass,
        carried_first_moment=mass.first_moment,
        tip_radius=configuration.half_length - state.z,
    )
