"""CVODE on the compiled kernels' C callbacks (``compiled.cvode_callbacks``, ``run.cvode_library``) flies the run
scikit-sundae's Python callbacks fly, to the bit: the same library, options and calls, the same kernels."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tether_ros.core.errors import CoreError
from tether_ros.core.lumped.compiled.bound import NATIVE_CVODE_METHODS
from tether_ros.core.lumped.compiled.cvode_callbacks import C_LIMIT, CallbackData
from tether_ros.core.lumped.layout import INTEGRALS
from tether_ros.core.lumped.plant import LumpedPlant
from tether_ros.core.lumped.spec import LUMPED_INTEGRATOR_DEFAULT
from tether_ros.core.records.controls import Controls
from tether_ros.core.run.build import build_run
from tether_ros.core.run.control import Controller
from tether_ros.core.run.cvode import CvodeSolver
from tether_ros.core.run.loop import Run, RunStatus
from tether_ros.core.scenario.schema import Scenario, load_scenario
from tether_ros.validation.materials import DYNEEMA_SK78

from tests.core.lumped.compiled.states import combinations, make_plant, random_state

S4 = Path(__file__).resolve().parents[3] / "scenarios" / "s4_spinup_elliptic.yaml"
DAY_SEGMENTS = 10
DAY_SPAN_S = 200.0
SPINNING_PSI_DOT = 0.0088
"""rad/s, the benchmark day's spinning start (benchmarks/bench_lumped.py)."""
DAMPING_RATIO = 0.3
"""The benchmark's segment damping ratio."""
CONTROL_STEP_S = 10.0
ONE_STEPS = 20
"""Steps taken one at a time before the rest in CVODE's normal mode (the driver's way: its first step, then
all the steps to each control time)."""
SMALL_SPAN_S = 2.0
SMALL_CONTROL_S = 0.5
RTOL, ATOL = 1e-9, 1e-7
TORQUE_N_M = 2.0e4
EVALUATION_LIMIT = 40
WATCHED_SCENARIOS = ("f6_capture_shock", "f7_release_recoil", "f8_spinning_cut")
"""Lumped scenarios with a capture, a release or a cut (the driver steps one step at a time and locates them on
CVODE's dense output), flown on the lumped default's integrator."""
CREEP_START_S = 1000.0
CREEP_SPAN_S = 1e-13
"""s, a bound within 2 eps |t| of the start: CVODE refuses it (``CV_TOO_CLOSE``), the solver creeps over it."""
SHORT_BUDGET_STEPS = 3
"""integrator.max_steps for a control step that runs out of them (the day's first takes hundreds)."""

Record = tuple[float, float | None, int, int, int, bytes]


def day_scenario(integrator: dict[str, Any] | None = None) -> Scenario:
    """The benchmark day's set-up at N = 10 (S4 spinning, lumped in Dyneema, the lumped default integrator, with
    ``integrator``'s settings over it) over :data:`DAY_SPAN_S`."""
    document: dict[str, Any] = load_scenario(S4).model_dump()
    document["duration"] = DAY_SPAN_S
    document["initial_state"]["coordinates"]["psi_dot"] = SPINNING_PSI_DOT
    lumped = {"model": "lumped", "segments": DAY_SEGMENTS, "youngs_modulus": DYNEEMA_SK78.youngs_modulus,
              "damping_ratio": DAMPING_RATIO}  # fmt: skip
    document["tether"] = {**document["tether"], **lumped}
    document["integrator"] = {**LUMPED_INTEGRATOR_DEFAULT, **(integrator or {})}
    return Scenario.model_validate(document)


def day_plant() -> tuple[LumpedPlant, Any, Controls, Any]:
    """The benchmark day's plant, start, first controls and integrator settings."""
    scenario = day_scenario()
    setup = build_run(scenario)
    run = Run(setup)
    command = Controller(setup.controller).command(run.control_inputs(), scenario.control_step)
    assert isinstance(run.plant, LumpedPlant)
    return run.plant, run.state, Controls(command.motor_torque, command.axial_force), setup.integrator


def solver(lumped: LumpedPlant, state: Any, controls: Controls, atol: Any, rtol: float, span: float,
           native: bool, **options: Any) -> tuple[CvodeSolver, CallbackData | None]:  # fmt: skip
    y0 = lumped.layout.pack(state)
    equations = lumped.equations(controls, state)
    band = lumped.bandwidths()
    callbacks = CallbackData.of(lumped._kernel_data, y0.size, controls.motor_torque, band, state.time)
    solver = CvodeSolver(
        equations, state.time, y0, state.time + span, rtol=rtol, atol=atol,
        jac=lumped.jacobian(controls, state), band=band, into=equations.into,  # type: ignore[attr-defined]  # the compiled kernels' equations
        native=callbacks if native else None, **{"method": "BDF", **options},
    )  # fmt: skip
    return solver, callbacks if native else None


