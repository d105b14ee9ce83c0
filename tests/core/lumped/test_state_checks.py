"""A lumped state refuses a non-finite value, naming the field, whichever field it is in."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from tether_ros.core.errors import StateValueError
from tether_ros.core.lumped.layout import LumpedState

from tests.core.cases import circular_state, small_config
from tests.core.lumped.cases import lumped_start, plant

SCALARS = ("time", "rotor_angle", "rotor_rate", "outrigger_angle", "outrigger_rate", "theta", "chord_angle",
           "motor_work", "axial_work", "dissipated_energy")  # fmt: skip
ARRAYS = ("facility_position", "facility_velocity", "offsets", "offset_rates")


def _state() -> LumpedState:
    lumped = plant(small_config())
    return lumped_start(lumped, circular_state(lumped.configuration))


def test_the_fields_checked_are_every_field_of_the_state() -> None:
    assert {item.name for item in dataclasses.fields(LumpedState)} == set(SCALARS) | set(ARRAYS)


@pytest.mark.parametrize("bad", [float("nan"), float("inf")])
@pytest.mark.parametrize("name", SCALARS + ARRAYS)
def test_a_non_finite_value_is_refused_naming_its_field(name: str, bad: float) -> None:
    state = _state()
    value = getattr(state, name)
    if isinstance(value, np.ndarray):
        value = value.copy()
        value.flat[-1] = bad
    else:
        value = bad
    with pytest.raises(StateValueError, match=f"state.{name}"):
        dataclasses.replace(state, **{name: value})

