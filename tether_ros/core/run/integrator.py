"""The one integration driver: solver legs over a plant, control step by control step.

A solver is one of scipy's ``OdeSolver`` classes, SUNDIALS CVODE (:class:`~tether_ros.core.run.cvode.CvodeSolver`,
the same few members) or a plant's own (``plant.SolverPlant``: the lumped model's compiled DOP853): the driver
steps it, samples its dense output and locates stops and triggers on it itself, so every method's events mean the
same and are found to the same tolerance.

A :class:`Leg` is one solver of the settings' method with the controls held, watching the plant's end
stops and the pending root triggers at the end of each natural step with solve_ivp's test for terminal
events. It is driven in one of two ways:

- carried (:meth:`Leg.reach`): across control-step boundaries while the plant, the controls and the
  triggers stay the same, each boundary state taken from the dense output of the natural step that spans
  it, steps capped at the control step (without the cap DOP853 accepted a 22 s step in S9, whose spin
  period is 27 s, and missed an energy error of 1e-7). A run with open-loop controls and no events is then
  integrated exactly as one ``solve_ivp`` call over its duration, sampled at the boundaries. A carried leg
  does not locate: a step that crosses a stop or fires a trigger hands the control step back;
- located (:meth:`Leg.locate`): from a state to a bound, the first stop or trigger found on the dense
  output to rounding (brentq, as solve_ivp does), so that :func:`advance` reproduces ``solve_ivp`` with
  terminal events bit for bit.

:class:`Stepper` holds the carried leg of a run and restarts it on new controls, a new plant (an event)
or new triggers; :func:`advance` integrates one control step with fresh legs.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from enum import StrEnum
from functools import partial
from typing import Any, Generic, Protocol

import numpy as np
from scipy.integrate import BDF, DOP853, LSODA, RK23, RK45, OdeSolver, Radau
from scipy.optimize import brentq

from tether_ros.core.checks import require_finite, require_positive
from tether_ros.core.enumerations import IntegratorMethod
from tether_ros.core.errors import (
    CoreError,
    IntegrationBudgetError,
    IntegrationFailedError,
    IntegratorSettingsError,
    StateValueError,
)
from tether_ros.core.records.arrays import FloatArray
from tether_ros.core.records.controls import Controls
from tether_ros.core.run.cvode import CvodeSolver
from tether_ros.core.run.plant import (
    IN_PLACE,
    BandedPlant,
    EndStop,
    InPlace,
    JacobianPlant,
    Plant,
    SolverPlant,
    StateLayout,
    StateT,
)
from tether_ros.core.run.settings import IntegratorSettings
from tether_ros.core.run.triggers import (
    RootTrigger,
    TimeTrigger,
    Trigger,
    arming_time,
    trigger_condition,
    vector_condition,
)


class Solver(Protocol):
    """What the driver uses of a solver: scipy's ``OdeSolver`` members (:mod:`tether_ros.core.run.cvode` has them)."""

    t: float
    y: FloatArray
    status: str
    nfev: int
    njev: int
    nlu: int

    @property
    def step_size(self) -> float | None: ...

    def step(self) -> str | None: ...

    def dense_output(self) -> Callable[[float], FloatArray]: ...


SOLVERS: dict[IntegratorMethod, type[OdeSolver] | Callable[..., CvodeSolver]] = {
    "DOP853": DOP853,
    "RK45": RK45,
    "RK23": RK23,
    "Radau": Radau,
    "BDF": BDF,
    "LSODA": LSODA,
    "CVODE_BDF": partial(CvodeSolver, method="BDF"),
    "CVODE_ADAMS": partial(CvodeSolver, method="Adams"),
}
"""The integrator methods: the solver for each name of :data:`INTEGRATOR_METHODS` (scipy's class, or CVODE's)."""
JACOBIAN_METHODS: frozenset[IntegratorMethod] = frozenset({"Radau", "BDF", "CVODE_BDF", "CVODE_ADAMS"})
"""The methods that take a plant's Jacobian (:class:`~tether_ros.core.run.plant.JacobianPlant`), dense or sparse."""
CVODE_METHODS: frozenset[IntegratorMethod] = frozenset({"CVODE_BDF", "CVODE_ADAMS"})
"""The methods whose solver is CVODE's, which can also be carried to a time in one call (:meth:`Leg.reach`)."""
STIFF_METHODS: frozenset[IntegratorMethod] = frozenset({"Radau", "BDF", "LSODA", "CVODE_BDF"})
"""The methods that cope with stiff equations (LSODA switches to BDF when it finds them stiff; CVODE's Adams
methods do not: their stability regions are small whatever solves the corrector)."""

