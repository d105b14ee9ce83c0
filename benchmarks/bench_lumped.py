"""Benchmark of the lumped-mass tether (issue 13): S4's 24 h spin-up in Dyneema, beside the rigid S4, in one run.

Every run goes through the loop the headless runner uses (``Run.advance`` with the scenario's controller each
control step), without the bag. Printed: simulated seconds per wall second, right-hand-side evaluations, their
cost per segment, and each ratio against the rigid S4 measured in the same run; timings are printed, never
asserted. Each measurement is taken once (a 24 h run is its own average); the machine may be shared.

S4 itself starts from rest, and a string takes a root torque only through its tension times the root
segment's lever (T l / N): a few hundred newtons of gravity-gradient tension against 5 MN m, so the root
segment whips round and the tether winds up behind it within minutes, folding back onto the facility
(docs/validation/report.md, F5 and Fr). The spin-up is therefore timed from a spinning start, 0.01 rad/s (root
tension 13 kN, three times what the torque needs at N = 40), rigid and lumped alike; S4 from rest is flown for
its first FROM_REST_CAP_S (or until the solver gives up) and reported.

Side by side (issue 25): the lumped kernels' cost a call (right-hand side, Jacobian, a control step's outputs),
Python against compiled at N = 10, 20 and 40, the best of KERNEL_REPEATS repeats of KERNEL_CALLS calls; then the
benchmark's day at N = 10 and ``demo_flexible`` (its first DEMO_SPAN_S: the captures, their wave and 1,800 s of
the ringing line, not the throw) flown along each of :data:`PATHS` (today's: the Python kernels), printed as
ratios against today's path with each run's real-time factor and issue 25's goals, each flown once in this run
(``python benchmarks/bench_lumped.py paths`` for this part alone).

C callbacks (issue 25's last goal, ``python benchmarks/bench_lumped.py native``): the day along today's path and
along the lumped default with its CVODE on scikit-sundae's Python callbacks and on the kernels' C callbacks
(``compiled.cvode_callbacks``), with the load average before and after.

Dense against banded (issue 25 item 3, ``python benchmarks/bench_lumped.py banded`` for this part alone): CVODE's
BDF at the lumped default's tolerances with its dense LU and with its band solver, at N = 10, 20, 40 and 100
segments of the same tether (S4's, spinning) over BANDED_SPAN_S each; per integrator step (wall time over the
steps), per Jacobian and factorisation of the Newton matrix (the plant's Jacobian, then LAPACK's getrf of the
dense matrix or gbtrf of its band, the best of KERNEL_REPEATS x NEWTON_CALLS; CVODE's own dense and band LUs
are single-threaded, so run it with ``OPENBLAS_NUM_THREADS=1`` to compare like with like), and each cost per
step's growth against N's.
"""

from __future__ import annotations

import itertools
import os
import sys
import time
import timeit
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, replace
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np
import scipy.linalg
import scipy.sparse
from scipy.linalg import lapack

from tether_ros.core.enumerations import IntegratorMethod
from tether_ros.core.errors import CoreError
from tether_ros.core.lumped.compiled.bound import NATIVE_CVODE_METHODS
from tether_ros.core.lumped.layout import LumpedState
from tether_ros.core.lumped.plant import LumpedPlant
from tether_ros.core.lumped.settings import LumpedKernels
from tether_ros.core.lumped.spec import LUMPED_INTEGRATOR_DEFAULT, segments_given
from tether_ros.core.records.controls import Controls
from tether_ros.core.run.build import build_run
from tether_ros.core.run.control import Controller
from tether_ros.core.run.loop import Run, RunStatus
from tether_ros.core.scenario.schema import Scenario, load_scenario
from tether_ros.validation.materials import DYNEEMA_SK78

S4 = Path(__file__).resolve().parents[1] / "scenarios" / "s4_spinup_elliptic.yaml"
DEMO_FLEXIBLE = S4.with_name("demo_flexible.yaml")
DEMO_SPAN_S = 1_800.0
"""s of demo_flexible flown per path (of its 9,000 s): today's path takes about 100 s for the whole run."""
KERNEL_SEGMENTS = (10, 20, 40)
KERNEL_CALLS = 200
KERNEL_REPEATS = 5


@dataclass(frozen=True)
class LumpedPath:
    """One way of flying a lumped scenario: the kernels, and whether the lumped default integrator replaces the
    scenario's own (the day's scipy BDF at 1e-6; demo_flexible's own DOP853 stays, the default's choice)."""

    label: str
    kernels: LumpedKernels
    default: bool = False
    cvode_bdf: bool = False
    """CVODE's BDF with its band solver at the scenario's own tolerances (today's path's, like for like)."""


