"""Conditions that stop a step at an exact instant, located by root finding (physics.md section 7.4).

A trigger other than :class:`TimeTrigger` is armed strictly after its ``after`` time (by
``ARMING_DELAY_S``), so a trigger created at the instant of its own condition waits for the next one.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from tether_ros.core.checks import require_finite
from tether_ros.core.constants import NANOSECONDS_PER_SECOND
from tether_ros.core.errors import ParameterError
from tether_ros.core.records.arrays import FloatArray
from tether_ros.core.run.plant import Plant, VectorKinematicsPlant, Vectors

ARMING_DELAY_S = 1e-6
"""s; far below any orbital or spin time scale, far above the rounding of an event root."""


GRID_LIMIT_NS = 2**63
"""ns; a time whose nanoseconds reach this is beyond any stamp (int64), and is left off the grid."""


def on_the_step_grid(time: float) -> float:
    """s, ``time`` rounded to the whole nanosecond, in the arithmetic of the steps' boundaries.

    A boundary is ``k * control_step_ns / 1e9`` (:meth:`~tether_ros.core.run.loop.Run.step_end_ns`); a time given
    as ``k * control_step`` in floating point may lie an ulp past it (``29 * 0.2`` is 5.800000000000001) and
    would wait for the next step. A time with at most nine decimals is its own nearest nanosecond.
    """
    nanoseconds = time * NANOSECONDS_PER_SECOND
    if not abs(nanoseconds) < GRID_LIMIT_NS:
        return time
    return round(nanoseconds) / NANOSECONDS_PER_SECOND


@dataclass(frozen=True)
class TimeTrigger:
    """At simulation time ``time`` (immediately if it has passed), kept on the steps' nanosecond grid."""

    time: float

    def __post_init__(self) -> None:
        require_finite("trigger.time", self.time, ParameterError)
        object.__setattr__(self, "time", on_the_step_grid(self.time))


@dataclass(frozen=True)
class PerigeeTrigger:
    """At the next perigee of the centre of mass after ``after``: ``r . v`` rising through zero."""

    after: float = 0.0

    def __post_init__(self) -> None:
        require_finite("trigger.after", self.after, ParameterError)


@dataclass(frozen=True)
class AlignmentTrigger:
    """At the next alignment with the local vertical after ``after``, end 1 up or end 1 down."""

    end1_up: bool
    after: float = 0.0

    def __post_init__(self) -> None:
        require_finite("trigger.after", self.after, ParameterError)


StateCondition = Callable[[Any], float]
VectorCondition = Callable[[float, FloatArray], float]
"""Of the time and the integrator's vector (the plant's layout), as the driver evaluates a trigger."""


@dataclass(frozen=True)
class ConditionTrigger:
    """When ``condition(state)`` crosses zero in ``direction`` (+1 rising, -1 falling, 0 either)."""

    condition: Callable[[Any], float]
    """Of the plant's state."""
    direction: int = 0
    after: float = 0.0
    on_vector: VectorCondition | None = None
    """The same function of the time and the integrator's vector (the plant's layout), equal to ``condition`` of
    the state ``layout.unpack`` builds from them to the bit: the driver then builds no state at every solver step
    (:func:`vector_condition`); None, it does."""

    def __post_init__(self) -> None:
        require_finite("trigger.after", self.after, ParameterError)
        if self.direction not in (-1, 0, 1):
            raise ParameterError("trigger.direction", self.direction, "must be -1, 0 or +1")


Trigger = TimeTrigger | PerigeeTrigger | AlignmentTrigger | ConditionTrigger
RootTrigger = PerigeeTrigger | AlignmentTrigger | ConditionTrigger


def first_triggers(triggers: Sequence[Trigger]) -> list[Trigger]:
    """Of ``triggers``, those that can fire before all the others of their condition, in their order.

    Triggers of one condition fire in the order of their ``after`` (their ``time``): the first perigee after
    ``a`` is never later than the first after ``b > a``. So only the earliest of each (the first given on a
    tie) is watched, and a run with a thousand pending perigee triggers evaluates one condition, not a thousand,
    at every solver step; a :class:`ConditionTrigger`'s condition is its own, so each is watched.
    """
    first: dict[object, Trigger] = {}
    for trigger in triggers:
        if isinstance(trigger, ConditionTrigger):
            first[id(trigger)] = trigger
            continue
        condition = (type(trigger), trigger.end1_up if isinstance(trigger, AlignmentTrigger) else None)
        held = first.get(condition)
        if held is None or _start(trigger) < _start(held):
            first[condition] = trigger
    chosen = {id(trigger) for trigger in first.values()}
    return [trigger for trigger in triggers if id(trigger) in chosen]


def _start(trigger: Trigger) -> float:
    """s, from when a trigger of a condition shared with others may fire (its time, or its ``after``)."""
    return trigger.time if isinstance(trigger, TimeTrigger) else trigger.after


def arming_time(trigger: RootTrigger) -> float:
    """s, from when roots of this trigger count."""
    return trigger.after + ARMING_DELAY_S


def trigger_condition(trigger: RootTrigger, plant: Plant[Any]) -> tuple[StateCondition, int]:
    """The function of the plant's state whose root is the trigger, and the crossing direction that counts."""
    if isinstance(trigger, ConditionTrigger):
        return trigger.condition, trigger.direction
    return _kinematic_condition(trigger, plant.tether_angle, plant.com)


def vector_condition(trigger: RootTrigger, plant: Plant[Any]) -> VectorCondition | None:
    """:func:`trigger_condition`'s function read from the time and the integrator's vector, equal to it to the bit;
    None for a :class:`ConditionTrigger` without its :attr:`~ConditionTrigger.on_vector` or a kinematic trigger on
    a plant that reads no kinematics from its vector (:class:`~tether_ros.core.run.plant.VectorKinematicsPlant`)."""
    if isinstance(trigger, ConditionTrigger):
        return trigger.on_vector
    if not isinstance(plant, VectorKinematicsPlant):
        return None
    condition, _ = _kinematic_condition(trigger, plant.tether_angle_of, plant.com_of)
    return lambda _time, vector: condition(vector)


def _kinematic_condition(
    trigger: PerigeeTrigger | AlignmentTrigger, tether_angle: Callable[[Any], float], com: Callable[[Any], Vectors]
) -> tuple[Callable[[Any], float], int]:
    """A perigee's or an alignment's condition on what ``tether_angle`` and ``com`` read (a state or a vector)."""
    if isinstance(trigger, PerigeeTrigger):
        return (lambda state: _radial_rate(com(state))), 1
    # sin(psi/2) vanishes exactly at psi = 2k pi (end 1 up), cos(psi/2) at psi = (2k+1) pi.
    if trigger.end1_up:
        return (lambda state: math.sin(0.5 * tether_angle(state))), 0
    return (lambda state: math.cos(0.5 * tether_angle(state))), 0


def _radial_rate(com: Vectors) -> float:
    """m^2/s, ``r_com . v_com``: zero at a perigee or apogee of the centre of mass."""
    position, velocity = com
    return float(position @ velocity)
