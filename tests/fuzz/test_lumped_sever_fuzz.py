"""Generated cuts of the lumped tether (issue 27): any end, any ``at`` in [0, 1), one end or both, a second cut of
what is left, on bent states with slack and just-taut segments of every reaction, taper and damping. Both momenta
of all pieces are kept and the energy drops by what the report says the broken segments held, the compiled and
Python kernels agree on the cut tether, and a cut the model cannot make is refused by name, never a traceback."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from tether_ros.core.errors import EventRefusedError
from tether_ros.core.lumped.compiled import CompiledEquations, kernel_data
from tether_ros.core.lumped.forces import LumpedEquations
from tether_ros.core.lumped.kinematics import linear_momentum
from tether_ros.core.lumped.layout import LumpedState
from tether_ros.core.lumped.pieces import free_chain_sums
from tether_ros.core.lumped.plant import LumpedPlant
from tether_ros.core.physics.event_specs import Sever
from tether_ros.core.records.controls import Controls

from tests.core.lumped.compiled.states import combinations, make_plant, random_state
from tests.core.lumped.compiled.test_kernels import failing, vector_errors
from tests.fuzz.profiles import examples

ROUNDING = 1e-12
"""Of a momentum or of the energy scale: the same points summed in other groups (a little above the hand-checked
1e-13 of tests/core/lumped/test_sever.py: generated states are harsher)."""
fractions = st.floats(min_value=0.0, max_value=1.0, exclude_max=True, allow_nan=False)
cuts = st.lists(st.tuples(st.sampled_from([1, 2]), fractions), min_size=1, max_size=2, unique_by=lambda cut: cut[0])


def pieces(plant: LumpedPlant, state: LumpedState) -> tuple[np.ndarray, float, float, float]:
    """Linear and angular momentum and energy of all pieces, and the energy's scale ``|T| + |V|``."""
    chains = free_chain_sums(plant.chain, state)
    linear = linear_momentum(plant.chain, state) + sum(piece.mass * piece.com_velocity for piece in chains)
    angular = plant.angular_momentum(state) + sum(piece.angular_momentum for piece in chains)
    kinetic, potential = plant.kinetic_energy(state), plant.potential_energy(state)
    energy = kinetic + potential + sum(piece.energy for piece in chains)
    return linear, angular, energy, abs(kinetic) + abs(potential)


def kept(plant: LumpedPlant, state: LumpedState, severs: list[Sever]) -> LumpedPlant:
    outcome = plant.apply(state, severs, "cut")
    later = outcome.plant
    assert isinstance(later, LumpedPlant)
    linear, angular, energy, scale = pieces(plant, state)
    linear_after, angular_after, energy_after, _ = pieces(later, outcome.state)
    assert np.linalg.norm(linear_after - linear) <= ROUNDING * np.linalg.norm(linear)
    assert abs(angular_after - angular) <= ROUNDING * abs(angular)
    lost = outcome.report.energy_dissipated
    assert lost >= 0.0
    assert abs(energy_after - (energy - lost)) <= ROUNDING * scale
    assert len(outcome.released) == len(severs)
    assert all(body.mass > 0.0 and body.length > 0.0 for body in outcome.released)
    vector = later.layout.pack(outcome.state)
    controls = Controls(motor_torque=1.0e4)
    python = LumpedEquations(later.chain, later.layout, controls)(0.0, vector)
    compiled = CompiledEquations(kernel_data(later.chain, later.layout), controls)(0.0, vector)
    assert failing(vector_errors(later, vector, python, compiled)) == {}
    return later


COMBINATIONS = list(combinations())


@examples(20)
@given(st.sampled_from(COMBINATIONS), st.integers(0, 2**32 - 1), cuts, fractions)
def test_a_generated_lumped_cut_keeps_the_momenta_and_loses_what_it_reports_or_is_refused_by_name(
    combination: tuple[str, str, float], seed: int, chosen: list[tuple[int, float]], again: float
) -> None:
    plant = make_plant(*combination)
    state, _kinds = random_state(plant, np.random.default_rng(seed))
    severs = [Sever(end, at) for end, at in chosen]
    count = plant.chain.segments_per_span
    if len(severs) == 2 and all(math.floor(sever.at * count) == 0 for sever in severs):  # both root segments
        with pytest.raises(EventRefusedError, match="the cuts leave no tether"):
            kept(plant, state, severs)
        return
    later = kept(plant, state, severs)
    end = severs[0].end
    facility, tips = later.chain.facility_index, later.chain.tip_indices
    left = abs(tips[end] - facility)
    if left == 0:  # its root segment broke: nothing is left to cut there
        with pytest.raises(EventRefusedError, match=f"end {end}'s sub-span was cut at its root"):
            later.apply(state, [Sever(end, again)], "again")
    elif tips[3 - end] == facility and math.floor(again * left) == 0:  # the last root: no tether would be left
        with pytest.raises(EventRefusedError, match="the cuts leave no tether"):
            later.apply(state, [Sever(end, again)], "again")
    else:
        kept(later, state, [Sever(end, again)])
