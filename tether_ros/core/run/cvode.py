"""SUNDIALS CVODE (through scikit-sundae) behind the few members of scipy's ``OdeSolver`` the driver uses.

The integration driver (:mod:`tether_ros.core.run.integrator`) steps a solver one natural step at a time, reads
its ``t``, ``y``, ``status`` and ``step_size``, evaluates its dense output inside the last step (to sample
the control-step grid and to locate stops and triggers with its own root finding, so that a CVODE run's
events mean exactly what a scipy run's do) and counts ``nfev``, ``njev`` and ``nlu``. :class:`CvodeSolver`
gives it those on CVODE: a step is ``CVode(..., CV_ONE_STEP)`` with the bound as the stop time, and the dense
output is CVODE's own interpolation of its Nordsieck history (``CVodeGetDky``, reached through ``CVode`` in
normal mode at a time inside the last step, which takes no step).

Where the driver watches nothing (no stop, no trigger), :meth:`CvodeSolver.advance_to` lets CVODE take all the
steps to a time in one call (its normal mode), without a return to Python per step. CVODE's steps do not
depend on how they are asked for, except the first: its initial step estimate reads the output time (``cvHin``
bounds the step by a tenth of the distance to it), so a leg's first step is always taken one-step toward the
bound, and then a run carried in normal mode is bit for bit the run stepped one step at a time.

What scikit-sundae does not expose, and what stands in for it:

- Quadratures (CVODES's, with ``errconQ`` off): a plant's unmonitored integrals stay in the state, with an
  absolute tolerance of :data:`UNMONITORED_ATOL` (their weight in every norm is 1e-300: out of the error
  test and the Newton test, as scipy's infinite ``atol`` leaves them out; CVODE refuses an infinite one's
  difference quotients).
- The number of LU factorisations (``CVodeGetNumLinSolvSetups``): ``nlu`` is 0.
- A bound within ``2 eps |t|`` of the start is refused by CVODE (``CV_TOO_CLOSE``): it is crept over in one
  Euler step. CVODE itself takes a step that ends within ``100 eps (|t| + |h|)`` of the bound as reaching it
  (a leg that short is integrated to within ``|y'| 100 eps |t|``: 1.4e-5 m at orbital speed after a day).
- SUNDIALS's error messages are printed on stdout by scikit-sundae's handler; they are caught here and
  become the failure's message. Its warnings (``t + h = t``, ten times a solver) go to its logger's warning
  file, ``SUNLOGGER_WARNING_FILENAME``, which is the null device unless the environment names another: a
  step that makes no progress is a failure here (as scipy's "step size is less than the spacing between
  numbers"), the warnings say nothing more.
"""

from __future__ import annotations

import io
import math
import os
import sys
from collections.abc import Callable
from typing import Any, Literal

import numpy as np

from tether_ros.core.records.arrays import FloatArray
from tether_ros.core.run.cvode_library import NativeCallbacks, NativeCvode
from tether_ros.core.run.plant import IN_PLACE, InPlace

CvodeMethod = Literal["BDF", "Adams"]
LinearSolver = Literal["dense", "band"]

UNMONITORED_ATOL = 1e300
"""The absolute tolerance that stands for an infinite one (an unmonitored integral's): finite, so that a
difference-quotient Jacobian's increment stays finite, and so large that the component's weight is nil."""

TSTOP_RETURN = 1
"""CVODE's ``CV_TSTOP_RETURN``: the step ended on the stop time (the bound)."""
TOO_MUCH_WORK = -1
"""CVODE's ``CV_TOO_MUCH_WORK``: a normal-mode call took ``mxstep`` steps without reaching its output time."""
TOO_CLOSE = -27
"""CVODE's ``CV_TOO_CLOSE``: the bound is within rounding of the start (no step can be sized)."""
STEPS_PER_CALL = 1_000_000
"""CVODE's ``mxstep`` by default: a one-step call takes one step, so it never binds (the driver counts the budget
of those); a normal-mode call (:meth:`CvodeSolver.advance_to`) is bounded by the ``max_num_steps`` it is given."""

