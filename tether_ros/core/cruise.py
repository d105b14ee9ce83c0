"""One scipy solver carried across control-step boundaries while nothing the equations depend on changes.

:func:`tether_ros.core.integrator.advance` starts ``solve_ivp`` afresh at every control step: step-size
selection, at least one full step ending exactly on the boundary, and solve_ivp's set-up, for every step.
While the held controls and the configuration stay the same, the right-hand side is the same smooth
function on both sides of a boundary, so a :class:`Cruise` keeps one solver (the scenario's method and
tolerances) running over the whole run and takes each boundary state from the dense output of the natural
step that spans it. A run with open-loop controls and no events is then integrated exactly as a single
``solve_ivp`` call over its duration, sampled at the boundaries, for a fraction of the cost per step.

Natural steps are capped at the control step (``max_step``), as :func:`advance`'s are by construction:
without the cap, DOP853 accepted a 22 s step in S9 (a spin period is 27 s) whose error estimate missed an
energy error of 1e-7, where capped steps keep energy to 1e-12.

A cruise does not locate roots: it watches the axial end stops and the pending root triggers at the end
of each of its steps, and gives up (:meth:`Cruise.reach` returns None) when a step reaching the boundary
changes the sign of one (with solve_ivp's test for terminal events), or arms a trigger inside it. The
run then integrates that control step with :func:`advance`, which finds the instant.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

from scipy.integrate import BDF, DOP853, LSODA, RK23, RK45, OdeSolver, Radau

from tether_ros.core.dynamics import EquationsOfMotion
from tether_ros.core.errors import IntegrationFailedError
from tether_ros.core.integrator import IntegratorSettings, check_controls
from tether_ros.core.model import Configuration
from tether_ros.core.state import Controls, MotionState, StateLayout
from tether_ros.core.tether import FloatArray
from tether_ros.core.triggers import RootTrigger, arming_time, trigger_condition

SOLVERS: dict[str, type[OdeSolver]] = {
    "DOP853": DOP853,
    "RK45": RK45,
    "RK23": RK23,
    "Radau": Radau,
    "BDF": BDF,
    "LSODA": LSODA,
}
"""scipy's solver class for each :data:`tether_ros.core.integrator.METHODS` name."""

Z_INDEX = 3
"""Index of z in the integrator vector of an axial layout."""


class Cruise:
    """A solver from ``state`` to ``t_bound`` with ``controls`` held, sampled at increasing boundary times.

    ``max_step`` (s) bounds the solver's steps on top of ``settings.max_step``.
    """

    def __init__(
        self,
        config: Configuration,
        state: MotionState,
        controls: Controls,
        settings: IntegratorSettings,
        t_bound: float,
        max_step: float = math.inf,
        triggers: Sequence[RootTrigger] = (),
        first_step: float | None = None,
    ) -> None:
        check_controls(config, state, controls)
        self.configuration = config
        self.controls = controls
        self.triggers = tuple(triggers)
        self._layout = StateLayout.of(config)
        self._held = state
        self._watches = [(arming_time(trigger), *trigger_condition(trigger, config)) for trigger in self.triggers]
        self._values = [condition(state) for _, condition, _ in self._watches]
        """Each trigger's condition at the solver's present time."""
        # A facility at a stop and moving out crosses it in the first step, so that case hands over too.
        self._z_max = config.model.limits.z_max if config.model.axial_drive else None
        self._solver = SOLVERS[settings.method](
            EquationsOfMotion(config, controls, state.z),
            state.time,
            self._layout.pack(state),
            t_bound,
            rtol=settings.rtol,
            atol=settings.atol,
            max_step=min(settings.max_step, max_step),
            first_step=first_step,
        )
        self._dense: Callable[[float], FloatArray] | None = None

    @property
    def step_size(self) -> float | None:
        """s, the size of the solver's last step (None before the first)."""
        size = self._solver.step_size
        return None if size is None else float(size)

    @property
    def nfev(self) -> int:
        """Right-hand-side evaluations so far."""
        return int(self._solver.nfev)

    def reach(self, end: float) -> MotionState | None:
        """The state at ``end`` (no earlier than the previous call's), or None where :func:`advance` must take over.

        None means a solver step reaching ``end`` crosses ``|z| = z_max`` or fires a watched trigger (possibly
        after ``end``); the cruise is then spent and the caller integrates from the previous boundary.
        """
        solver = self._solver
        while solver.t < end:
            t_before = float(solver.t)
            z_before = float(solver.y[Z_INDEX]) if self._z_max is not None else 0.0
            message = solver.step()
            if solver.status == "failed":
                raise IntegrationFailedError(str(message), float(solver.t))
            self._dense = None
            if self._z_max is not None and _crosses_stop(z_before, float(solver.y[Z_INDEX]), self._z_max):
                return None
            if self._watches and self._fires(t_before, float(solver.t), solver.y):
                return None
        if solver.t == end:
            vector: FloatArray = solver.y
        else:
            if self._dense is None:
                self._dense = solver.dense_output()
            vector = self._dense(end)
        return self._layout.unpack(end, vector, self._held)

    def _fires(self, t_before: float, t_after: float, vector: FloatArray) -> bool:
        """A trigger armed inside the step ``[t_before, t_after]``, or armed and changing sign over it."""
        state = self._layout.unpack(t_after, vector, self._held)
        fires = False
        for index, (armed_at, condition, direction) in enumerate(self._watches):
            before, after = self._values[index], condition(state)
            self._values[index] = after
            if armed_at > t_after:
                continue
            fires = fires or armed_at > t_before or _sign_change(before, after, direction)
        return fires


def _sign_change(before: float, after: float, direction: int) -> bool:
    """solve_ivp's test for a terminal event over a step: zero counts, ``direction`` 0 means either way."""
    rising = before <= 0.0 <= after
    falling = before >= 0.0 >= after
    return (rising and direction >= 0) or (falling and direction <= 0)


def _crosses_stop(z_before: float, z_after: float, z_max: float) -> bool:
    """A step from ``z_before`` to ``z_after`` reaches ``+z_max`` going up or ``-z_max`` going down.

    The test of solve_ivp's terminal events, so the cruise hands over exactly where :func:`advance` stops.
    """
    return _sign_change(z_before - z_max, z_after - z_max, 1) or _sign_change(z_before + z_max, z_after + z_max, -1)