PATHS = (
    LumpedPath("today (Python kernels)", LumpedKernels.PYTHON),
    LumpedPath("compiled kernels", LumpedKernels.COMPILED),
    LumpedPath("the lumped default (compiled, LUMPED_INTEGRATOR_DEFAULT)", LumpedKernels.COMPILED, default=True),
    LumpedPath("compiled, CVODE_BDF band at today's tolerances", LumpedKernels.COMPILED, cvode_bdf=True),
)
"""Flown side by side on the day and on demo_flexible; the first is the ratios' baseline (issue 25's today: the
Python kernels under the day's BDF at 1e-6, and under demo_flexible's DOP853)."""
CVODE_AT_OWN_TOLERANCES = {"method": "CVODE_BDF", "linear_solver": "band"}
DAY_S = 86_400.0
SPANS_S = {10: DAY_S, 20: 7_200.0, 40: 3_600.0}
"""Simulated span per segment count: the day at N = 10 (the goal's), shorter spans for 20 and 40 to keep the
benchmark to minutes; each is also timed over its first hour, the span they all share."""
COMMON_SPAN_S = 3_600.0
SPINNING_START_PSI_DOT = 0.0088
"""rad/s, relative to the local vertical: 0.01 rad/s inertial with S4's theta_dot."""
FROM_REST_CAP_S = 1_000.0
LUMPED_INTEGRATOR = {"method": "BDF", "rtol": 1e-6, "atol": 1e-4}
"""BDF with the lumped model's analytic sparse Jacobian: the default root clamps that hold 5 MN m within 1e-3 rad
ring at about 10^4 rad/s against a 625 kg m^2 rotor, too stiff for any explicit method (DOP853 spent 4.5 million
evaluations on 200 s). Chosen by measurement: :data:`COMPARED` below, printed by every run."""
DAMPING_RATIO = 0.3
"""Of each segment's oscillator: the first longitudinal mode then has about 3.5 % at N = 10, a fibre rope's. The
undamped transverse modes otherwise keep every implicit method on steps a fraction of their period."""
COMPARED = (("Radau", 0.0), ("Radau", DAMPING_RATIO), ("BDF", 0.0), ("BDF", DAMPING_RATIO))
"""(method, damping ratio) flown side by side at N = 10 over COMPARED_SPAN_S, all at LUMPED_INTEGRATOR's tolerances."""
COMPARED_SPAN_S = 7_200.0
GOAL_REAL_TIME = 1_000.0
DAY_GOAL_RATIO = 10.0
DAY_GOAL_REAL_TIME = 10_000.0
DEMO_GOAL_RATIO = 20.0
"""Issue 25's goals: the day at 10 times today's path and 10,000 times real time, demo_flexible at 20 times."""

DEFAULT_CANDIDATES: tuple[tuple[IntegratorMethod, float, float], ...] = (
    ("Radau", 1e-6, 1e-4),
    ("BDF", 1e-6, 1e-4),
    ("CVODE_BDF", 1e-6, 1e-4),
    ("CVODE_ADAMS", 1e-6, 1e-4),
    ("CVODE_BDF", 1e-8, 1e-6),
    ("CVODE_BDF", 1e-9, 1e-7),
    ("CVODE_ADAMS", 1e-8, 1e-6),
)
"""(method, rtol, atol): what a lumped scenario without an ``integrator`` section may get. The first is the
default before CVODE (Radau at 1e-6), the next at its tolerances, then CVODE's tighter (cheaper per step, they may
afford it); :data:`~tether_ros.core.lumped.spec.LUMPED_INTEGRATOR_DEFAULT` is the choice."""
WALL_CAP = 1.0
"""A candidate is stopped past this many times the first candidate's wall time on the same case: it cannot be
faster (CVODE's Adams took 3.2 times Radau's over the day's first 2 h, on the stiff default clamps)."""
REFERENCE_INTEGRATORS: dict[str, dict[str, Any]] = {
    "day": {"method": "CVODE_BDF", "rtol": 1e-10, "atol": 1e-8},
    "demo": {"method": "DOP853", "rtol": 1e-10, "atol": 1e-12},
}
"""The reference of each case at rtol 1e-10: the day's stiff default clamps need an implicit method (CVODE's BDF
at 1e-10 agreed with DOP853 at 1e-10 on P1's apogee to 5.7e-8 on the demo's first 300 s); the demo's soft
clamps take its own DOP853."""
DEFAULTS_DEMO_SPAN_S = 900.0
DEFAULTS_DEMO_THROW_AFTER_S = 600.0
"""The defaults' shortened demo_flexible: both captures at 0, both throws at the first end1_down after 600 s."""
ACCEPTED_APOGEE_ERROR = 1e-4
"""Relative: a default meets its tolerance if the thrown payloads' apogees (what the exchange delivers: P2's
3.3 lunar distances to 130 km) are within this of the reference run's, and"""
ACCEPTED_NODE_ERROR = 1e-3
"""of the half-length: the nodes' offsets (the line's shape; 10 m on the demo's 10 km span, the old default's 4 m
inside it) within this. The chord's spin rate is printed, not judged: on an undamped line it follows the tip's
transverse ringing (an error of 1e-3 is 6 m/s of tip velocity, the phase of a few metres of vibration)."""


