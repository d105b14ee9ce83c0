"""CVODE on the compiled kernels' C callbacks (``compiled.cvode_callbacks``, ``run.cvode_library``) flies the run
scikit-sundae's Python callbacks fly, to the bit: the same library, options and calls, the same kernels."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from tether_ros.core.lumped.compiled.cvode_callbacks import C_LIMIT, CallbackData
from tether_ros.core.lumped.layout import INTEGRALS
from tether_ros.core.lumped.plant import LumpedPlant
from tether_ros.core.lumped.spec import LUMPED_INTEGRATOR_DEFAULT
from tether_ros.core.records.controls import Controls
from tether_ros.core.run.build import build_run
from tether_ros.core.run.control import Controller
from tether_ros.core.run.cvode import CvodeSolver
from tether_ros.core.run.loop import Run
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

Record = tuple[float, float | None, int, int, int, bytes]


def day_plant() -> tuple[LumpedPlant, Any, Controls, Any]:
    """The benchmark day's set-up at N = 10 (S4 spinning, lumped in Dyneema, the lumped default integrator)."""
    document: dict[str, Any] = load_scenario(S4).model_dump()
    document["initial_state"]["coordinates"]["psi_dot"] = SPINNING_PSI_DOT
    lumped = {"model": "lumped", "segments": DAY_SEGMENTS, "youngs_modulus": DYNEEMA_SK78.youngs_modulus,
              "damping_ratio": DAMPING_RATIO}  # fmt: skip
    document["tether"] = {**document["tether"], **lumped}
    document["integrator"] = dict(LUMPED_INTEGRATOR_DEFAULT)
    scenario = Scenario.model_validate(document)
    setup = build_run(scenario)
    run = Run(setup)
    command = Controller(setup.controller).command(run.control_inputs(), scenario.control_step)
    assert isinstance(run.plant, LumpedPlant)
    return run.plant, run.state, Controls(command.motor_torque, command.axial_force), setup.integrator


def solver(lumped: LumpedPlant, state: Any, controls: Controls, atol: Any, rtol: float, span: float,
           native: bool) -> tuple[CvodeSolver, CallbackData | None]:  # fmt: skip
    y0 = lumped.layout.pack(state)
    equations = lumped.equations(controls, state)
    band = lumped.bandwidths()
    callbacks = CallbackData.of(lumped._kernel_data, y0.size, controls.motor_torque, band, state.time)
    solver = CvodeSolver(
        equations, state.time, y0, state.time + span, method="BDF", rtol=rtol, atol=atol,
        jac=lumped.jacobian(controls, state), band=band, into=equations.into,  # type: ignore[attr-defined]  # the compiled kernels' equations
        native=callbacks if native else None,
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


def test_the_benchmark_days_first_200_s_on_c_callbacks_are_scikit_sundaes_to_the_bit() -> None:
    lumped, state, controls, settings = day_plant()
    atol = settings.absolute_tolerance(lumped.layout)
    python = fly(solver(lumped, state, controls, atol, settings.rtol, DAY_SPAN_S, native=False)[0], CONTROL_STEP_S)
    native = fly(solver(lumped, state, controls, atol, settings.rtol, DAY_SPAN_S, native=True)[0], CONTROL_STEP_S)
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
