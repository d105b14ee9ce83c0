"""The enumerations' tables agree with the message constants, the core's enums and the solvers."""

from __future__ import annotations

import pytest

from tether_ros.bags.types import project_typestore
from tether_ros.core.control import ControlError, ControllerConfig
from tether_ros.core.enumerations import (
    CONTROLLER_MODES,
    EVENT_KINDS,
    INTEGRATOR_METHODS,
    MOTOR_REACTIONS,
    TRIGGERS,
    VELOCITY_MODES,
)
from tether_ros.core.events import EventKind
from tether_ros.core.integrator import SOLVERS
from tether_ros.core.model import MotorReaction

REQUEST = "tether_msgs/msg/PayloadEventRequest"


def message_constants(type_name: str, prefix: str) -> dict[str, int]:
    """``{name: value}`` of the constants ``PREFIX_NAME`` of a message, names lower-cased without the prefix."""
    constants, _ = project_typestore().fielddefs[type_name]
    return {name.removeprefix(prefix).lower(): int(value) for name, _, value in constants if name.startswith(prefix)}


@pytest.mark.parametrize(
    ("table", "prefix"), [(EVENT_KINDS, "KIND_"), (TRIGGERS, "TRIGGER_"), (VELOCITY_MODES, "VELOCITY_")]
)
def test_each_table_gives_the_message_constants_in_order_of_their_codes(table: tuple[str, ...], prefix: str) -> None:
    assert message_constants(REQUEST, prefix) == {name: code for code, name in enumerate(table)}


def test_the_core_enums_and_the_solvers_follow_the_tables() -> None:
    assert [(kind.name.lower(), kind.value) for kind in EventKind] == [(n, c) for c, n in enumerate(EVENT_KINDS)]
    assert tuple(reaction.value for reaction in MotorReaction) == MOTOR_REACTIONS
    assert tuple(SOLVERS) == INTEGRATOR_METHODS


def test_a_controller_knows_the_modes_of_the_table_and_no_other() -> None:
    for mode in CONTROLLER_MODES:
        if mode != "spin_rate":  # it needs its gains
            ControllerConfig(modes=(mode,))
    with pytest.raises(ControlError, match="unknown mode"):
        ControllerConfig(modes=("cruise_control",))