@dataclass(frozen=True)
class Timing:
    label: str
    segments: int
    """0 for the rigid model."""
    simulated_s: float
    wall_s: float
    nfev: int
    first_hour_wall_s: float | None
    final_spin: float
    outcome: str

    @property
    def real_time(self) -> float:
        return self.simulated_s / self.wall_s

    @property
    def first_hour_real_time(self) -> float | None:
        return None if self.first_hour_wall_s is None else COMMON_SPAN_S / self.first_hour_wall_s

    @property
    def us_per_evaluation(self) -> float:
        return self.wall_s / self.nfev * 1e6


def variant(scenario: Scenario, duration_s: float, segments: int | None, spinning: bool, method: str = "BDF",
            damping_ratio: float = DAMPING_RATIO) -> Scenario:  # fmt: skip
    """S4 for ``duration_s``, lumped with ``segments`` per sub-span in Dyneema (None: rigid), spinning or not."""
    document: dict[str, Any] = scenario.model_dump()
    document["duration"] = duration_s
    if spinning:
        document["initial_state"]["coordinates"]["psi_dot"] = SPINNING_START_PSI_DOT
    if segments is not None:
        lumped = {"model": "lumped", "segments": segments, "youngs_modulus": DYNEEMA_SK78.youngs_modulus,
                  "damping_ratio": damping_ratio}  # fmt: skip
        document["tether"] = {**document["tether"], **lumped}
        document["integrator"] = {**LUMPED_INTEGRATOR, "method": method}
    return Scenario.model_validate(document)


def fly(label: str, scenario: Scenario, segments: int, kernels: LumpedKernels = LumpedKernels.COMPILED) -> Timing:
    """Run ``scenario`` as the headless runner does (without the bag), a lumped tether with ``kernels``; a core
    error ends it and is reported."""
    return flown(label, scenario, segments, kernels)[0]


def flown(label: str, scenario: Scenario, segments: int, kernels: LumpedKernels = LumpedKernels.COMPILED,
          wall_cap_s: float = float("inf")) -> tuple[Timing, Run]:  # fmt: skip
    """:func:`fly`, and the run at its end; stopped (and reported) after ``wall_cap_s`` of wall time."""
    setup = build_run(scenario)
    if isinstance(setup.plant, LumpedPlant):
        setup = replace(setup, plant=setup.plant.with_kernels(kernels))
    run = Run(setup)
    controller = Controller(setup.controller)
    first_hour: float | None = None
    outcome = "completed"
    started = time.perf_counter()
    try:
        while run.status is RunStatus.RUNNING:
            command = controller.command(run.control_inputs(), scenario.control_step)
            report = run.advance(Controls(command.motor_torque, command.axial_force))
            if first_hour is None and report.time_ns >= COMMON_SPAN_S * 1e9:
                first_hour = time.perf_counter() - started
            if time.perf_counter() - started > wall_cap_s:
                outcome = f"stopped at t = {run.state.time:,.0f} s, past its cap of {wall_cap_s:,.0f} s of wall time"
                break
    except CoreError as error:
        outcome = f"failed at t = {run.state.time:,.0f} s: {error}"
    wall = time.perf_counter() - started
    if run.status not in (RunStatus.RUNNING, RunStatus.COMPLETED):
        outcome = run.status.value
    timing = Timing(label, segments, run.state.time, wall, max(run.nfev, 1), first_hour, run.outputs().spin_rate,
                    outcome)  # fmt: skip
    return timing, run


def along(path: LumpedPath, scenario: Scenario, default: dict[str, Any] | None) -> Scenario:
    """``scenario`` with ``default`` as its integrator on a default path (None: the scenario's own), or with
    CVODE's BDF at its own tolerances."""
    if path.cvode_bdf:
        return with_integrator(scenario, {**scenario.integrator.model_dump(), **CVODE_AT_OWN_TOLERANCES})
    if not path.default or default is None:
        return scenario
    return with_integrator(scenario, {**scenario.integrator.model_dump(), **default})


def fly_paths(label: str, scenario: Scenario, segments: int, default: dict[str, Any] | None) -> list[Timing]:
    """``scenario`` flown along each of :data:`PATHS`, in order (``default``: the default path's integrator)."""
    return [fly(f"{label}, {path.label}", along(path, scenario, default), segments, path.kernels) for path in PATHS]