EVENT_TOLERANCE = 4.0 * float(np.finfo(float).eps)
"""brentq's xtol and rtol on an event root: solve_ivp's, so located events agree with it to the bit."""

NAMED_COMPONENTS = 5
"""Components a failure names (a lumped tether has hundreds)."""

TIME_RESOLUTION_S = 1e-9
"""s; a step whose remaining length is below this is complete (simulation time is kept in ns)."""


class StepStatus(StrEnum):
    """Why a step ended."""

    COMPLETED = "completed"
    """The full step length was integrated."""
    END_STOP = "end_stop"
    """The plant reached an end stop moving outwards."""
    TRIGGERED = "triggered"
    """A trigger's condition was met; ``StepResult.trigger`` says which."""


@dataclass(frozen=True)
class StepResult(Generic[StateT]):
    """Outcome of :func:`advance` or :meth:`Stepper.step`."""

    state: StateT
    status: StepStatus
    nfev: int
    """Right-hand-side evaluations."""
    njev: int
    """Jacobian evaluations (implicit methods)."""
    nlu: int
    """LU decompositions (implicit methods)."""
    steps: int
    """Accepted integrator steps (a CVODE leg carried to a boundary in one call, :meth:`Leg.reach`, counts its
    tries there: :attr:`~tether_ros.core.run.cvode.CvodeSolver.tries`)."""
    end_stop: int = 0
    """+1 (the upper bound) or -1 (the lower bound) for an END_STOP, else 0."""
    trigger: Trigger | None = None
    """The trigger that ended the step."""
    samples: tuple[StateT, ...] = field(default=(), repr=False)
    """States at the requested sample times inside the step, from the dense output."""


@dataclass
class _Counters:
    nfev: int = 0
    njev: int = 0
    nlu: int = 0
    steps: int = 0

    def add(self, other: _Counters) -> None:
        self.nfev += other.nfev
        self.njev += other.njev
        self.nlu += other.nlu
        self.steps += other.steps

    def result(
        self,
        state: StateT,
        status: StepStatus,
        *,
        end_stop: int = 0,
        trigger: Trigger | None = None,
        samples: Sequence[StateT] = (),
    ) -> StepResult[StateT]:
        """The outcome ``state`` and ``status`` with the work counted so far."""
        return StepResult(
            state=state,
            status=status,
            nfev=self.nfev,
            njev=self.njev,
            nlu=self.nlu,
            steps=self.steps,
            end_stop=end_stop,
            trigger=trigger,
            samples=tuple(samples),
        )


EVALUATIONS_PER_STEP = 50
"""Right-hand-side evaluations a control step may spend per step of its budget (``max_steps``).

Bounds the work inside the solver's steps, which ``max_steps`` (accepted steps) cannot see: a solver that
rejects step after step never accepts one (DOP853 with a NaN step size loops inside one ``step()``). DOP853
spends 12 evaluations on a try, Radau up to 19; the shipped scenarios spend at most 27 per accepted step
in a control step (S7's capture, whose legs each start with two evaluations), most under 15."""
EVALUATIONS_MARGIN = 200
"""Right-hand-side evaluations a control step may spend beyond ``EVALUATIONS_PER_STEP * max_steps``: the
starts of its legs (two evaluations each, a differenced Jacobian's one per component) in a short budget."""