WARNINGS_FILE_VARIABLE = "SUNLOGGER_WARNING_FILENAME"
"""The environment variable SUNDIALS reads, when it creates a solver's context, for its warnings' file."""

NATIVE_OPTIONS = ("method", "rtol", "atol", "max_step", "first_step", "max_num_steps")
"""The options :class:`~tether_ros.core.run.cvode_library.NativeCvode` takes as scikit-sundae's ``CVODE`` does."""

RightHandSide = Callable[[float, FloatArray], FloatArray]
EvaluationMeter = Callable[[int], int]
"""The driver's meter (``run.plant.SolverFactory``): counts evaluations, returns how many the budget has left."""
Jacobian = Callable[[float, FloatArray], Any]


class CvodeSolver:
    """One CVODE integration from ``t0`` to ``t_bound`` (the arguments of scipy's ``OdeSolver``).

    ``jac`` gives ``d f / d y`` (a dense array or a scipy sparse matrix); without it CVODE differences ``fun``.
    ``into`` is ``fun``'s in-place form (``plant.InPlace``), as is ``jac``'s :data:`~tether_ros.core.run.plant.IN_PLACE`
    attribute where it has one: CVODE's callbacks then write into its own arrays, with no copy of its state.
    ``band`` is ``(lower, upper)``, the Jacobian's bandwidths, for CVODE's band solver (dense without it).
    ``max_num_steps`` bounds the steps of one :meth:`advance_to` call. ``native``: C callbacks for ``fun`` and
    ``jac`` (with ``band``), on CVODE's C API (:mod:`tether_ros.core.run.cvode_library`), the same library and
    calls as scikit-sundae's. ``fun`` is then called once first, at ``t0`` and ``y0`` (the driver counts it and
    refuses a non-finite derivative there), standing for CVODE's own first evaluation (there too), and to creep
    over a bound within rounding; ``evaluations``, the driver's meter, counts the callbacks' evaluations after
    each call (raising once the budget is spent) and bounds them (the callbacks refuse past what it has left).
    """

    def __init__(
        self,
        fun: RightHandSide,
        t0: float,
        y0: FloatArray,
        t_bound: float,
        *,
        method: CvodeMethod,
        rtol: float,
        atol: float | FloatArray,
        max_step: float = math.inf,
        first_step: float | None = None,
        jac: Jacobian | None = None,
        band: tuple[int, int] | None = None,
        max_num_steps: int = STEPS_PER_CALL,
        into: InPlace | None = None,
        native: NativeCallbacks | None = None,
        evaluations: EvaluationMeter | None = None,
    ) -> None:
        self._fun = fun
        self._into = into
        self._jac = jac
        self._jac_into: InPlace | None = getattr(jac, IN_PLACE, None)
        self.t = float(t0)
        self.y: FloatArray = np.array(y0, dtype=float)
        self.t_bound = float(t_bound)
        self.status = "running"
        self.step_size: float | None = None
        self.nfev = 0
        self.njev = 0
        self.nlu = 0
        self.out_of_steps = False
        """The last :meth:`advance_to` took ``max_num_steps`` steps without reaching its time."""
        self.tries = 0
        """CVODE's step tries as the right-hand side saw them: the distinct times it was evaluated at (its BDF and
        Adams correctors evaluate it only at the end of the step they try; a retried step counts twice, and the
        first step's size estimate a few). scikit-sundae does not expose CVODE's count of steps."""
        self._t_old = self.t
        self._interpolated = False
        """The dense output was evaluated since the last step."""
        self._evaluated_at = (self.t, self.t)
        """The last two distinct times the right-hand side was evaluated at (:meth:`_evaluated_step`)."""
        self._line: tuple[float, FloatArray, FloatArray] | None = None
        """The start, state and slope of a :meth:`_creep` (its dense output), else None."""
        options: dict[str, Any] = {
            "method": method,
            "rtol": rtol,
            "atol": _finite(atol),
            "max_step": 0.0 if math.isinf(max_step) else float(max_step),  # 0: unbounded
            "first_step": 0.0 if first_step is None else float(first_step),  # 0: CVODE's own estimate
            "max_num_steps": int(max_num_steps),
        }
        if jac is not None:
            options["jacfn"] = self._jacobian
        if band is not None:
            options.update(linsolver="band", lband=int(band[0]), uband=int(band[1]))
        self._banded = band is not None
        os.environ.setdefault(WARNINGS_FILE_VARIABLE, os.devnull)
        self._sink = io.StringIO()
        self._native = native
        self._meter = evaluations
        self._metered = 0
        """The callbacks' evaluations counted (by the meter, or by ``fun``'s first call)."""
        self._first_slope: FloatArray | None = None
        """``fun``'s first call, standing for CVODE's first evaluation (None without ``native``)."""
        self._library: NativeCvode | None = None
        self._solver: Any
        if native is not None:
            if band is None:
                raise ValueError("CVODE's C callbacks need its band solver (a band)")
            self._first_slope = fun(self.t, self.y)
            self._metered = 1
            self._library = NativeCvode(
                native.rhs, native.jacobian, native.user_data, self.y.size, band=band,
                **{key: options[key] for key in NATIVE_OPTIONS},
            )  # fmt: skip
            self._solver = self._library
        else:
            from sksundae.cvode import CVODE  # here: a scipy method's run does not load SUNDIALS (30 ms)

            self._solver = CVODE(self._rhs if into is None else self._rhs_into, **options)
        result = self._call(self._solver.init_step, self.t, self.y)
        if not result.success:
            self.status = "failed"

    def _rhs(self, time: float, y: FloatArray, derivative: FloatArray) -> None:
        # CVODE's y is a read-only view of its own vector: the plant gets a copy it may keep.
        derivative[:] = self._fun(time, np.array(y))
        self._count_try(time)

    def _rhs_into(self, time: float, y: FloatArray, derivative: FloatArray) -> None:
        """:meth:`_rhs` through ``into``, on CVODE's own arrays (it keeps no reference to ``y``)."""
        self._into(time, y, derivative)  # type: ignore[misc]  # set when this is CVODE's callback
        self._count_try(time)

    def _count_try(self, time: float) -> None:
        """A new time the right-hand side is evaluated at is a try (the C callbacks keep the same books)."""
        if time != self._evaluated_at[1]:
            self._evaluated_at = (self._evaluated_at[1], time)
            self.tries += 1

    def _evaluated_step(self) -> float | None:
        """s, the last step's size as the right-hand side saw it: CVODE's BDF and Adams correctors evaluate it
        only at the end of the step they try, so the last two times it was evaluated at are the ends of the last
        two tries (of the last two steps, unless the last was retried). CVODE's own ``hu`` is not exposed; this
        is what a new leg starts with (a first step's size, checked like any other)."""
        before, last = self._evaluated_at
        return last - before if last > before else self.step_size

    def _jacobian(self, time: float, y: FloatArray, _derivative: FloatArray, matrix: FloatArray) -> None:
        assert self._jac is not None  # CVODE calls it only when given
        if self._jac_into is not None:  # the whole n x n matrix, which sksundae hands to the band solver too
            self._jac_into(time, y, matrix)
            return
        jacobian = self._jac(time, np.array(y))
        if not hasattr(jacobian, "tocoo"):
            matrix[:, :] = jacobian
        elif self._banded:
            # The band solver reads only its diagonals of ``matrix``: the entries alone, O(n), not the n^2 matrix.
            entries = jacobian.tocoo()
            matrix[entries.row, entries.col] = entries.data
        else:
            matrix[:, :] = jacobian.toarray()  # sparse above DENSE_UP_TO

    def _call(self, method: Callable[..., Any], *arguments: Any) -> Any:
        """``method(*arguments)`` with SUNDIALS's printed messages caught (they name what failed)."""
        if self._native is not None:
            if self._meter is not None:
                self._native.limit_evaluations(self._metered + self._meter(0))
            result = method(*arguments)
            self.tries, self._evaluated_at = self._native.tries, self._native.evaluated_at
            made = self._native.evaluations - self._metered
            if made > 0:
                self._metered += made
                if self._meter is not None:
                    self._meter(made)
            return result
        stdout = sys.stdout
        sys.stdout = self._sink
        try:
            return method(*arguments)
        finally:
            sys.stdout = stdout

    def _message(self, result: Any) -> str:
        if self._library is not None:
            printed = self._library.take_printed()
        else:
            printed = " ".join(self._sink.getvalue().split())
            self._sink = io.StringIO()
        return f"CVODE: {result.message}" + (f" ({printed})" if printed else "")

    def step(self) -> str | None:
        """One natural step toward ``t_bound`` (never past it); a message if CVODE failed, else None."""
        result = self._call(self._solver.step, self.t_bound, "onestep", self.t_bound)
        if self._interpolated and result.success and float(result.t) == self.t:
            # After an interpolated output CVODE's one-step mode first returns the step it had taken.
            result = self._call(self._solver.step, self.t_bound, "onestep", self.t_bound)
        self._interpolated = False
        if result.status == TOO_CLOSE:
            self._creep()
            return None
        if not result.success:
            self.status = "failed"
            return self._message(result)
        if float(result.t) == self.t:
            self.status = "failed"
            return f"CVODE: the step size fell below the spacing between numbers at t = {self.t} s"
        self._t_old = self.t
        self.step_size = float(result.t) - self._t_old
        self.nfev, self.njev = int(result.nfev), int(result.njev)
        self._arrive(result)
        return None

    def advance_to(self, time: float) -> str | None:
        """All of CVODE's steps to ``time`` (no later than ``t_bound``) in one call, the state there from its
        interpolation; a message if CVODE failed, else None. The solver is not stepped one step at a time again
        (CVODE's one-step mode would first return the step this call ended inside)."""
        result = self._call(self._solver.step, time, "normal", self.t_bound)
        self._interpolated = False
        self.nfev, self.njev = int(result.nfev), int(result.njev)
        self.step_size = self._evaluated_step()
        if not result.success:
            self.status = "failed"
            self.out_of_steps = result.status == TOO_MUCH_WORK
            if self.out_of_steps:  # CVODE returns where it got to
                self.t, self.y = float(result.t), result.y
            return self._message(result)
        self._arrive(result)
        return None

    def _arrive(self, result: Any) -> None:
        """At a successful call's time and state: on the bound, finished."""
        self.t, self.y = float(result.t), result.y
        if result.status == TSTOP_RETURN or self.t >= self.t_bound:
            self.t = self.t_bound
            self.status = "finished"

    def _creep(self) -> None:
        """A bound within rounding of the start (below ``2 eps |t|``): one Euler step, exact to its rounding."""
        if self._native is not None and self._native.evaluations == 0 and self._first_slope is not None:
            slope = self._first_slope  # CVODE refused before its first evaluation, which this stood for
        else:
            slope = self._fun(self.t, self.y)
        self.nfev += 1
        self._line = (self.t, self.y, slope)
        self._t_old, self.t = self.t, self.t_bound
        self.step_size = self.t - self._t_old
        self.y = self.y + self.step_size * slope
        self.status = "finished"

    def dense_output(self) -> Callable[[float], FloatArray]:
        """The solution inside the last step, from CVODE's interpolating polynomial."""
        if self._line is not None:
            start, y_start, slope = self._line
            return lambda time: np.asarray(y_start + (time - start) * slope)

        def interpolate(time: float) -> FloatArray:
            self._interpolated = True
            result = self._call(self._solver.step, time, "normal", None)
            if not result.success:
                raise ValueError(self._message(result))
            return np.asarray(result.y)

        return interpolate


def _finite(atol: float | FloatArray) -> float | FloatArray:
    if np.ndim(atol) == 0:
        return UNMONITORED_ATOL if math.isinf(float(atol)) else float(atol)
    return np.where(np.isinf(atol), UNMONITORED_ATOL, atol)
