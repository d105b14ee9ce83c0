"""A cut of the rigid tether (``kind: sever``, docs/validation.md "A cut tether"): what lies beyond leaves whole.

The cut is internal and instantaneous: no impulse acts, every material point keeps its velocity, so ``q`` and
``qdot`` are kept exactly and the configuration is replaced by one whose cut sub-span ends at the cut
(:attr:`~tether_ros.core.physics.model.Configuration.subspans`), its end body gone; the body beyond the cut
leaves as one rigid rod.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from tether_ros.core.physics.event_specs import (
    EventKind,
    Sever,
    check_distinct_ends,
    check_held_facility,
    check_tether_left,
    severed,
)
from tether_ros.core.physics.model import Configuration
from tether_ros.core.physics.released import ReleasedBody
from tether_ros.core.physics.tether import line_integral, line_moments
from tether_ros.core.records.arrays import FloatArray
from tether_ros.core.rigid.kinematics import material_point_position, material_point_velocity
from tether_ros.core.rigid.outcome import EventOutcome, event_report
from tether_ros.core.rigid.state import MotionState


def cut_off_body(config: Configuration, state: MotionState, sever: Sever, body_id: str) -> ReleasedBody:
    """The rigid body beyond ``sever``'s cut: the tether outboard of it and the end body, as a rigid rod.

    Its mass and centre are the exact line integrals of the tether's density (uniform or tapered) plus the
    end body at the tip; its velocity is that of the material point at its centre (the tether is rigid, so
    every material point moves with ``V_f - z' e + (u - z) phi' e_perp``, linear in ``u``), and it turns at
    ``phi'``, with the second moment about its centre (a sum of squares, not ``S2 - m u_c^2``), the end
    body's spin inertia and the cut-off line's cross-section inertia.
    """
    tip = config.end_coordinate(sever.end)
    tether, body = config.model.tether, config.end_body(sever.end)
    cut = sever.cut_coordinate(state.z, tip, body)
    lower, upper = sorted((cut, tip))
    line = line_moments(tether, lower, upper)
    mass = line.mass + body.mass  # > 0: there is tether beyond the cut or an end body (Sever.cut_coordinate)
    centre = (line.first_moment + body.mass * tip) / mass
    inertia = line_integral(tether, lower, upper, lambda u: (u - centre) ** 2) + body.mass * (tip - centre) ** 2
    position, velocity = _along_centre(state, centre)
    outward = state.theta + state.psi + (0.0 if sever.end == 1 else math.pi)
    return ReleasedBody(
        id=body_id,
        end=sever.end,
        mass=mass,
        release_time=state.time,
        position=position,
        velocity=velocity,
        mu=config.model.earth.mu,
        attitude=math.remainder(outward, 2.0 * math.pi),
        attitude_rate=state.spin_rate,
        length=upper - lower,
        spin_inertia=inertia + body.spin_inertia + line.cross_section_inertia,
    )


def _along_centre(state: MotionState, material_coordinate: float) -> tuple[FloatArray, FloatArray]:
    return material_point_position(state, material_coordinate), material_point_velocity(state, material_coordinate)


def apply_severs(
    config: Configuration, state: MotionState, severs: Sequence[Sever], event_id: str = ""
) -> EventOutcome:
    """Cut one end's sub-span (or both ends', one at each); what lies beyond each cut leaves as one rigid body.

    The cut is internal and instantaneous: no impulse acts, every material point keeps its velocity, so ``q``
    and ``qdot`` are kept exactly and the remaining tether and the cut-off bodies share the linear and angular
    momentum and the kinetic energy that were the whole's (``tests/core/test_sever.py`` checks each to
    rounding; nothing is dissipated).
    """
    check_distinct_ends([sever.end for sever in severs])
    check_held_facility(config.model.axial_drive)
    tips = {end: config.end_coordinate(end) for end in (1, 2)}
    for sever in severs:
        tips[sever.end] = sever.cut_coordinate(state.z, tips[sever.end], config.end_body(sever.end))
    check_tether_left(tips[1], tips[2])
    remaining = config
    departing: list[ReleasedBody] = []
    for sever in severs:
        departing.append(cut_off_body(config, state, sever, f"{event_id or 'body'}.end{sever.end}"))
        remaining = severed(remaining, sever, tips[sever.end])  # within the tether, some left: checked above
    report = event_report(
        event_id,
        EventKind.SEVER,
        [sever.end for sever in severs],
        (config, state),
        (remaining, state),
        0.0,
        [body.id for body in departing],
    )
    return EventOutcome(remaining, state, report, tuple(departing))
