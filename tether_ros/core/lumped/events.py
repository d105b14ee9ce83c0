"""Payload events on a lumped tether (docs/flexible.md section 3): at the tip node only (a cut: ``sever.py``).

A capture is perfectly plastic between the tip node and the payload, ``m+ v+ = m- v- + m_p v_p``; the rest
of the tether learns of it through the tension wave. It conserves linear and angular momentum exactly (one
point), and dissipates ``m- m_p |v_p - v-|^2 / (2 (m- + m_p))`` >= 0, a sum of squares. A loss or release
takes mass off the tip node, which keeps its position; the departing mass leaves with its velocity, so
nothing is dissipated, plus its separation velocity ``v_s``: an impulse ``m_d v_s`` between the body and
the tip node, which recoils by ``-m_d v_s / m+`` (``m+`` its mass after), so that momentum is conserved.
A whole release leaves the tip node with the capture equipment, or with the last segment's half-mass when
there is none.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Any, Protocol

import numpy as np

from tether_ros.core.errors import EventRefusedError
from tether_ros.core.lumped.chain import Chain, Cut
from tether_ros.core.lumped.kinematics import chord, com_vectors, end_vectors
from tether_ros.core.lumped.layout import LumpedState
from tether_ros.core.lumped.sever import check_end_joined, sever_outcome
from tether_ros.core.physics.event_specs import (
    Capture,
    EventKind,
    Release,
    Sever,
    carrying,
    check_distinct_ends,
    lighter,
)
from tether_ros.core.physics.model import Configuration
from tether_ros.core.physics.released import ReleasedBody
from tether_ros.core.physics.velocities import payload_velocity_at
from tether_ros.core.records.reports import EventReport, EventSide, report_event
from tether_ros.core.run.plant import Outcome, Plant


class EventPlant(Plant[LumpedState], Protocol):
    """What an event takes of the lumped plant (``plant.LumpedPlant``, which imports this module): its chain and
    bodies, and the plant again on the bodies after the event."""

    @property
    def chain(self) -> Chain: ...

    @property
    def configuration(self) -> Configuration: ...

    def after(self, configuration: Configuration) -> EventPlant: ...

    def severed(self, configuration: Configuration, cut: Cut) -> EventPlant:
        """The plant on ``configuration`` with ``cut``'s segment broken too (``sever.py``)."""
        ...


@dataclass(frozen=True)
class LumpedEventOutcome:
    """The configuration and state after an event, its report, and any bodies that left."""

    configuration: Configuration
    state: LumpedState
    report: EventReport
    released: tuple[ReleasedBody, ...] = ()


def event_report(
    event_id: str,
    kind: EventKind,
    ends: Sequence[int],
    before: tuple[Chain, Configuration, LumpedState],
    after: tuple[Chain, Configuration, LumpedState],
    dissipated: float,
    released_ids: Sequence[str] = (),
) -> EventReport:
    """The rigid model's report, with the spin rate read from the chord to end 1's tip node."""
    state = before[2]
    sides = tuple(
        EventSide(config, chord(chain, side_state).spin_rate, com_vectors(chain, side_state))
        for chain, config, side_state in (before, after)
    )
    return report_event(
        event_id,
        kind,
        ends,
        state.time,
        (sides[0], sides[1]),
        (state.facility_position, state.facility_velocity),
        dissipated,
        released_ids,
    )


def orbit_sense(state: LumpedState) -> float:
    """+1 where the facility orbits counter-clockwise (its polar rate is positive), else -1."""
    (x, y), (vx, vy) = state.facility_position.tolist(), state.facility_velocity.tolist()
    return math.copysign(1.0, x * vy - y * vx)