def side_by_side() -> tuple[list[Timing], list[Timing]]:
    """The day and demo_flexible's first DEMO_SPAN_S along each of :data:`PATHS`, their ratios and real-time
    factors printed against issue 25's goals."""
    day = fly_paths("lumped N = 10, spinning start, 24 h", variant(load_scenario(S4), DAY_S, 10, True), 10,
                    LUMPED_INTEGRATOR_DEFAULT)  # fmt: skip
    demo = load_scenario(DEMO_FLEXIBLE)
    flexible = fly_paths(f"demo_flexible, first {DEMO_SPAN_S:g} s",
                         Scenario.model_validate({**demo.model_dump(), "duration": DEMO_SPAN_S}),
                         segments_given(demo.tether) or 10, None)  # fmt: skip
    path_ratios(f"the day (N = 10, today {LUMPED_INTEGRATOR['method']} at 1e-6, damping {DAMPING_RATIO})", day)
    path_ratios(f"demo_flexible (first {DEMO_SPAN_S:g} s of 9,000, its own {demo.integrator.method})", flexible)
    for name, timings, goal in (("the day", day, DAY_GOAL_RATIO), ("demo_flexible", flexible, DEMO_GOAL_RATIO)):
        today = timings[0]
        for path, new in zip(PATHS[1:], timings[1:], strict=True):
            times = new.real_time / today.real_time
            verdict = "met" if times >= goal else "NOT met"
            print(f"goal: {name} at {goal:g}x today's path, {path.label}: {times:.2f}x: {verdict}")
    for path, new_day in zip(PATHS[1:], day[1:], strict=True):
        met = "met" if new_day.real_time >= DAY_GOAL_REAL_TIME else "NOT met"
        print(f"goal: the day at {DAY_GOAL_REAL_TIME:,.0f}x real time (on a quiet core), {path.label}: "
              f"{new_day.real_time:,.0f}x: {met}")  # fmt: skip
    return day, flexible


@contextmanager
def python_callbacks() -> Iterator[None]:
    """CVODE on the compiled kernels through scikit-sundae's Python callbacks (the path before its C callbacks,
    ``compiled.cvode_callbacks``): the methods the kernels run on C callbacks emptied for the while."""
    methods = dict(NATIVE_CVODE_METHODS)
    NATIVE_CVODE_METHODS.clear()
    try:
        yield
    finally:
        NATIVE_CVODE_METHODS.update(methods)


WARM_UP_S = 60.0
"""s of the day flown on each CVODE path before the timings."""


def native_side_by_side() -> None:
    """The day along today's path and the lumped default's, its CVODE on scikit-sundae's Python callbacks and on
    the kernels' C callbacks (issue 25's last goal), with the load; the two CVODE runs' final states compared."""
    print(f"load average before: {' '.join(f'{value:.2f}' for value in os.getloadavg())}")
    day = variant(load_scenario(S4), DAY_S, 10, True)
    default = along(PATHS[2], day, LUMPED_INTEGRATOR_DEFAULT)
    label = "the day (N = 10, 24 h)"
    warm_up = along(PATHS[2], variant(load_scenario(S4), WARM_UP_S, 10, True), LUMPED_INTEGRATOR_DEFAULT)
    with python_callbacks():
        fly("warm-up", warm_up, 10)  # the kernels' cache and SUNDIALS loaded before the timing
    fly("warm-up", warm_up, 10)  # and the C callbacks'
    today = fly(f"{label}, {PATHS[0].label}", day, 10, PATHS[0].kernels)
    with python_callbacks():
        python, python_run = flown(f"{label}, the lumped default, scikit-sundae's Python callbacks", default, 10)
    native, native_run = flown(f"{label}, the lumped default, C callbacks", default, 10)
    for timing in (today, python, native):
        print(f"{timing.label}: {timing.wall_s:,.1f} s wall, {timing.real_time:,.0f}x real time, {timing.nfev:,d} "
              f"evaluations, {ratio(timing.real_time, today.real_time)} today's path; final spin "
              f"{timing.final_spin:.12f} rad/s ({timing.outcome})")  # fmt: skip
    layout = native_run.plant.layout
    same = layout.pack(native_run.state).tobytes() == layout.pack(python_run.state).tobytes()
    print(
        f"C callbacks against Python callbacks: {ratio(native.real_time, python.real_time)}; final states "
        f"{'identical to the bit' if same else 'DIFFERENT'}, evaluations {native.nfev:,d} against {python.nfev:,d}"
    )
    times = native.real_time / today.real_time
    print(
        f"goal: the day at {DAY_GOAL_RATIO:g}x today's path, C callbacks: {times:.2f}x: "
        f"{'met' if times >= DAY_GOAL_RATIO else 'NOT met'}"
    )
    print(f"load average after: {' '.join(f'{value:.2f}' for value in os.getloadavg())}")


