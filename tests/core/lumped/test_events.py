"""docs/flexible.md section 3: events act on the tip node alone (their momenta and energy, every model's: the
conformance suite, tests/models)."""

from __future__ import annotations

import numpy as np
import pytest

from tether_ros.core.lumped.layout import LumpedState
from tether_ros.core.lumped.plant import LumpedPlant
from tether_ros.core.physics.event_specs import Capture, Release
from tether_ros.core.physics.velocities import IdealCapture, RelativeVelocity

from tests.core.cases import circular_state, small_config
from tests.core.lumped.cases import lumped_start, plant

PAYLOAD_KG = 80.0


def _spinning() -> tuple[LumpedPlant, LumpedState]:
    """End 1 without a payload (equipment 30 kg), end 2 with 100 kg; psi = 0.7, psi' = 5e-3 rad/s."""
    config = small_config(end_masses=(0.0, 100.0))
    config = config.__class__(config.model, config.end1.__class__(30.0, 0.0, 0.0), config.end2)
    lumped = plant(config)
    return lumped, lumped_start(lumped, circular_state(config, psi=0.7, psi_dot=5e-3))


def test_an_ideal_capture_adds_mass_at_the_tip_without_an_impulse_or_dissipation() -> None:
    lumped, state = _spinning()
    outcome = lumped.apply(state, [Capture(1, PAYLOAD_KG, IdealCapture())])
    assert outcome.report.energy_dissipated == 0.0
    assert np.array_equal(outcome.state.offset_rates, state.offset_rates)
    tip = lumped.chain.tip_indices[1]
    captured = outcome.plant
    assert isinstance(captured, LumpedPlant)
    assert captured.chain.point_masses[tip] == pytest.approx(lumped.chain.point_masses[tip] + PAYLOAD_KG, rel=1e-14)


def test_a_capture_moves_only_the_tip_node() -> None:
    lumped, state = _spinning()
    outcome = lumped.apply(state, [Capture(1, PAYLOAD_KG, RelativeVelocity((0.0, 5.0)))])
    changed = np.flatnonzero(np.any(outcome.state.offset_rates != state.offset_rates, axis=1))
    assert changed.tolist() == [lumped.chain.tip_indices[1]]
    tip_mass = float(lumped.chain.point_masses[lumped.chain.tip_indices[1]])
    jump = outcome.state.offset_rates[changed[0]] - state.offset_rates[changed[0]]
    assert np.allclose(jump, PAYLOAD_KG / (tip_mass + PAYLOAD_KG) * np.array([0.0, 5.0]), rtol=1e-12, atol=0.0)


@pytest.mark.parametrize("ends", [(2,), (1, 2)])
def test_a_separation_velocity_pushes_the_tip_node_alone_back(ends: tuple[int, ...]) -> None:
    """Issue 23: the departing body got its push and the tether none; the reaction is on the tip node alone
    (both momenta with the bodies: the conformance suite, tests/models)."""
    lumped, state = _spinning()
    pushes = {1: np.array([1.5, -0.5]), 2: np.array([-2.0, 3.0])}
    releases = [Release(end, mass=20.0, separation_velocity=(float(pushes[end][0]), float(pushes[end][1])))
                for end in ends]  # fmt: skip
    outcome = lumped.apply(state, releases, "throw")
    after = outcome.plant
    assert isinstance(after, LumpedPlant)
    for body in outcome.released:
        tip = lumped.chain.tip_indices[body.end]
        np.testing.assert_allclose(body.velocity, lumped.end(state, body.end)[1] + pushes[body.end], rtol=1e-14)
        recoil = outcome.state.offset_rates[tip] - state.offset_rates[tip]
        np.testing.assert_allclose(recoil, -body.mass * pushes[body.end] / after.chain.point_masses[tip], rtol=1e-12)
    moved = np.flatnonzero(np.any(outcome.state.offset_rates != state.offset_rates, axis=1))
    assert sorted(moved.tolist()) == sorted(lumped.chain.tip_indices[end] for end in ends)
    assert np.array_equal(outcome.state.offsets, state.offsets)


def test_a_whole_release_leaves_the_tip_node_with_the_equipment_or_the_last_half_segment() -> None:
    lumped, state = _spinning()
    released = lumped.apply(state, [Release(1, fraction=None, mass=30.0)]).plant
    assert isinstance(released, LumpedPlant)
    tip_one, tip_two = lumped.chain.tip_indices[1], lumped.chain.tip_indices[2]
    half_segment = 0.5 * float(lumped.chain.segment_masses[-1])
    assert released.chain.point_masses[tip_one] == pytest.approx(half_segment, rel=1e-12)
    payload_off = lumped.apply(state, [Release(2, fraction=1.0)]).plant
    assert isinstance(payload_off, LumpedPlant)
    assert payload_off.chain.point_masses[tip_two] == pytest.approx(half_segment, rel=1e-12)