class _StoppedError(Exception):
    """Raised from inside a solver's call to the right-hand side to end the call (the solver is spent)."""


class _EvaluationsSpentError(_StoppedError):
    """The control step has spent its right-hand-side evaluations."""


class _NoDerivativeError(_StoppedError):
    """The right-hand side at the state the solver starts from is not finite."""


_UNWOUND = (_StoppedError, ArithmeticError, ValueError)
"""What ends a solver call: ArithmeticError is an overflow of the plant's own arithmetic on a state that ran
away (Python's float power raises where numpy's gives inf), ValueError scipy's refusal of a non-finite
Jacobian or step (Radau and BDF factor ``I / h - J``, which a step size of 0 makes infinite)."""


class StepBudget:
    """The solver work one control step may still take, over all its legs: accepted steps
    (``IntegratorSettings.max_steps``) and right-hand-side evaluations (:data:`EVALUATIONS_PER_STEP` each)."""

    def __init__(self, settings: IntegratorSettings, start_s: float) -> None:
        self.limit = settings.max_steps
        self.method = settings.method
        self.start_s = start_s
        self.taken = 0
        self.evaluation_limit = EVALUATIONS_PER_STEP * settings.max_steps + EVALUATIONS_MARGIN
        self.evaluations = 0

    def spend(self) -> bool:
        """Count one accepted step; False once the control step has taken more than the limit."""
        self.taken += 1
        return self.taken <= self.limit

    def evaluate(self, count: int = 1) -> None:
        """Count ``count`` right-hand-side evaluations; raises :class:`_EvaluationsSpentError` past the limit."""
        self.evaluations += count
        if self.evaluations > self.evaluation_limit:
            raise _EvaluationsSpentError

    def exceeded(self, time_s: float, step_s: float | None, state: object) -> IntegrationBudgetError:
        """The error of a control step that ran out of steps at ``time_s`` (``state``: the plant's state there)."""
        size = "" if step_s is None else f", its last step {step_s:.3g} s"
        return IntegrationBudgetError(
            f"{self.method} took {self.limit:,} steps (integrator.max_steps) in the control step from "
            f"t = {self.start_s} s and got only to t = {time_s} s{size}: {self._advice()}, or raise "
            "integrator.max_steps",
            time_s,
            state,
        )

    def exhausted(self, time_s: float, state: object) -> IntegrationBudgetError:
        """The error of a control step that spent its evaluations at ``time_s`` (mostly on rejected steps)."""
        return IntegrationBudgetError(
            f"{self.method} spent {self.evaluation_limit:,} right-hand-side evaluations ({EVALUATIONS_PER_STEP} "
            f"per step of integrator.max_steps) in the control step from t = {self.start_s} s after "
            f"{self.taken:,} accepted steps, and got only to t = {time_s} s: it rejects step after step; "
            f"{self._advice()}, or raise integrator.max_steps",
            time_s,
            state,
        )

    def _advice(self) -> str:
        if self.method in STIFF_METHODS:
            return "the solution changes too fast for this tolerance; loosen rtol or atol"
        return (
            f"the equations are too stiff for {self.method} (a lumped tether's stiff segments or root "
            "clamps); use CVODE_BDF, Radau or BDF (docs/flexible.md section 7), a looser rtol"
        )


EventFunction = Callable[[float, FloatArray], float]


@dataclass(frozen=True)
class _Watch:
    """A terminal event of a leg: an end stop or a root trigger."""

    function: EventFunction
    direction: int
    armed_at: float
    stop: EndStop | None = None
    trigger: RootTrigger | None = None


@dataclass(frozen=True)
class _Hit:
    """The first watch located inside a step."""

    time: float
    vector: FloatArray
    watch: _Watch


