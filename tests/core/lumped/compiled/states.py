"""Plants of every reaction mode, taper and damping, and random states with slack and just-taut segments."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from itertools import product

import numpy as np

from tether_ros.core.lumped.layout import LumpedState
from tether_ros.core.lumped.plant import LumpedPlant
from tether_ros.core.physics.model import MotorReaction, Outrigger
from tether_ros.core.physics.tether import TaperedTether

from tests.core.cases import SMALL_TETHER, circular_state, small_config
from tests.core.lumped.cases import lumped_start, plant

TAPERED = TaperedTether(
    half_length=8000.0, material_density=1330.0, strength=7e9, design_tip_speed=1500.0, design_tip_mass=300.0
)
OUTRIGGER = Outrigger(counter_mass=200.0, half_length=30.0, line_density=1.0)
REACTIONS = ("inertial", "lvlh", "outrigger")
TAPERS = ("uniform", "tapered")
DAMPING_RATIOS = (0.0, 0.3)
SEGMENTS = 4


def make_plant(reaction: str, taper: str, damping_ratio: float, segments: int = SEGMENTS) -> LumpedPlant:
    """A small lumped tether with that motor reaction, taper and segment damping (the default clamps)."""
    tether = TAPERED if taper == "tapered" else SMALL_TETHER
    config = small_config(
        tether, reaction=MotorReaction(reaction) if reaction != "outrigger" else MotorReaction.INERTIAL,
        outrigger=OUTRIGGER if reaction == "outrigger" else None, tau_max=5.0e4,
    )  # fmt: skip
    return plant(config, segments=segments, damping_ratio=damping_ratio)


def combinations() -> Iterator[tuple[str, str, float]]:
    """Every (reaction, taper, damping ratio)."""
    yield from product(REACTIONS, TAPERS, DAMPING_RATIOS)


SEGMENT_KINDS: dict[str, Callable[[np.random.Generator], tuple[float, float]]] = {
    # (stretched length over the rest length, length rate in m/s)
    "taut": lambda rng: (1.0 + rng.uniform(1e-4, 2e-2), rng.normal(0.0, 0.5)),
    "slack": lambda rng: (rng.uniform(0.3, 0.999), rng.normal(0.0, 0.5)),
    "just taut, pulling in": lambda rng: (1.0 + 1e-13, -rng.uniform(0.01, 1.0)),
    "just taut, pulling out": lambda rng: (1.0 + 1e-13, rng.uniform(0.01, 1.0)),
    "at the end of a slack interval": lambda rng: (1.0 - 1e-15, rng.uniform(0.01, 1.0)),
}
"""Each segment's condition; the last three sit at the rest length, where the tension law switches."""


def random_state(lumped: LumpedPlant, rng: np.random.Generator) -> tuple[LumpedState, list[str]]:
    """The tether bent at random, each segment of a random kind of :data:`SEGMENT_KINDS` (every kind present
    once N >= 3), the rotor and outrigger turned and moving at random. Returns the state and the kinds."""
    chain = lumped.chain
    start = lumped_start(lumped, circular_state(lumped.configuration, psi=rng.uniform(-1.0, 1.0), psi_dot=0.01))
    count, facility = chain.point_count, chain.facility_index
    names = list(SEGMENT_KINDS)
    kinds = [names[k % len(names)] for k in range(count - 1)]
    rng.shuffle(kinds)
    base = float(np.arctan2(start.offsets[-1, 1], start.offsets[-1, 0]))
    offsets = np.zeros((count, 2))
    rates = np.zeros((count, 2))
    for direction, points in ((1, range(facility + 1, count)), (-1, range(facility - 1, -1, -1))):
        for point in points:
            inner = point - direction
            segment = min(point, inner)
            ratio, length_rate = SEGMENT_KINDS[kinds[segment]](rng)
            angle = base + rng.normal(0.0, 0.15)
            unit = direction * np.array([np.cos(angle), np.sin(angle)])
            offsets[point] = offsets[inner] + ratio * chain.rest_length * unit
            across = np.array([-unit[1], unit[0]])
            rates[point] = rates[inner] + length_rate * unit + rng.normal(0.0, 0.5) * across
    state = LumpedState(
        time=0.0, facility_position=start.facility_position, facility_velocity=start.facility_velocity,
        offsets=offsets, offset_rates=rates, rotor_angle=base + rng.normal(0.0, 0.01),
        rotor_rate=start.rotor_rate + rng.normal(0.0, 0.01),
        outrigger_angle=rng.uniform(-3.0, 3.0) if chain.outrigger is not None else 0.0,
        outrigger_rate=rng.normal(0.0, 0.01) if chain.outrigger is not None else 0.0,
        theta=start.theta, chord_angle=start.chord_angle, motor_work=rng.normal(), dissipated_energy=rng.uniform(),
    )  # fmt: skip
    return state, kinds
