"""The rigid model's entry in the registry (:mod:`tether_ros.core.registry`): its scenario section (the keys
every model shares, nothing of its own), its build, and what the controller node measures of its state.

The plant's numerics (scipy) are imported by the functions that use them: the scenario schema reads this
module, and loading a scenario stays light.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Literal

from tether_ros.core.constants import NANOSECONDS_PER_SECOND
from tether_ros.core.scenario.sections import Tether
from tether_ros.core.spec import ModelSpec

if TYPE_CHECKING:
    from tether_ros.core.physics.model import Configuration
    from tether_ros.core.records.start import StartingMotion
    from tether_ros.core.run.feedback import ControlInputs
    from tether_ros.core.run.plant import Plant


class RigidTether(Tether):
    """A rigid tether (docs/model.md): the shared keys only."""

    model: Literal["rigid"] = "rigid"


def build(section: RigidTether, configuration: Configuration, start: StartingMotion) -> tuple[Plant[Any], Any]:
    """The rigid plant and the state of ``start`` itself."""
    from tether_ros.core.rigid.plant import RigidPlant
    from tether_ros.core.rigid.start import motion_state

    return RigidPlant(configuration), motion_state(start)


def measure(configuration: Configuration, fields: Mapping[str, Any]) -> ControlInputs:
    """The plant's measurement of the state the message's coordinates and rates give."""
    from tether_ros.core.rigid.plant import STATE_FIELDS, RigidPlant
    from tether_ros.core.rigid.state import MotionState

    time = fields["header.stamp.sec"] + fields["header.stamp.nanosec"] / NANOSECONDS_PER_SECOND
    state = MotionState(time=time, **{name: fields[name] for name in STATE_FIELDS})
    return RigidPlant(as_cut(configuration, fields)).control_inputs(state)


SUBSPAN_ROUNDING = 1e-9
"""Relative to the half-length: a sub-span the state reports differs from the configuration's by more only after a
cut (``(l1 - z) + z`` loses a few ulps of l, a cut loses a stretch of tether)."""


def as_cut(configuration: Configuration, fields: Mapping[str, Any]) -> Configuration:
    """``configuration`` with the sub-spans a state reports (``end1_stretched_length = l1 - z``,
    ``end2_stretched_length = z + l2``) when a ``sever`` has shortened one, so that the controller node measures
    the tether that is left; ``configuration`` itself while they agree (to :data:`SUBSPAN_ROUNDING`)."""
    from dataclasses import replace

    z = fields["z"]
    reported = (fields["end1_stretched_length"] + z, fields["end2_stretched_length"] - z)
    known = (configuration.end_coordinate(1), -configuration.end_coordinate(2))
    bound = SUBSPAN_ROUNDING * configuration.half_length
    if all(abs(now - was) <= bound for now, was in zip(reported, known, strict=True)):
        return configuration
    return replace(configuration, subspans=reported)


STEP_WALL_BOUND_S = 0.05
"""s, a control step's wall-time bound: a step takes about 1-3 ms on a loaded machine."""

RIGID = ModelSpec(
    name="rigid", section=RigidTether, build=build, measure=measure, step_wall_bound_s=STEP_WALL_BOUND_S
)