BANDED_SEGMENTS = (10, 20, 40, 100)
BANDED_SPAN_S = 60.0
"""s simulated per N and linear solver: the spinning start's first minute (2,200 steps at N = 100)."""
NEWTON_GAMMA_S = 0.01
"""s, the ``gamma`` of the timed Newton matrix ``I - gamma J`` (a step of that order)."""
LINEAR_SOLVERS = ("dense", "band")
NEWTON_CALLS = 10
"""Calls a repeat of the Newton matrix's timing (a dense LU at N = 100 takes tens of milliseconds)."""


def newton_costs(plant: LumpedPlant, state: LumpedState, controls: Controls) -> tuple[float, float]:
    """us a Jacobian and a factorisation of ``I - gamma J``: dense (getrf) and banded (gbtrf of its band)."""
    layout = plant.layout
    vector = layout.pack(state)
    jacobian = plant.jacobian(controls, state)
    lower, upper = plant.bandwidths()
    size = layout.size
    rows = 2 * lower + upper + 1  # gbtrf's storage: the band and ``lower`` more rows for its fill-in

    def dense() -> None:
        matrix = jacobian(0.0, vector)
        full = matrix.toarray() if hasattr(matrix, "toarray") else matrix
        scipy.linalg.lu_factor(np.eye(size) - NEWTON_GAMMA_S * full, check_finite=False)

    def banded() -> None:
        entries = jacobian(0.0, vector)
        coo = entries.tocoo() if hasattr(entries, "tocoo") else scipy.sparse.coo_matrix(entries)
        keep = (coo.row - coo.col <= lower) & (coo.col - coo.row <= upper)
        band = np.zeros((rows, size))
        band[lower + upper + coo.row[keep] - coo.col[keep], coo.col[keep]] = -NEWTON_GAMMA_S * coo.data[keep]
        band[lower + upper] += 1.0
        _, _, info = lapack.dgbtrf(band, lower, upper)
        assert info == 0

    return best_us(dense, NEWTON_CALLS), best_us(banded, NEWTON_CALLS)


def banded_costs(s4: Scenario, write: Callable[[str], None] = print) -> None:
    """Dense against banded (module docstring): a line per N, both solvers side by side, and the growth."""
    threads = os.environ.get("OPENBLAS_NUM_THREADS", "unset")
    write(f"CVODE_BDF dense LU against its band solver, S4 spinning in Dyneema over {BANDED_SPAN_S:g} s, "
          f"{LUMPED_INTEGRATOR_DEFAULT}; J+LU with LAPACK, OPENBLAS_NUM_THREADS={threads}")  # fmt: skip
    write(f"{'N':>4}{'size':>6}{'band':>8}{'steps':>8}{'dense us/step':>15}{'band us/step':>14}{'ratio':>8}"
          f"{'J+LU dense us':>15}{'J+LU band us':>14}{'ratio':>8}{'spin dense':>15}{'spin band':>15}")  # fmt: skip
    per_step: dict[int, float] = {}
    for count in BANDED_SEGMENTS:
        walls: dict[str, float] = {}
        steps: dict[str, int] = {}
        spins: dict[str, float] = {}
        for solver in LINEAR_SOLVERS:
            scenario = variant(s4, BANDED_SPAN_S, count, True, "CVODE_BDF")
            scenario = with_integrator(scenario, {**LUMPED_INTEGRATOR_DEFAULT, "linear_solver": solver})
            if not walls:
                flown("warm-up", scenario, count)  # the kernels' cache and SUNDIALS loaded before the timing
            timing, run = flown(f"N = {count}, {solver}", scenario, count)
            walls[solver], steps[solver], spins[solver] = timing.wall_s, max(run.solver_steps, 1), timing.final_spin
        setup = build_run(variant(s4, BANDED_SPAN_S, count, True, "CVODE_BDF"))
        assert isinstance(setup.plant, LumpedPlant)
        dense_newton, band_newton = newton_costs(setup.plant, setup.plant_state, Controls(s4.controller.motor_torque))
        dense_step, band_step = (walls[solver] / steps[solver] * 1e6 for solver in LINEAR_SOLVERS)
        per_step[count] = band_step
        lower, upper = setup.plant.bandwidths()
        write(f"{count:>4}{setup.plant.layout.size:>6}{f'{lower},{upper}':>8}{steps['band']:>8}{dense_step:>15.0f}"
              f"{band_step:>14.0f}{dense_step / band_step:>7.1f}x{dense_newton:>15.0f}{band_newton:>14.0f}"
              f"{dense_newton / band_newton:>7.1f}x{spins['dense']:>15.10f}{spins['band']:>15.10f}")  # fmt: skip
    base = BANDED_SEGMENTS[0]
    growth = ", ".join(f"N = {count}: {cost / per_step[base]:.2f}x ({count / base:g}x the segments)"
                       for count, cost in per_step.items() if count != base)  # fmt: skip
    worst = max(per_step[count] / per_step[base] / (count / base) for count in per_step)
    verdict = "no worse than linear" if worst <= 1.0 else f"WORSE than linear ({worst:.2f} times)"
    write(f"banded cost per step against N = {base}: {growth}: {verdict}")