def band_of(settings: IntegratorSettings, plant: Plant[Any]) -> tuple[int, int] | None:
    """The bandwidths for CVODE's band solver (None: dense); ``linear_solver: band`` on a plant that declares
    none is refused (:class:`~tether_ros.core.errors.IntegratorSettingsError`), by the scenario's build too."""
    if settings.linear_solver != "band":
        return None
    declared = plant.bandwidths() if isinstance(plant, BandedPlant) else None
    if declared is None:
        reason = "needs a plant whose Jacobian is banded in its layout, and this one declares no bandwidths"
        raise IntegratorSettingsError("integrator.linear_solver", "band", reason)
    return declared


def _sign_change(before: float, after: float, direction: int) -> bool:
    """solve_ivp's test for a terminal event over a step: zero counts, ``direction`` 0 means either way."""
    rising = before <= 0.0 <= after
    falling = before >= 0.0 >= after
    return (rising and direction >= 0) or (falling and direction <= 0)


def _stop_function(index: int, stop: EndStop) -> EventFunction:
    value = stop.side * stop.bound
    return lambda _t, y: float(y[index]) - value


def _trigger_function(
    trigger: RootTrigger, plant: Plant[StateT], layout: StateLayout[StateT], held: StateT
) -> EventFunction:
    on_vector = vector_condition(trigger, plant)
    if on_vector is not None:  # no state built at every solver step (a lumped state's unpacking is 20 % of a run)
        return on_vector
    condition, _ = trigger_condition(trigger, plant)
    return lambda t, y: condition(layout.unpack(t, y, held))