def record(solver: CvodeSolver) -> Record:
    return solver.t, solver.step_size, solver.nfev, solver.njev, solver.tries, np.asarray(solver.y).tobytes()


def fly(solver: CvodeSolver, control_s: float) -> tuple[list[Record], list[str | None], bytes]:
    """Twenty steps one at a time, the dense output inside the last, then the control times in normal mode."""
    records, messages = [], []
    for _ in range(ONE_STEPS):
        messages.append(solver.step())
        records.append(record(solver))
        if solver.status != "running":
            return records, messages, b""
    inside = np.asarray(solver.dense_output()(solver.t - 0.5 * (solver.step_size or 0.0))).tobytes()
    time = solver.t_bound - control_s * int((solver.t_bound - solver.t) / control_s)
    while time <= solver.t_bound and solver.status == "running":
        if time > solver.t:
            messages.append(solver.advance_to(time))
            records.append(record(solver))
        time += control_s
    return records, messages, inside


@pytest.mark.parametrize("method", ["BDF", "Adams"])
def test_the_benchmark_days_first_200_s_on_c_callbacks_are_scikit_sundaes_to_the_bit(method: str) -> None:
    lumped, state, controls, settings = day_plant()
    atol = settings.absolute_tolerance(lumped.layout)
    python, native = (
        fly(solver(lumped, state, controls, atol, settings.rtol, DAY_SPAN_S, native, method=method)[0], CONTROL_STEP_S)
        for native in (False, True)
    )
    assert python[0][-1][0] == DAY_SPAN_S
    assert len(python[0]) > ONE_STEPS
    assert native == python


def test_every_reaction_taper_and_damping_from_a_random_state_flies_the_same_on_c_callbacks() -> None:
    for number, (reaction, taper, damping) in enumerate(combinations()):
        lumped = make_plant(reaction, taper, damping)
        state, _ = random_state(lumped, np.random.default_rng(number))
        atol = np.full(lumped.layout.size, ATOL)
        atol[[lumped.layout.index(name) for name in INTEGRALS]] = np.inf
        controls = Controls(motor_torque=TORQUE_N_M)
        python = fly(solver(lumped, state, controls, atol, RTOL, SMALL_SPAN_S, native=False)[0], SMALL_CONTROL_S)
        native = fly(solver(lumped, state, controls, atol, RTOL, SMALL_SPAN_S, native=True)[0], SMALL_CONTROL_S)
        assert native == python, (reaction, taper, damping)
        assert python[0][-1][0] == SMALL_SPAN_S, (reaction, taper, damping)


def test_past_its_evaluation_limit_the_right_hand_side_stops_cvode_with_a_message_that_says_so() -> None:
    lumped, state, controls, settings = day_plant()
    cvode, callbacks = solver(lumped, state, controls, settings.absolute_tolerance(lumped.layout), settings.rtol,
                              DAY_SPAN_S, native=True)  # fmt: skip
    assert callbacks is not None
    callbacks.counts[C_LIMIT] = EVALUATION_LIMIT
    message = cvode.advance_to(DAY_SPAN_S)
    assert cvode.status == "failed"
    assert message is not None
    assert "right-hand-side function had a non-recoverable error" in message
    assert cvode.nfev == EVALUATION_LIMIT + 1  # CVODE counts the call refused


def flown_through_the_driver(scenario: Scenario) -> tuple[list[tuple[bytes, int]], str]:
    """Each control step's state and the run's evaluations, as the headless runner flies ``scenario``; the
    failure that ended it, if one did."""
    setup = build_run(scenario)
    run = Run(setup)
    controller = Controller(setup.controller)
    steps: list[tuple[bytes, int]] = []
    try:
        while run.status is RunStatus.RUNNING:
            command = controller.command(run.control_inputs(), scenario.control_step)
            run.advance(Controls(command.motor_torque, command.axial_force))
            steps.append((run.plant.layout.pack(run.state).tobytes(), run.nfev))
    except CoreError as error:
        return steps, str(error)
    return steps, str(run.failure or "")