def best_us(call: Callable[[], object], calls: int = KERNEL_CALLS) -> float:
    """us a call, the best of KERNEL_REPEATS repeats of ``calls`` calls (after one call: a cold cache compiles)."""
    call()
    return min(timeit.repeat(call, number=calls, repeat=KERNEL_REPEATS)) / calls * 1e6


def kernel_costs(s4: Scenario, write: Callable[[str], None] = print) -> None:
    """us a call of each lumped kernel, Python against compiled, at the spinning start of S4 for each N."""
    header = (f"{'N':>4}{'size':>6}{'RHS py us':>11}{'compiled':>10}{'ratio':>8}{'Jacobian py us':>16}{'compiled':>10}"
              f"{'ratio':>8}{'outputs py us':>15}{'compiled':>10}{'ratio':>8}")  # fmt: skip
    write(header)
    for count in KERNEL_SEGMENTS:
        setup = build_run(variant(s4, DAY_S, count, spinning=True))
        plant, state = setup.plant, setup.plant_state
        assert isinstance(plant, LumpedPlant)
        controls = Controls(s4.controller.motor_torque, 0.0)
        vector = plant.layout.pack(state)
        fresh_states = itertools.cycle([replace(state) for _ in range(KERNEL_CALLS)])
        costs: list[float] = []
        for kernels in (LumpedKernels.PYTHON, LumpedKernels.COMPILED):
            lumped = plant.with_kernels(kernels)
            rhs, jacobian = lumped.equations(controls, state), lumped.jacobian(controls, state)

            def step(lumped: LumpedPlant = lumped, states: Iterator[LumpedState] = fresh_states,
                     controls: Controls = controls) -> None:  # fmt: skip
                # A control step's outputs, of a state not seen before (a plant keeps the last state's sums).
                fresh = next(states)
                lumped.outputs(fresh, controls)
                lumped.shape(fresh)
                lumped.control_inputs(fresh)

            costs += [best_us(partial(rhs, 0.0, vector)), best_us(partial(jacobian, 0.0, vector)), best_us(step)]
        python, compiled = costs[:3], costs[3:]
        cells = "".join(f"{old:>{width}.1f}{new:>10.1f}{old / new:>7.1f}x"
                        for old, new, width in zip(python, compiled, (11, 16, 15), strict=True))  # fmt: skip
        write(f"{count:>4}{vector.size:>6}{cells}")
    write(f"best of {KERNEL_REPEATS} x {KERNEL_CALLS} calls; Jacobian dense up to 128 components, sparse above; "
          "outputs: a control step's TetherState, shape and controller inputs")  # fmt: skip


def path_ratios(name: str, timings: list[Timing], write: Callable[[str], None] = print) -> None:
    """One line per path: its wall time and real-time factor, and its ratio against today's (the first)."""
    today = timings[0]
    for path, timing in zip(PATHS, timings, strict=True):
        write(f"{name}, {path.label}: {timing.wall_s:,.1f} s wall, {timing.real_time:,.0f}x real time, "
              f"{timing.nfev:,d} evaluations, {ratio(timing.real_time, today.real_time)} today's path; final spin "
              f"{timing.final_spin:.9f} rad/s ({timing.outcome})")  # fmt: skip


def with_integrator(scenario: Scenario, integrator: dict[str, Any]) -> Scenario:
    document: dict[str, Any] = scenario.model_dump()
    document["integrator"] = dict(integrator)
    return Scenario.model_validate(document)


def shortened_demo() -> Scenario:
    """demo_flexible over :data:`DEFAULTS_DEMO_SPAN_S`, its throws armed at :data:`DEFAULTS_DEMO_THROW_AFTER_S`."""
    document: dict[str, Any] = load_scenario(DEMO_FLEXIBLE).model_dump()
    document["duration"] = DEFAULTS_DEMO_SPAN_S
    for event in document["events"]:
        if event["kind"] == "release":
            event["time"] = DEFAULTS_DEMO_THROW_AFTER_S
    return Scenario.model_validate(document)