class Leg(Generic[StateT]):
    """One solver from ``state`` to ``t_bound`` with ``controls`` held, watching stops and ``triggers``.

    ``max_step`` (s) bounds the solver's steps on top of ``settings.max_step``.
    """

    def __init__(
        self,
        plant: Plant[StateT],
        state: StateT,
        controls: Controls,
        settings: IntegratorSettings,
        t_bound: float,
        *,
        max_step: float = math.inf,
        first_step: float | None = None,
        triggers: Sequence[RootTrigger] = (),
        budget: StepBudget | None = None,
    ) -> None:
        self.plant = plant
        self.budget = budget if budget is not None else StepBudget(settings, state.time)
        """The steps left to the control step this leg integrates (the Stepper renews it at each one)."""
        self.controls = controls
        self.triggers = tuple(triggers)
        layout = plant.layout
        self._layout = layout
        self._held = state
        vector = layout.pack(state)
        watches = [
            _Watch(_stop_function(layout.index(stop.component), stop), stop.side, -math.inf, stop=stop)
            for stop in plant.end_stops
        ]
        for trigger in self.triggers:
            _, direction = trigger_condition(trigger, plant)
            function = _trigger_function(trigger, plant, layout, state)
            watches.append(_Watch(function, direction, arming_time(trigger), trigger=trigger))
        self._watches = watches
        self._values = [watch.function(state.time, vector) for watch in watches]
        """Each watch's function at the solver's present time."""
        options: dict[str, Any] = {}
        if settings.method in JACOBIAN_METHODS and isinstance(plant, JacobianPlant):
            options["jac"] = plant.jacobian(controls, state)
        band = band_of(settings, plant)
        if band is not None:
            options["band"] = band
        self._equations = plant.equations(controls, state)
        self._equations_into: InPlace | None = getattr(self._equations, IN_PLACE, None)
        if settings.method in CVODE_METHODS:
            options["max_num_steps"] = settings.max_steps
            if self._equations_into is not None:
                options["into"] = self._evaluate_into
        self._started = False
        self._dense: Callable[[float], FloatArray] | None = None
        self.steps = 0
        own = plant.solver(settings.method, controls) if isinstance(plant, SolverPlant) else None
        if own is not None:
            options["evaluations"] = self._meter
        try:
            self._solver: Solver = (own or SOLVERS[settings.method])(
                self._evaluate,
                state.time,
                vector,
                t_bound,
                rtol=settings.rtol,
                atol=settings.absolute_tolerance(layout),
                max_step=min(settings.max_step, max_step),
                first_step=first_step,
                **options,
            )
        except _UNWOUND as error:
            raise self._failure(error, state.time, vector) from None

    def _evaluate(self, time: float, vector: FloatArray) -> FloatArray:
        """The plant's right-hand side, counted against the budget; the first (every solver's first is at
        the state the leg starts from) must be finite, or no step can be taken from there."""
        self.budget.evaluate()
        derivative = self._equations(time, vector)
        if not self._started:
            self._start(derivative)
        return derivative

    def _evaluate_into(self, time: float, vector: FloatArray, out: FloatArray) -> None:
        """:meth:`_evaluate` written into ``out`` by the plant's in-place right-hand side (CVODE's callback)."""
        self.budget.evaluate()
        self._equations_into(time, vector, out)  # type: ignore[misc]  # given to the solver only when set
        if not self._started:
            self._start(out)

    def _start(self, derivative: FloatArray) -> None:
        """The first evaluation's ``derivative``, which must be finite."""
        if not np.all(np.isfinite(derivative)):
            raise _NoDerivativeError
        self._started = True

    def _meter(self, count: int) -> int:
        """A plant's own solver's ``count`` evaluations made without :meth:`_evaluate`, counted against the
        budget; the evaluations the budget has left."""
        self.budget.evaluate(count)
        return self.budget.evaluation_limit - self.budget.evaluations

    def _failure(self, error: Exception, time: float, vector: FloatArray) -> IntegrationFailedError:
        """The error of a leg stopped from inside its solver, at the last state the solver accepted."""
        state = self._state(time, vector)
        if isinstance(error, _EvaluationsSpentError):
            return self.budget.exhausted(time, state)
        if isinstance(error, _NoDerivativeError):
            return IntegrationFailedError(
                f"the equations of motion are not finite at this state ({self._non_finite(time, vector)}); "
                "no step can be taken from it",
                time,
                state,
            )
        if isinstance(error, CoreError):
            raise error
        return IntegrationFailedError(
            f"the solver could not go on from this state ({type(error).__name__}: {error})", time, state
        )

    def _non_finite(self, time: float, vector: FloatArray) -> str:
        """The components of ``vector`` that are not finite or, if it is, those whose derivative is not."""
        names = self._layout.names
        if np.all(np.isfinite(vector)):
            what, values = "the derivatives of", self._equations(time, vector)
        else:
            what, values = "", vector
        bad = [names[index] for index in np.flatnonzero(~np.isfinite(values))]
        more = ", ..." if len(bad) > NAMED_COMPONENTS else ""
        return f"{what} {', '.join(bad[:NAMED_COMPONENTS])}{more}".strip()

    @property
    def step_size(self) -> float | None:
        """s, the size of the solver's last step (None before the first)."""
        size = self._solver.step_size
        return None if size is None else float(size)

    @property
    def counters(self) -> _Counters:
        solver = self._solver
        return _Counters(int(solver.nfev), int(solver.njev), int(solver.nlu), self.steps)

    @property
    def nfev(self) -> int:
        """Right-hand-side evaluations so far."""
        return int(self._solver.nfev)

    def _step(self) -> list[_Watch]:
        """One natural step; the watches armed inside it, or armed and changing sign over it."""
        solver = self._solver
        t_before = self._move(solver.step, "in its step from t = {start} s")
        if not self.budget.spend():
            raise self.budget.exceeded(float(solver.t), self.step_size, self._state(float(solver.t), solver.y))
        self.steps += 1
        self._dense = None
        t_after = float(solver.t)
        fired = []
        for index, watch in enumerate(self._watches):
            before, after = self._values[index], watch.function(t_after, solver.y)
            self._values[index] = after
            if watch.armed_at > t_after:
                continue
            if watch.armed_at > t_before or _sign_change(before, after, watch.direction):
                fired.append(watch)
        return fired

    def _dense_output(self) -> Callable[[float], FloatArray]:
        if self._dense is None:
            solver = self._solver
            try:
                self._dense = solver.dense_output()  # DOP853's evaluates three more stages
            except _UNWOUND as error:
                raise self._failure(error, float(solver.t), np.array(solver.y)) from None
        return self._dense

    def _state(self, time: float, vector: FloatArray) -> StateT:
        return self._layout.unpack(time, vector, self._held)

    def reach(self, end: float) -> StateT | None:
        """The state at ``end`` (no earlier than the previous call's), or None where the leg must hand over.

        None means a solver step reaching ``end`` crosses a stop or fires a watched trigger (possibly after
        ``end``); the leg is then spent and the caller locates from the previous boundary.
        """
        solver = self._solver
        while solver.t < end:
            if self.steps and not self._watches and isinstance(solver, CvodeSolver):
                return self._state(end, self._advance_to(solver, end))
            if self._step():
                return None
        vector: FloatArray = solver.y if solver.t == end else self._dense_output()(end)
        return self._state(end, vector)

    def _advance_to(self, solver: CvodeSolver, end: float) -> FloatArray:
        """The state at ``end`` from all of CVODE's steps there in one call, past the leg's first step (taken one
        step at a time, so that CVODE sizes it as it always does). Its steps are counted as CVODE's tries
        (:attr:`CvodeSolver.tries`: the binding does not expose CVODE's count), and ``max_steps`` bounds each
        call, in CVODE."""
        tries = solver.tries
        self._move(partial(solver.advance_to, end), f"on its way from t = {{start}} s to {end} s")
        self.steps += solver.tries - tries
        self._dense = None
        return solver.y

    def _move(self, move: Callable[[], str | None], where: str) -> float:
        """The solver moved by ``move`` (a natural step, or CVODE to a time); the time it moved from. Its failure
        (``move``'s message), CVODE running out of ``max_steps`` in one call, or a non-finite state reached raise
        the driver's errors, ``where`` (with ``{start}``, that time) saying over what."""
        solver = self._solver
        t_before, y_before = float(solver.t), np.array(solver.y)
        try:
            message = move()
        except _UNWOUND as error:
            raise self._failure(error, t_before, y_before) from None
        if isinstance(solver, CvodeSolver) and solver.out_of_steps:
            raise self.budget.exceeded(float(solver.t), self.step_size, self._state(float(solver.t), solver.y))
        if solver.status == "failed":
            raise IntegrationFailedError(str(message), t_before, self._state(t_before, solver.y))
        if not np.isfinite(solver.y).all():  # an unmonitored component (infinite atol) can take a NaN
            bad = self._non_finite(float(solver.t), solver.y)
            raise IntegrationFailedError(
                f"the solver's state became non-finite ({bad}) {where.format(start=t_before)}",
                t_before,
                self._state(t_before, y_before),
            )
        return t_before

    def locate(self, sample_times: Sequence[float] = ()) -> tuple[_Hit | None, list[StateT]]:
        """Integrate to the bound, or to the first watch (all armed) located to rounding; samples on the way."""
        solver = self._solver
        wanted = list(sample_times)
        samples: list[StateT] = []
        while solver.status == "running":
            t_before = float(solver.t)
            fired = self._step()
            hit = self._first_root(fired, t_before) if fired else None
            reached = float(solver.t) if hit is None else hit.time
            while wanted and wanted[0] <= reached:
                time = wanted.pop(0)
                samples.append(self._state(time, self._dense_output()(time)))
            if hit is not None:
                return hit, samples
        return None, samples

    def _first_root(self, fired: Sequence[_Watch], t_before: float) -> _Hit:
        """The earliest root among ``fired`` in the last step (the first watch on a tie), as solve_ivp finds it."""
        dense = self._dense_output()
        t_after = float(self._solver.t)

        def root(watch: _Watch) -> float:
            def along(t: float) -> float:
                return watch.function(t, dense(t))

            return float(brentq(along, t_before, t_after, xtol=EVENT_TOLERANCE, rtol=EVENT_TOLERANCE))

        roots = [(root(watch), index) for index, watch in enumerate(fired)]
        time, index = min(roots)
        return _Hit(time, dense(time), fired[index])

    def at_stop(self, hit: _Hit) -> StateT:
        """The state at a located stop, exactly on its bound (the root is exact to rounding)."""
        stop = hit.watch.stop
        assert stop is not None
        vector = hit.vector.copy()
        vector[self._layout.index(stop.component)] = stop.side * stop.bound
        return self._state(hit.time, vector)


