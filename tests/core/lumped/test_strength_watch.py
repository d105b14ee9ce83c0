"""The strength watch (issue 27's breaking at strength) read from the integrator's vector: its value there equals
its value of the unpacked state to the bit, on both kernels, at random states with slack and just-taut segments,
on an intact tether and on cut ones; the driver evaluates it from the vector (it builds no state at every solver
step) and the peak stress kept for the sweeps' ``peak_stress`` is the same in either form."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from tether_ros.core.lumped.layout import LumpedLayout
from tether_ros.core.lumped.plant import LumpedPlant
from tether_ros.core.lumped.settings import LumpedKernels
from tether_ros.core.lumped.strength import stresses
from tether_ros.core.records.controls import Controls
from tether_ros.core.run.breaking import StrengthPeak, peak_watched
from tether_ros.core.run.build import build_run
from tether_ros.core.run.integrator import StepStatus, advance
from tether_ros.core.run.loop import Run, RunStatus
from tether_ros.core.run.settings import IntegratorSettings
from tether_ros.core.run.triggers import ConditionTrigger, trigger_condition, vector_condition
from tether_ros.core.scenario.schema import parse_scenario, read_yaml

from tests.core.cases import circular_state
from tests.core.lumped.cases import lumped_start
from tests.core.lumped.compiled.states import combinations, make_plant, random_state
from tests.core.lumped.compiled.test_broken import CUTS, cut_plant
from tests.sweep.helpers import REPOSITORY_ROOT

STATES = 6
TIME_S = 12.5
"""s, the states' time (the vector form is given it beside the vector)."""
KERNELS = tuple(LumpedKernels)
SLACK_STRENGTH_PA = 1.0e8
"""Pa, the strength of a state whose segments are all slack (its largest stress is 0)."""
DEMO_FLEXIBLE = REPOSITORY_ROOT / "scenarios" / "demo_flexible.yaml"
DEMO_DURATION_S = 20.0
"""s: its captures at t = 0 and their shock (the line peaks at 0.69 of its fibre's strength in the first 100 s)."""
FIBRE_STRENGTH_PA = 5.8e9
STEP_S = 0.05
"""s, the control step integrated (a small tether's stiff clamps take thousands of DOP853 steps a second)."""


def breaking(lumped: LumpedPlant, strength: float, kernels: LumpedKernels) -> LumpedPlant:
    """``lumped`` with its line breaking at ``strength`` (Pa), computed with ``kernels``."""
    return replace(lumped, settings=replace(lumped.settings, breaking_stress=strength), kernels=kernels)


def watch_of(lumped: LumpedPlant) -> ConditionTrigger:
    watch = lumped.strength_watch()
    assert watch is not None
    return watch


def largest_stress(lumped: LumpedPlant, vector: np.ndarray) -> float:
    """Pa, of the state in ``vector`` as the plant's outputs compute it."""
    sums = lumped.point_sums(lumped.layout.unpack(TIME_S, vector))
    return float(np.max(stresses(lumped.chain, sums.tensions)))


def assert_both_forms_agree(lumped: LumpedPlant, intact: LumpedPlant, seed: list[int]) -> None:
    """At random states bent from ``intact``'s start: the vector form equals the state form to the bit, with the
    strength at the state's own largest stress (its root) and either side of it."""
    rng = np.random.default_rng(seed)
    for _ in range(STATES):
        state, _kinds = random_state(intact, rng)
        vector = lumped.layout.pack(state)
        peak = largest_stress(lumped, vector)
        at = peak if peak > 0.0 else SLACK_STRENGTH_PA  # a cut tether's few segments can all be slack
        for strength in (at, 0.5 * at, 2.0 * at, float(np.nextafter(at, math.inf))):
            plant = breaking(lumped, strength, lumped.kernels)
            watch = watch_of(plant)
            on_vector = vector_condition(watch, plant)
            assert on_vector is not None
            condition, direction = trigger_condition(watch, plant)
            expected = condition(plant.layout.unpack(TIME_S, vector))
            assert on_vector(TIME_S, vector) == expected
            assert direction == 1
        assert watch_of(breaking(lumped, at, lumped.kernels)).condition(state) == (0.0 if peak > 0.0 else -1.0)


@pytest.mark.parametrize("kernels", KERNELS)
@pytest.mark.parametrize(("reaction", "taper", "damping_ratio"), list(combinations()))
def test_the_watch_of_a_vector_is_the_watch_of_its_unpacked_state_exactly(
    reaction: str, taper: str, damping_ratio: float, kernels: LumpedKernels
) -> None:
    intact = make_plant(reaction, taper, damping_ratio)
    assert_both_forms_agree(intact.with_kernels(kernels), intact, [len(reaction), len(taper), int(10 * damping_ratio)])


