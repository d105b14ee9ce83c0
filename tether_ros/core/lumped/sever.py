"""A cut of the lumped tether (``kind: sever``, docs/flexible.md section 3): one segment breaks for good.

``at`` places the cut along the end's sub-span as it is now (0 at the root, 1 at the tip: the rigid model's rule,
:class:`~tether_ros.core.physics.event_specs.Sever`): the sub-span's ``n`` segments that are still joined to the
facility, and the ``floor(at n)``-th of them from the root breaks. Nothing else changes at the cut: the points
keep their positions, velocities and masses (half the broken segment's with each of its points), the state
layout and the Jacobian's band stay, and the broken segment's stiffness and damping are 0 from then on
(``Chain.of`` with the plant's ``cuts``). The points outboard of it and the end body fly on as a free chain
(:mod:`~tether_ros.core.lumped.pieces`); a root segment's break lets go of its clamp too. So both momenta of all
pieces are what they were, to rounding, and the energy changes by exactly what the broken segment (and a
released clamp) held: the event report's ``energy_dissipated``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace
from typing import TYPE_CHECKING

from tether_ros.core.errors import EventRefusedError
from tether_ros.core.lumped.chain import Chain, Cut
from tether_ros.core.lumped.clamp import clamp
from tether_ros.core.lumped.forces import segments
from tether_ros.core.lumped.kinematics import chord
from tether_ros.core.lumped.layout import LumpedState
from tether_ros.core.lumped.pieces import released_chain
from tether_ros.core.physics.event_specs import EventKind, Sever, check_distinct_ends, severed
from tether_ros.core.physics.released import ReleasedBody
from tether_ros.core.run.plant import Outcome

if TYPE_CHECKING:
    from tether_ros.core.lumped.events import EventPlant


def check_end_joined(chain: Chain, end: int) -> None:
    """Refuse an event at an end whose sub-span was cut at its root: no tether is left there."""
    if chain.tip_indices[end] == chain.facility_index:
        raise EventRefusedError("end", f"end {end}'s sub-span was cut at its root: no tether is left at end {end}")


def severed_segment(chain: Chain, sever: Sever) -> int:
    """The segment (in point order) ``sever`` breaks: the ``floor(at n)``-th from the root of the ``n`` segments
    of its end's sub-span still joined to the facility."""
    check_end_joined(chain, sever.end)
    facility = chain.facility_index
    count = abs(chain.tip_indices[sever.end] - facility)
    along = min(math.floor(sever.at * count), count - 1)
    return facility + along if sever.end == 1 else facility - 1 - along


def stored_energy(chain: Chain, state: LumpedState, segment: int) -> float:
    """J, what breaking ``segment`` releases: its strain energy, and its clamp's if it is a root segment."""
    parts = segments(chain, state.offsets, state.offset_rates)
    stretch = max(float(parts.lengths[segment]) - chain.rest_length, 0.0)
    energy = 0.5 * float(chain.segment_stiffness[segment]) * stretch * stretch
    rotor = (math.cos(state.rotor_angle), math.sin(state.rotor_angle))
    for side, node in chain.clamped:
        if segment == (node - 1 if side > 0.0 else node):  # its root segment
            energy += clamp(chain, side, state.offsets[node], state.offset_rates[node], rotor, state.rotor_rate).energy
    return energy


def sever_outcome(
    plant: EventPlant, state: LumpedState, severs: Sequence[Sever], event_id: str = ""
) -> Outcome[LumpedState]:
    """The plant with the cut segments broken, the state (its chord angle on the new chord's branch), the report
    (``energy_dissipated``: what the broken segments held) and the free chains as released bodies."""
    from tether_ros.core.lumped.events import event_report  # the events module imports this one

    check_distinct_ends([sever.end for sever in severs])
    later = plant
    released: list[ReleasedBody] = []
    lost = 0.0
    for sever in severs:
        chain = later.chain
        segment = severed_segment(chain, sever)
        lost += stored_energy(chain, state, segment)
        tip = chain.tip_indices[sever.end]
        points = (segment + 1, tip) if sever.end == 1 else (tip, segment)
        cut_at = (segment + 0.5 - chain.facility_index) * chain.rest_length  # the broken segment's middle
        configuration = severed(later.configuration, sever, cut_at)
        cut = Cut(segment, sever.end, later.configuration.end_body(sever.end))
        if all(tip_point == chain.facility_index for tip_point in _tips_after(chain, cut)):
            raise EventRefusedError("at", "the cuts leave no tether: both sub-spans cut at their roots")
        later = later.severed(configuration, cut)
        released.append(released_chain(chain, state, points, sever.end, f"{event_id or 'body'}.end{sever.end}"))
    after = replace(state, chord_angle=chord(later.chain, state).phi)  # on the old chord angle's branch
    report = event_report(
        event_id,
        EventKind.SEVER,
        [sever.end for sever in severs],
        (plant.chain, plant.configuration, state),
        (later.chain, later.configuration, after),
        lost,
        [body.id for body in released],
    )
    report = replace(report, mass_change=-sum(body.mass for body in released))  # the points', exactly
    return Outcome(later, after, report, tuple(released))


def _tips_after(chain: Chain, cut: Cut) -> tuple[int, int]:
    tips = list(chain.tips)
    tips[cut.end - 1] = cut.segment if cut.end == 1 else cut.segment + 1
    return tips[0], tips[1]