def advance(
    plant: Plant[StateT],
    state: StateT,
    controls: Controls,
    dt: float,
    *,
    settings: IntegratorSettings | None = None,
    triggers: Sequence[Trigger] = (),
    sample_times: Sequence[float] = (),
    budget: StepBudget | None = None,
) -> StepResult[StateT]:
    """Integrate one control step of length ``dt`` with ``controls`` held, with fresh located legs.

    Stops early, exactly at the instant, at an end stop (status END_STOP) or at the first trigger (status
    TRIGGERED; a :class:`TimeTrigger` whose time has come fires without integrating). A new leg starts at
    every arming time of a root trigger inside the step. ``sample_times`` inside the step are returned as
    ``samples``. ``budget`` is the control step's :class:`StepBudget` (a new one by default); past it an
    :class:`~tether_ros.core.errors.IntegrationBudgetError` is raised.
    """
    settings = settings or IntegratorSettings()
    require_positive("dt", dt, StateValueError)
    plant.check_controls(state, controls)
    start = state.time
    budget = budget if budget is not None else StepBudget(settings, start)
    counters = _Counters()

    timed = sorted((t for t in triggers if isinstance(t, TimeTrigger)), key=lambda t: t.time)
    if timed and timed[0].time <= start:
        return counters.result(state, StepStatus.TRIGGERED, trigger=timed[0])
    stop = plant.end_stop_now(state, controls)
    if stop is not None:
        return counters.result(state, StepStatus.END_STOP, end_stop=stop.side)

    end = start + dt
    due = [t for t in timed if t.time <= end]
    if due:
        end = due[0].time
    rooted = [t for t in triggers if not isinstance(t, TimeTrigger)]
    boundaries = sorted({arming_time(t) for t in rooted if start < arming_time(t) < end} | {end})
    wanted = sorted(require_finite("sample_times", t, StateValueError) for t in sample_times)
    samples: list[StateT] = []
    leg_start = state
    for leg_end in boundaries:
        armed = [t for t in rooted if arming_time(t) <= leg_start.time]
        leg = Leg(plant, leg_start, controls, settings, leg_end, triggers=armed, budget=budget)
        hit, sampled = leg.locate([t for t in wanted if leg_start.time < t <= leg_end])
        counters.add(leg.counters)
        samples.extend(sampled)
        if hit is not None:
            if hit.watch.stop is not None:
                return counters.result(
                    leg.at_stop(hit), StepStatus.END_STOP, end_stop=hit.watch.stop.side, samples=samples
                )
            return counters.result(
                leg._state(hit.time, hit.vector), StepStatus.TRIGGERED, trigger=hit.watch.trigger, samples=samples
            )
        leg_start = leg._state(leg_end, leg._solver.y)
    if due:
        return counters.result(leg_start, StepStatus.TRIGGERED, trigger=due[0], samples=samples)
    return counters.result(leg_start, StepStatus.COMPLETED, samples=samples)