@dataclass(frozen=True)
class Error:
    """A run's end against its case's reference: relative errors, and metres for the nodes' offsets."""

    spin: float
    apogee: float | None
    """The largest over the thrown payloads (None: nothing thrown)."""
    nodes_m: float
    half_length: float
    completed: bool

    def meets(self) -> bool:
        apogee = (self.apogee or 0.0) <= ACCEPTED_APOGEE_ERROR
        return self.completed and apogee and self.nodes_m <= ACCEPTED_NODE_ERROR * self.half_length


def error(run: Run, reference: Run, half_length: float) -> Error:
    layout = run.plant.layout
    offsets = [index for index, name in enumerate(layout.names) if name.endswith(("_dx", "_dy"))]
    difference = layout.pack(run.state)[offsets] - reference.plant.layout.pack(reference.state)[offsets]
    nodes = float(np.max(np.abs(difference)))
    spin = abs(run.outputs().spin_rate / reference.outputs().spin_rate - 1.0)
    apogees = [abs(body.orbit.apogee_radius / thrown.orbit.apogee_radius - 1.0)
               for body, thrown in zip(run.released, reference.released, strict=False)]  # fmt: skip
    completed = run.status is RunStatus.COMPLETED and len(run.released) == len(reference.released)
    return Error(spin, max(apogees) if apogees else None, nodes, half_length, completed)


def compare_defaults(s4: Scenario) -> list[tuple[IntegratorMethod, float, float]]:
    """The candidates for the lumped default on the benchmark's day and the shortened demo, side by side, each
    against its case's reference; prints the table and returns those that meet their tolerance on both, fastest
    first (by the smaller of their two speed ratios to the first candidate's)."""
    cases = {"day": (variant(s4, DAY_S, 10, spinning=True), 10), "demo": (shortened_demo(), 10)}
    print(f"lumped default candidates (method, rtol, atol) against references at rtol 1e-10 ({REFERENCE_INTEGRATORS});"
          f" meets: apogees within {ACCEPTED_APOGEE_ERROR:g} relative, node offsets within {ACCEPTED_NODE_ERROR:g} "
          f"of the half-length")  # fmt: skip
    print(f"{'case':<6}{'method':<24}{'wall s':>9}{'sim s/wall s':>14}{'vs first':>10}{'RHS evals':>11}"
          f"{'spin err':>10}{'apogee err':>12}{'nodes m':>10}{'meets':>7}  outcome")  # fmt: skip
    speed: dict[tuple[IntegratorMethod, float, float], list[float]] = {key: [] for key in DEFAULT_CANDIDATES}
    meeting = set(DEFAULT_CANDIDATES)
    for case, (scenario, segments) in cases.items():
        half_length = scenario.tether.half_length
        reference = flown(f"{case} reference", with_integrator(scenario, REFERENCE_INTEGRATORS[case]), segments)
        rows: list[tuple[str, Timing, Error]] = []
        base: Timing | None = None
        for key in DEFAULT_CANDIDATES:
            method, rtol, atol = key
            cap = float("inf") if base is None else WALL_CAP * base.wall_s
            integrator = {"method": method, "rtol": rtol, "atol": atol}
            timing, run = flown(f"{case} {method}", with_integrator(scenario, integrator), segments,
                                wall_cap_s=cap)  # fmt: skip
            base = base or timing
            found = error(run, reference[1], half_length)
            speed[key].append(timing.real_time / base.real_time)
            if not found.meets():
                meeting.discard(key)
            rows.append((f"{method} {rtol:g}/{atol:g}", timing, found))
        reference_label = f"{REFERENCE_INTEGRATORS[case]['method']} {REFERENCE_INTEGRATORS[case]['rtol']:g} ref"
        rows.append((reference_label, reference[0], error(reference[1], reference[1], half_length)))
        assert base is not None
        for label, timing, found in rows:
            apogee = "-" if found.apogee is None else f"{found.apogee:.2e}"
            print(f"{case:<6}{label:<24}{timing.wall_s:>9.1f}{timing.real_time:>14,.0f}"
                  f"{timing.real_time / base.real_time:>9.2f}x{timing.nfev:>11,d}{found.spin:>10.2e}{apogee:>12}"
                  f"{found.nodes_m:>10.3g}{'yes' if found.meets() else 'no':>7}  {timing.outcome[:100]}")  # fmt: skip
    return sorted(meeting, key=lambda key: -min(speed[key]))


def ratio(value: float | None, reference: float | None) -> str:
    if value is None or reference is None:
        return "-"
    return f"{value / reference:.4f}x"


