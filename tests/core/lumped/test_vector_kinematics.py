"""The triggers' kinematics read from the integrator's vector equal the unpacked state's, to the bit."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from tether_ros.core.run.triggers import AlignmentTrigger, PerigeeTrigger, trigger_condition, vector_condition

from tests.core.lumped.compiled.states import combinations, make_plant, random_state

TURNS = (-3.0, 0.0, 7.0, 1234.0)
"""Whole turns added to the integrated angles: the branches the vector's reading must keep."""
TRIGGERS = (AlignmentTrigger(end1_up=True), AlignmentTrigger(end1_up=False), PerigeeTrigger())


@pytest.mark.parametrize("segments", [1, 4, 9])
def test_the_tether_angle_and_centre_of_mass_of_a_vector_are_the_unpacked_states_exactly(segments: int) -> None:
    for reaction, taper, damping in combinations():
        lumped = make_plant(reaction, taper, damping, segments)
        state, _ = random_state(lumped, np.random.default_rng(segments))
        for turns in TURNS:
            turned = replace(state, theta=state.theta + 2.0 * np.pi * turns,
                             chord_angle=state.chord_angle + 2.0 * np.pi * turns)  # fmt: skip
            vector = lumped.layout.pack(turned)
            unpacked = lumped.layout.unpack(turned.time, vector)
            assert lumped.tether_angle_of(vector) == lumped.tether_angle(unpacked)
            for read, expected in zip(lumped.com_of(vector), lumped.com(unpacked), strict=True):
                np.testing.assert_array_equal(read, expected)


def test_every_kinematic_trigger_reads_from_the_vector_what_it_reads_from_the_state() -> None:
    lumped = make_plant("outrigger", "tapered", 0.3, 5)
    rng = np.random.default_rng(25)
    for _ in range(20):
        state, _ = random_state(lumped, rng)
        vector = lumped.layout.pack(state)
        for trigger in TRIGGERS:
            on_vector = vector_condition(trigger, lumped)
            assert on_vector is not None
            condition, _ = trigger_condition(trigger, lumped)
            assert on_vector(state.time, vector) == condition(lumped.layout.unpack(state.time, vector))
