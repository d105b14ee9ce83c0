"""Generated ``set_parameters`` requests to any node of the package, and what it must answer (the "node
parameters" surface of scripts/fuzz_nodes.py; controller_node's runtime tuning has its own surface).

A request sets one to three parameters: names the node declares (mostly read-only) or does not (an empty
name, a long one, one with a space), values of every parameter type, NOT_SET included. The rules, which rclpy
and the nodes enforce together: a parameter is taken only if the node declares it, it is not read-only, the
value has its type, and it is not ``use_sim_time`` turned off on a node that runs on the simulation's clock;
a taken one reads back as set, a refused one as it was, and no request declares a new parameter.
"""

from __future__ import annotations

import math
import random
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from rcl_interfaces.msg import ParameterType

USE_SIM_TIME = "use_sim_time"
UNDECLARED = ("", " ", "nope", "a..b", "x" * 300, "/use_sim_time", "use_sim_time ", "diagnostics.every.x", "scenario.")
"""Names no node declares."""
VALUES: tuple[tuple[int, Any], ...] = (
    (ParameterType.PARAMETER_NOT_SET, None),
    (ParameterType.PARAMETER_BOOL, True),
    (ParameterType.PARAMETER_BOOL, False),
    *((ParameterType.PARAMETER_INTEGER, value) for value in (0, -1, 1, 500, 65_536, 2**63 - 1, -(2**63))),
    *(
        (ParameterType.PARAMETER_DOUBLE, value)
        for value in (0.0, -1.0, 0.2, 1e308, -1e308, 5e-324, math.nan, math.inf, -math.inf)
    ),
    *((ParameterType.PARAMETER_STRING, value) for value in ("", "x" * 300, "/clock", "lockstep", "true", "a b")),
    (ParameterType.PARAMETER_BYTE_ARRAY, [b"a", b"\x00"]),
    (ParameterType.PARAMETER_BOOL_ARRAY, [True, False]),
    (ParameterType.PARAMETER_INTEGER_ARRAY, [1, -1]),
    (ParameterType.PARAMETER_DOUBLE_ARRAY, [math.nan, 1.0]),
    (ParameterType.PARAMETER_STRING_ARRAY, []),
    (ParameterType.PARAMETER_STRING_ARRAY, ["/clock", "/tether/state"]),
)
"""(ParameterType, value) pairs of every type."""


@dataclass(frozen=True)
class Declared:
    """A parameter as the node describes it."""

    name: str
    type: int
    read_only: bool


@dataclass(frozen=True)
class Change:
    name: str
    type: int
    value: Any

    def text(self) -> str:
        return f"{self.name[:40]!r} = {self.value!r:.40}"


def request(rng: random.Random, declared: Sequence[Declared], other_types: frozenset[str]) -> list[Change]:
    """One to three changes, one per name: mostly of declared parameters, some undeclared; a name of
    ``other_types`` (one whose values of its type another surface judges) only with a value of another type."""
    names = [parameter.name for parameter in declared]
    by_name = {parameter.name: parameter for parameter in declared}
    changes: dict[str, Change] = {}
    for _ in range(rng.randint(1, 3)):
        name = rng.choice(UNDECLARED) if rng.random() < 0.25 else rng.choice([*names, USE_SIM_TIME])
        own = [pair for pair in VALUES if name in by_name and pair[0] == by_name[name].type]
        if name in other_types:
            type_, value = rng.choice([pair for pair in VALUES if pair not in own])
        elif own and rng.random() < 0.4:  # its own type: only read-only-ness or use_sim_time refuses
            type_, value = rng.choice(own)
        else:
            type_, value = rng.choice(VALUES)
        changes[name] = Change(name, type_, value)
    return list(changes.values())


def taken(change: Change, declared: Mapping[str, Declared], simulation_time: bool) -> bool:
    """Whether the node must take ``change`` (else it must refuse it)."""
    parameter = declared.get(change.name)
    if parameter is None or parameter.read_only or parameter.type != change.type:
        return False
    return not (change.name == USE_SIM_TIME and simulation_time and change.value is not True)


def same(a: Any, b: Any) -> bool:
    """Values equal as the parameter services give them back (NaN-safe; arrays compare element by element)."""
    return str(list(a) if isinstance(a, (list, tuple)) or hasattr(a, "tolist") else a) == str(
        list(b) if isinstance(b, (list, tuple)) or hasattr(b, "tolist") else b
    )