def test_the_driver_flies_the_lumped_default_on_c_callbacks_as_on_python_callbacks(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    native = flown_through_the_driver(day_scenario())
    monkeypatch.delitem(NATIVE_CVODE_METHODS, "CVODE_BDF")
    python = flown_through_the_driver(day_scenario())
    assert len(python[0]) == DAY_SPAN_S / CONTROL_STEP_S
    assert native == python


def test_a_control_step_out_of_steps_fails_alike_on_c_and_python_callbacks(monkeypatch: pytest.MonkeyPatch) -> None:
    scenario = day_scenario({"max_steps": SHORT_BUDGET_STEPS})
    native = flown_through_the_driver(scenario)
    monkeypatch.delitem(NATIVE_CVODE_METHODS, "CVODE_BDF")
    python = flown_through_the_driver(scenario)
    assert "integrator.max_steps" in python[1]
    assert native == python


class _SpentError(Exception):
    """The test's budget, spent."""


class _Budget:
    """The driver's evaluation budget in small: counts evaluations and raises past ``limit``."""

    def __init__(self, limit: int) -> None:
        self.limit = limit
        self.evaluations = 0

    def evaluate(self, count: int = 1) -> None:
        self.evaluations += count
        if self.evaluations > self.limit:
            raise _SpentError

    def meter(self, count: int) -> int:
        self.evaluate(count)
        return self.limit - self.evaluations


def metered(lumped: LumpedPlant, state: Any, controls: Controls, settings: Any, span: float, native: bool,
            budget: _Budget) -> CvodeSolver:  # fmt: skip
    """CVODE from ``state`` over ``span``, its evaluations counted by ``budget`` as the driver counts them."""
    y0 = lumped.layout.pack(state)
    equations = lumped.equations(controls, state)
    band = lumped.bandwidths()

    def counted(time: float, y: Any) -> Any:
        budget.evaluate()
        return equations(time, y)

    def counted_into(time: float, y: Any, out: Any) -> None:
        budget.evaluate()
        equations.into(time, y, out)  # type: ignore[attr-defined]  # the compiled kernels' equations

    callbacks = CallbackData.of(lumped._kernel_data, y0.size, controls.motor_torque, band, state.time)
    return CvodeSolver(
        counted, state.time, y0, state.time + span, method="BDF", rtol=settings.rtol,
        atol=settings.absolute_tolerance(lumped.layout), jac=lumped.jacobian(controls, state), band=band,
        into=counted_into, native=callbacks if native else None, evaluations=budget.meter if native else None,
    )  # fmt: skip


def test_the_drivers_meter_stops_the_c_callbacks_at_the_evaluation_the_python_callbacks_stop_at() -> None:
    lumped, state, controls, settings = day_plant()
    spent_at = []
    for native in (False, True):
        budget = _Budget(EVALUATION_LIMIT)
        cvode = metered(lumped, state, controls, settings, DAY_SPAN_S, native, budget)
        with pytest.raises(_SpentError):
            cvode.advance_to(DAY_SPAN_S)
        spent_at.append(budget.evaluations)
    assert spent_at == [EVALUATION_LIMIT + 1, EVALUATION_LIMIT + 1]


def test_a_bound_within_rounding_is_crept_over_with_the_same_evaluations_on_c_and_python_callbacks() -> None:
    lumped, state, controls, settings = day_plant()
    late = replace(state, time=CREEP_START_S)
    crept = []
    for native in (False, True):
        budget = _Budget(EVALUATION_LIMIT)
        cvode = metered(lumped, late, controls, settings, CREEP_SPAN_S, native, budget)
        assert cvode.step() is None
        crept.append((cvode.status, cvode.t, cvode.nfev, budget.evaluations, cvode.y.tobytes()))
    assert crept[0][:4] == ("finished", CREEP_START_S + CREEP_SPAN_S, 1, 1)
    assert crept[1] == crept[0]


def test_cvode_out_of_steps_in_one_call_says_so_in_the_same_words_on_c_and_python_callbacks() -> None:
    lumped, state, controls, settings = day_plant()
    atol = settings.absolute_tolerance(lumped.layout)
    messages = []
    for native in (False, True):
        cvode = solver(lumped, state, controls, atol, settings.rtol, DAY_SPAN_S, native, max_num_steps=5)[0]
        messages.append((cvode.advance_to(DAY_SPAN_S), cvode.out_of_steps, cvode.t, cvode.nfev))
    assert messages[0][0] is not None
    assert "mxstep" in messages[0][0]
    assert messages[1] == messages[0]


@pytest.mark.parametrize("name", WATCHED_SCENARIOS)
def test_a_shipped_scenarios_events_on_cvode_fly_the_same_on_c_and_python_callbacks(
    name: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    document: dict[str, Any] = load_scenario(S4.with_name(f"{name}.yaml")).model_dump()
    document["integrator"] = {**document["integrator"], **LUMPED_INTEGRATOR_DEFAULT}
    scenario = Scenario.model_validate(document)
    native = flown_through_the_driver(scenario)
    monkeypatch.delitem(NATIVE_CVODE_METHODS, "CVODE_BDF")
    python = flown_through_the_driver(scenario)
    assert len(python[0]) > 1
    assert native == python