def apply_captures(
    chain: Chain, configuration: Configuration, state: LumpedState, captures: Sequence[Capture]
) -> tuple[Configuration, LumpedState, float]:
    """The configuration with the payloads on, the state after the plastic impacts, and the energy dissipated."""
    check_distinct_ends([capture.end for capture in captures])
    bodies = {1: configuration.end1, 2: configuration.end2}
    rates = state.offset_rates.copy()
    sense = orbit_sense(state)
    dissipated = 0.0
    for capture in captures:
        check_end_joined(chain, capture.end)
        bodies[capture.end] = carrying(bodies[capture.end], capture)
        position, velocity = end_vectors(chain, state, capture.end)
        arriving = payload_velocity_at(capture.velocity, position, velocity, state.facility_velocity, sense, chain.mu)
        tip = chain.tip_indices[capture.end]
        tip_mass = float(chain.point_masses[tip])
        total = tip_mass + capture.mass
        relative = arriving - velocity
        rates[tip] += capture.mass / total * relative
        dissipated += 0.5 * tip_mass * capture.mass / total * float(relative @ relative)
    captured = replace(configuration, end1=bodies[1], end2=bodies[2])
    return captured, replace(state, offset_rates=rates), dissipated


def apply_releases(
    chain: Chain, configuration: Configuration, state: LumpedState, releases: Sequence[Release], event_id: str = ""
) -> tuple[Configuration, LumpedState, tuple[ReleasedBody, ...]]:
    """The configuration without the departing masses, the state after the separations' recoil (``state``
    itself without one) and the bodies that left."""
    check_distinct_ends([release.end for release in releases])
    if len({release.kind for release in releases}) != 1:
        raise EventRefusedError("kind", "one group mixes losses and releases")
    bodies = {1: configuration.end1, 2: configuration.end2}
    departing = []
    rates = state.offset_rates
    for release in releases:
        check_end_joined(chain, release.end)
        body = bodies[release.end]
        removed = release.removed_mass(body)
        position, velocity = end_vectors(chain, state, release.end)
        push = np.array(release.separation_velocity, dtype=np.float64)
        departing.append(
            ReleasedBody(
                id=f"{event_id or 'body'}.end{release.end}",
                end=release.end,
                mass=removed,
                release_time=state.time,
                position=position,
                velocity=velocity + push,
                mu=chain.mu,
            )
        )
        bodies[release.end] = lighter(body, removed)
        if push.any():
            tip = chain.tip_indices[release.end]
            rates = rates.copy() if rates is state.offset_rates else rates
            rates[tip] -= removed / (float(chain.point_masses[tip]) - removed) * push
    after = state if rates is state.offset_rates else replace(state, offset_rates=rates)
    return replace(configuration, end1=bodies[1], end2=bodies[2]), after, tuple(departing)


def capture_outcome(
    plant: EventPlant, state: LumpedState, captures: Sequence[Capture], event_id: str = ""
) -> Outcome[LumpedState]:
    """The plant, the state and the report after ``captures`` (:func:`apply_captures`)."""
    configuration, after, dissipated = apply_captures(plant.chain, plant.configuration, state, captures)
    later = plant.after(configuration)
    report = event_report(
        event_id,
        EventKind.CAPTURE,
        [capture.end for capture in captures],
        (plant.chain, plant.configuration, state),
        (later.chain, configuration, after),
        dissipated,
    )
    return Outcome(later, after, report)


def release_outcome(
    plant: EventPlant, state: LumpedState, releases: Sequence[Release], event_id: str = ""
) -> Outcome[LumpedState]:
    """The plant, the state, the report and the departing bodies after ``releases`` (:func:`apply_releases`)."""
    configuration, after, departing = apply_releases(plant.chain, plant.configuration, state, releases, event_id)
    later = plant.after(configuration)
    report = event_report(
        event_id,
        releases[0].kind,
        [release.end for release in releases],
        (plant.chain, plant.configuration, state),
        (later.chain, configuration, after),
        0.0,
        [body.id for body in departing],
    )
    return Outcome(later, after, report, departing)


LUMPED_EVENTS: dict[type, Callable[[EventPlant, LumpedState, Sequence[Any], str], Outcome[LumpedState]]] = {
    Capture: capture_outcome,
    Release: release_outcome,
    Sever: sever_outcome,
}
"""The lumped model's impulse for each typed event it applies (``LumpedPlant.apply``), by its class."""