def report(timings: list[Timing], rigid: Timing, write: Callable[[str], None] = print) -> None:
    write(f"{'run':<44}{'simulated':>11}{'wall s':>9}{'sim s/wall s':>14}{'vs rigid':>11}{'1st hour':>10}"
          f"{'RHS evals':>11}{'us/eval':>9}{'us/eval/N':>11}")  # fmt: skip
    for timing in (rigid, *timings):
        per_segment = f"{timing.us_per_evaluation / timing.segments:.2f}" if timing.segments else "-"
        first = timing.first_hour_real_time
        write(f"{timing.label:<44}{timing.simulated_s:>10,.0f}s{timing.wall_s:>9.1f}{timing.real_time:>14,.0f}"
              f"{ratio(timing.real_time, rigid.real_time):>11}{'-' if first is None else f'{first:,.0f}':>10}"
              f"{timing.nfev:>11,d}{timing.us_per_evaluation:>9.1f}{per_segment:>11}")  # fmt: skip


def main() -> None:
    s4 = load_scenario(S4)
    print(f"S4: tau = {s4.controller.motor_torque:.0e} N m, {s4.actuators.motor_reaction} reaction, Dyneema SK78 "
          f"(E = {DYNEEMA_SK78.youngs_modulus:.3g} Pa, damping ratio {DAMPING_RATIO}); lumped: {LUMPED_INTEGRATOR}; "
          f"rigid: "
          f"{s4.integrator.method} rtol = {s4.integrator.rtol:g}")  # fmt: skip
    kernel_costs(s4)
    banded_costs(s4)
    rigid = fly("rigid, spinning start, 24 h", variant(s4, DAY_S, None, spinning=True), 0)
    day_paths, demo_paths = side_by_side()
    compiled_day = next(timing for path, timing in zip(PATHS, day_paths, strict=True)
                        if path.kernels is LumpedKernels.COMPILED and not path.default)  # fmt: skip
    timings = [compiled_day] + [
        fly(f"lumped N = {count}, spinning start, {span / 3600:g} h", variant(s4, span, count, True), count)
        for count, span in SPANS_S.items() if count != 10
    ]  # fmt: skip
    rest = fly(f"lumped N = 10, S4 from rest, first {FROM_REST_CAP_S:g} s",
               variant(s4, FROM_REST_CAP_S, 10, spinning=False), 10)  # fmt: skip
    compared = [fly(f"N = 10, {method}, damping {damping:g}, {COMPARED_SPAN_S / 3600:g} h",
                    variant(s4, COMPARED_SPAN_S, 10, True, method, damping), 10)
                for method, damping in COMPARED]  # fmt: skip
    report([*day_paths, *demo_paths, *timings[1:], rest, *compared], rigid)
    print("spans: N = 20 and 40 fly shorter spans than the day (SPANS_S); '1st hour' is each run's real-time factor "
          "over its first hour, the span all share")  # fmt: skip
    ten = timings[0]
    goal = "met" if ten.real_time >= GOAL_REAL_TIME else "NOT met"
    print(f"goal: {GOAL_REAL_TIME:,.0f}x real time at N = 10 over the day ({DAY_S / GOAL_REAL_TIME:.0f} s of wall "
          f"time): {ten.real_time:,.0f}x, {ten.wall_s:,.0f} s: {goal}")  # fmt: skip
    hours = {timing.segments: timing.first_hour_wall_s for timing in timings}
    if all(hours.values()):
        base = hours[10]
        growth = ", ".join(f"N = {count}: {wall / base:.2f}x the wall time of N = 10 ({count / 10:g}x the segments)"
                           for count, wall in hours.items() if wall is not None and base is not None)  # fmt: skip
        print(f"cost over the first hour: {growth}")
    print("final spin: " + ", ".join(f"{timing.label.split(',')[0]} {timing.final_spin:.5f} rad/s"
                                      for timing in (rigid, *timings)))  # fmt: skip
    print(f"S4 from rest, lumped N = 10: {rest.outcome}; the chord's spin at its end {rest.final_spin:.5f} rad/s")
    chosen = compare_defaults(s4)
    print(f"lumped default: the candidates that meet their tolerance on both cases, fastest first: {chosen}; "
          f"the default is {LUMPED_INTEGRATOR_DEFAULT}")  # fmt: skip
    fastest = max(compared, key=lambda timing: timing.real_time)
    print(f"integrators at N = 10 over {COMPARED_SPAN_S / 3600:g} h: fastest {fastest.label} "
          f"({fastest.real_time:,.0f}x); "
          f"the day above flies {LUMPED_INTEGRATOR['method']} with damping {DAMPING_RATIO}")  # fmt: skip


if __name__ == "__main__":
    if sys.argv[1:] == ["banded"]:
        banded_costs(load_scenario(S4))
    elif sys.argv[1:] == ["paths"]:
        side_by_side()
    elif sys.argv[1:] == ["native"]:
        native_side_by_side()
    else:
        main()