@pytest.mark.parametrize("kernels", KERNELS)
@pytest.mark.parametrize("cuts", list(CUTS))
@pytest.mark.parametrize(("reaction", "taper", "damping_ratio"), list(combinations())[::3])
def test_the_watch_of_a_vector_is_the_watch_of_its_unpacked_state_exactly_after_a_cut(
    reaction: str, taper: str, damping_ratio: float, cuts: str, kernels: LumpedKernels
) -> None:
    lumped, intact = cut_plant(reaction, taper, damping_ratio, cuts)
    assert lumped.chain.attached_segments != intact.chain.attached_segments
    assert_both_forms_agree(lumped.with_kernels(kernels), intact, [len(cuts), len(reaction), len(taper)])


def test_the_peak_kept_from_the_vector_is_the_peak_kept_from_the_state() -> None:
    intact = make_plant("lvlh", "tapered", 0.3)
    rng = np.random.default_rng(2027)
    lumped = breaking(intact, 1.0, LumpedKernels.COMPILED)
    vectors = [lumped.layout.pack(random_state(intact, rng)[0]) for _ in range(STATES)]
    strength = 1.01 * max(largest_stress(lumped, vector) for vector in vectors)  # never reached: every value kept
    watch = watch_of(breaking(intact, strength, LumpedKernels.COMPILED))
    of_states, of_vectors = StrengthPeak(), StrengthPeak()
    by_state, by_vector = peak_watched(watch, of_states), peak_watched(watch, of_vectors)
    assert by_vector.on_vector is not None
    for number, vector in enumerate(vectors):
        time = TIME_S + number
        assert by_vector.on_vector(time, vector) == by_state.condition(lumped.layout.unpack(time, vector))
    assert (of_vectors.ratio, of_vectors.time) == (of_states.ratio, of_states.time)
    assert of_states.seen
    assert of_states.ratio < 1.0


class _CountedLayout(LumpedLayout):
    """A layout that counts the states it unpacks."""

    unpacked = 0

    def unpack(self, time: float, vector: np.ndarray, held: object = None) -> object:  # type: ignore[override]
        type(self).unpacked += 1
        return super().unpack(time, vector)


@pytest.mark.parametrize("kernels", KERNELS)
def test_the_driver_evaluates_the_watch_on_the_vector_and_unpacks_no_state_at_each_solver_step(
    kernels: LumpedKernels,
) -> None:
    intact = make_plant("inertial", "uniform", 0.0)
    state = lumped_start(intact, circular_state(intact.configuration, psi=0.3, psi_dot=0.01))
    lumped = breaking(intact, 1.0e12, kernels)  # far above any stress: watched at every step, never reached
    counted = _CountedLayout(lumped.layout.segments_per_span, lumped.layout.outrigger)
    object.__setattr__(lumped, "layout", counted)
    _CountedLayout.unpacked = 0
    result = advance(lumped, state, Controls(), STEP_S, settings=IntegratorSettings(), triggers=[watch_of(lumped)])
    assert result.status is StepStatus.COMPLETED
    assert result.steps >= 20
    assert _CountedLayout.unpacked <= 2  # the step's end state, not one a solver step


def _demo_flexible(break_at_strength: bool) -> Run:
    document = read_yaml(DEMO_FLEXIBLE.read_text(encoding="utf-8"), str(DEMO_FLEXIBLE))
    document["duration"] = DEMO_DURATION_S
    if break_at_strength:
        document["tether"].update({"break_at_strength": True, "strength": FIBRE_STRENGTH_PA})
    return Run(build_run(parse_scenario(document, "demo_flexible_short.yaml"), "demo_flexible_short.yaml"))


def test_a_line_that_never_reaches_its_strength_integrates_as_the_same_line_unwatched_to_the_bit() -> None:
    # the watch is armed from t = 0: armed 1 us in, it split the captures' control step and the runs parted there
    unwatched, watched = _demo_flexible(False), _demo_flexible(True)
    while unwatched.status is RunStatus.RUNNING:
        unwatched.advance(Controls())
        watched.advance(Controls())
        assert (watched.status, watched.nfev, watched.solver_steps) == (
            unwatched.status, unwatched.nfev, unwatched.solver_steps,
        )  # fmt: skip
        np.testing.assert_array_equal(
            watched.plant.layout.pack(watched.state), unwatched.plant.layout.pack(unwatched.state)
        )
    assert unwatched.status is RunStatus.COMPLETED
    assert watched.breaks == 0
    assert 0.0 < watched.strength_peak.ratio < 1.0