class Stepper(Generic[StateT]):
    """The control steps of one run: a leg carried across boundaries while nothing changes, else located legs.

    ``control_step`` caps the carried leg's steps and ``end`` (s) is where it is bounded, the run's end.
    With ``carry`` False every control step is integrated with :func:`advance` afresh.
    """

    def __init__(self, settings: IntegratorSettings, control_step: float, end: float, carry: bool = True) -> None:
        self.settings = settings
        self.control_step = control_step
        self.end = end
        self.carry = carry
        self.leg: Leg[StateT] | None = None
        """The carried leg, None after a hand-over or where none can be carried."""
        self.budget = StepBudget(settings, 0.0)
        """The steps left to the control step being integrated, renewed at each one (not at a resume)."""

    def step(
        self,
        plant: Plant[StateT],
        state: StateT,
        controls: Controls,
        target: float,
        triggers: Sequence[Trigger] = (),
        *,
        resume: bool = False,
        sample_times: Sequence[float] = (),
    ) -> StepResult[StateT]:
        """Integrate from ``state`` to ``target`` (s) with ``controls`` held, or to the first stop or trigger.

        ``resume`` continues a control step after an event applied inside it (located legs to its end).
        """
        counters = _Counters()
        if not resume:
            self.budget = StepBudget(self.settings, state.time)
            carried, spent = self._carry(plant, state, controls, target, triggers, sample_times)
            counters.add(spent)
            if carried is not None:
                samples, final = carried[:-1], carried[-1]
                return counters.result(final, StepStatus.COMPLETED, samples=samples)
        samples = []
        while True:
            remaining = target - state.time
            if remaining < TIME_RESOLUTION_S and not _due(triggers, state.time):
                return counters.result(state, StepStatus.COMPLETED, samples=samples)
            inside = [t for t in sample_times if state.time < t < target]
            result = advance(
                plant,
                state,
                controls,
                max(remaining, TIME_RESOLUTION_S),
                settings=self.settings,
                triggers=triggers,
                sample_times=inside,
                budget=self.budget,
            )
            counters.add(_Counters(result.nfev, result.njev, result.nlu, result.steps))
            samples.extend(result.samples)
            if result.status is not StepStatus.COMPLETED:
                return counters.result(
                    result.state, result.status, end_stop=result.end_stop, trigger=result.trigger, samples=samples
                )
            state = result.state

    def _carry(
        self,
        plant: Plant[StateT],
        state: StateT,
        controls: Controls,
        target: float,
        triggers: Sequence[Trigger],
        sample_times: Sequence[float],
    ) -> tuple[list[StateT] | None, _Counters]:
        """The samples and the state at ``target`` from the carried leg (None: it hands over), and its cost.

        The leg goes on while the controls, the plant and the pending root triggers are those it was started
        with and no time trigger falls before ``target``; otherwise a new one starts here, or none.
        """
        timed = [trigger for trigger in triggers if isinstance(trigger, TimeTrigger)]
        if not self.carry or any(trigger.time <= target for trigger in timed):
            self.leg = None
            return None, _Counters()
        roots = tuple(trigger for trigger in triggers if not isinstance(trigger, TimeTrigger))
        leg = self.leg
        if leg is None or leg.controls != controls or leg.plant is not plant or leg.triggers != roots:
            plant.check_controls(state, controls)
            # A new command changes the forces a little: the last step size is a better start than the
            # solver's own guess, which costs two evaluations and usually starts far too small.
            last_step = None if leg is None else leg.step_size
            first_step = None if last_step is None else min(last_step, self.end - state.time)
            leg = Leg(
                plant,
                state,
                controls,
                self.settings,
                self.end,
                max_step=self.control_step,
                first_step=first_step,
                triggers=roots,
            )
        leg.budget = self.budget
        before = leg.counters
        reached: list[StateT] = []
        for time in [*(t for t in sample_times if state.time < t < target), target]:
            sample = leg.reach(time)
            if sample is None:
                break
            reached.append(sample)
        spent = leg.counters
        spent.nfev -= before.nfev
        spent.njev -= before.njev
        spent.nlu -= before.nlu
        spent.steps -= before.steps
        if sample is None:
            self.leg = None
            return None, spent
        self.leg = leg
        return reached, spent


def _due(triggers: Sequence[Trigger], time: float) -> bool:
    """A time trigger is due at ``time`` (the end of the step counts)."""
    return any(isinstance(trigger, TimeTrigger) and trigger.time <= time for trigger in triggers)
