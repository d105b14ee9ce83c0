"""A cut of the lumped tether (issue 27, ``kind: sever``): one segment breaks, the chain outboard of it flies on
free beside the tether (docs/flexible.md section 3).

At the cut: both momenta of all pieces (the tether and its free chains) are what they were, to rounding, and the
energy of all pieces drops by exactly what the broken segment (and a root segment's clamp) held, the report's
``energy_dissipated``. Over a run after it, the conformance suite's balances hold on all pieces. The free chain's
centre of mass follows the two-body orbit of its centre at the cut (its released body on ``/tether/orbit``) to
what the gravity gradient on its length moves it.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from tether_ros.core.constants import MU_EARTH_M3PS2
from tether_ros.core.errors import EventRefusedError
from tether_ros.core.lumped.kinematics import linear_momentum
from tether_ros.core.lumped.pieces import free_chain_sums
from tether_ros.core.lumped.plant import LumpedPlant
from tether_ros.core.physics.event_specs import Capture, EventKind, Release, Sever
from tether_ros.core.physics.velocities import IdealCapture
from tether_ros.core.records.controls import Controls
from tether_ros.core.run.build import build_run
from tether_ros.core.run.loop import RunStatus
from tether_ros.core.run.plant import Plant
from tether_ros.core.run.triggers import AlignmentTrigger
from tether_ros.core.scenario.schema import ScenarioError, load_scenario_text

from tests.models.catalogue import CONFORMANCE, swinging
from tests.models.test_conformance import (
    CONTROL_STEP_S,
    LOCATION_TOLERANCE_S,
    energy,
    energy_scale,
    located,
    moving,
    reacting,
    run,
    scenario_run,
)

LUMPED = CONFORMANCE["lumped"]
CUTS = {"end 1 mid-span": [Sever(1, 0.5)], "end 2 at its root": [Sever(2, 0.0)],
        "both ends": [Sever(1, 0.7), Sever(2, 0.2)]}  # fmt: skip
ROUNDING = 1e-13
"""Of a momentum or of the energy scale: what summing the same points in two groups may differ by."""


def lumped(plant: Plant[Any]) -> LumpedPlant:
    assert isinstance(plant, LumpedPlant)
    return plant


def all_pieces(plant: Plant[Any], state: Any) -> tuple[np.ndarray, float, float]:
    """Linear momentum, angular momentum and energy of the tether and its free chains."""
    chain = lumped(plant).chain
    chains = free_chain_sums(chain, state)
    linear = linear_momentum(chain, state) + sum(piece.mass * piece.com_velocity for piece in chains)
    angular = plant.angular_momentum(state) + sum(piece.angular_momentum for piece in chains)
    return linear, angular, energy(plant, state) + sum(piece.energy for piece in chains)


@pytest.mark.parametrize("cut", sorted(CUTS))
def test_a_cut_keeps_both_momenta_of_all_pieces_and_loses_the_energy_the_broken_segment_held(cut: str) -> None:
    plant, state = moving(LUMPED)
    outcome = plant.apply(state, CUTS[cut], "cut")
    after, later = outcome.state, outcome.plant
    linear, angular, total = all_pieces(plant, state)
    linear_after, angular_after, total_after = all_pieces(later, after)
    assert np.linalg.norm(linear_after - linear) <= ROUNDING * np.linalg.norm(linear)
    assert abs(angular_after - angular) <= ROUNDING * abs(angular)
    report = outcome.report
    assert report.kind is EventKind.SEVER
    assert report.energy_dissipated > 0.0  # the stretched segment's strain energy
    assert abs(total_after - (total - report.energy_dissipated)) <= ROUNDING * energy_scale(plant, state)
    chains = free_chain_sums(lumped(later).chain, after)
    assert len(chains) == len(outcome.released) == len(CUTS[cut])
    for body in outcome.released:
        piece = next(piece for piece in chains if np.array_equal(piece.com_position, body.position))
        assert body.mass == piece.mass
        np.testing.assert_array_equal(body.velocity, piece.com_velocity)
    assert report.mass_change == pytest.approx(-sum(body.mass for body in outcome.released), rel=1e-15)
    np.testing.assert_array_equal(after.offsets, state.offsets)  # nothing moves at the cut
    np.testing.assert_array_equal(after.offset_rates, state.offset_rates)


CUT_WORK_TOLERANCE = 1e-5
"""Of the work and dissipation after a cut, ten times the intact line's (``Accuracy.work_tolerance``): the two
ends recoil, and their segments go slack and taut again and again, kinks of the right-hand side that DOP853
steps across unlocated (measured: 4.5e-3 J of 2,830 J, 1.6e-6, the jump in the 100 s after the cut; 1.9e-3 J at
rtol 1e-13, the other way: not the solver's tolerance but its steps across the kinks; 1.4e-4 J before the cut)."""


def test_after_a_cut_all_pieces_energy_changes_by_the_work_less_the_dissipation_and_their_momentum_stays() -> None:
    """The conformance suite's balances (damped, the motor turning, lvlh: no external torque) on all pieces."""
    plant, start, controls = reacting(LUMPED, "lvlh")
    accuracy = LUMPED.own
    cut_at = run(plant, start, controls, accuracy, 200.0)[-1]
    outcome = plant.apply(cut_at, [Sever(1, 0.4)], "cut")
    final = run(outcome.plant, outcome.state, controls, accuracy, 400.0)[-1]
    outputs = outcome.plant.outputs(final, controls)
    assert final.time == pytest.approx(600.0)
    _, angular, total = all_pieces(outcome.plant, final)
    balance = total - energy(plant, start) - outputs.motor_work + outputs.dissipated_energy
    balance += outcome.report.energy_dissipated
    assert outputs.motor_work > 1e3
    assert outputs.dissipated_energy > 1e-3
    assert abs(balance) <= accuracy.energy_tolerance * energy_scale(plant, start)
    assert abs(balance) <= CUT_WORK_TOLERANCE * (outputs.motor_work + outputs.dissipated_energy)
    momentum = plant.angular_momentum(start)
    assert abs(angular - momentum) <= accuracy.momentum_tolerance * abs(momentum)


QUADRUPOLE_FACTOR = 12.0
"""The gravity on a planar body of second moment ``J`` about its centre differs from that on a point at its
centre by at most ``12 mu (tr J / m) / r^4`` (the quadrupole term ``(3 mu / 2 r^4)((tr J - 5 r.J.r) r + 2 J r) / m``,
each of its three parts bounded by ``tr J``)."""


def test_the_free_chain_s_centre_of_mass_follows_its_released_body_s_two_body_orbit_to_the_gravity_gradient() -> None:
    """The bound: half the largest quadrupole acceleration over the run times t^2 (a free chain's internal
    oscillation moves its centre only through its second moment, which the bound takes at its largest)."""
    plant, state = moving(LUMPED)
    outcome = plant.apply(state, [Sever(1, 0.0)], "cut")  # the whole sub-span, 5 km, with its end body
    (body,) = outcome.released
    span = 1000.0
    states = run(outcome.plant, outcome.state, Controls(), LUMPED.own, span)
    worst = 0.0
    for each in states:
        (piece,) = free_chain_sums(lumped(outcome.plant).chain, each)
        radius = float(np.linalg.norm(piece.com_position))
        worst = max(worst, QUADRUPOLE_FACTOR * MU_EARTH_M3PS2 * piece.spin_inertia / piece.mass / radius**4)
    (piece,) = free_chain_sums(lumped(outcome.plant).chain, states[-1])
    kepler = body.state_at(states[-1].time)
    off = math.hypot(*(piece.com_position - np.array(kepler.position[:2])))
    bound = 0.5 * worst * span**2
    assert 0.0 < off <= bound
    assert bound < 5.0  # metres, after 7,000 km of flight: the orbit is the chain's


def test_an_event_at_an_end_cut_at_its_root_is_refused_naming_the_end_and_the_cuts_may_not_leave_no_tether() -> None:
    plant, state = moving(LUMPED)
    cut = plant.apply(state, [Sever(2, 0.0)], "cut")
    for event in ([Sever(2, 0.5)], [Release(2, fraction=1.0)], [Capture(2, 10.0, IdealCapture())]):
        with pytest.raises(EventRefusedError, match="end 2's sub-span was cut at its root"):
            cut.plant.apply(cut.state, event, "again")
    with pytest.raises(EventRefusedError, match="the cuts leave no tether"):
        cut.plant.apply(cut.state, [Sever(1, 0.0)], "last")
    with pytest.raises(EventRefusedError, match="at"):
        Sever(1, 1.0)


F8 = Path(__file__).resolve().parents[3] / "scenarios" / "f8_spinning_cut.yaml"


def f8_with(events: list[dict[str, Any]]) -> str:
    """The shipped lumped cut scenario with ``events`` instead of its own."""
    document = yaml.safe_load(F8.read_text(encoding="utf-8"))
    document["events"] = events
    return yaml.safe_dump(document)


def sever_event(event_id: str, end: int, at: float, time: float) -> dict[str, Any]:
    return {"id": event_id, "kind": "sever", "end": end, "at": at, "trigger": "time", "time": time}


@pytest.mark.parametrize("at", [1.0, -0.1, 1.5])
def test_a_lumped_cut_outside_its_sub_span_is_refused_at_load_naming_at(at: float) -> None:
    with pytest.raises(ScenarioError, match=r"f8\.yaml: events\[cut\]\.at: .*must be in \[0, 1\)"):
        load_scenario_text(f8_with([sever_event("cut", 1, at, 1.0)]), "f8.yaml")


def test_a_cut_of_an_end_already_cut_at_its_root_is_refused_at_load_naming_the_later_cut() -> None:
    text = f8_with([sever_event("first", 1, 0.0, 1.0), sever_event("again", 1, 0.5, 2.0)])
    with pytest.raises(ScenarioError) as refused:
        build_run(load_scenario_text(text, "f8.yaml"), "f8.yaml")
    assert str(refused.value) == (
        "f8.yaml: events[again]: at t = 2.0 s: nothing lies beyond the cut of end 1's sub-span (its sub-span and "
        "body left with 'first')"
    )
    text = f8_with([sever_event("first", 1, 0.0, 1.0), sever_event("last", 2, 0.0, 2.0)])
    with pytest.raises(ScenarioError, match=r"events\[last\]: .*no tether"):
        build_run(load_scenario_text(text, "f8.yaml"), "f8.yaml")
    later = f8_with([sever_event("first", 1, 0.5, 1.0), sever_event("again", 1, 0.5, 2.0)])
    assert len(build_run(load_scenario_text(later, "f8.yaml"), "f8.yaml").events) == 2  # a cut of what is left


def test_a_lumped_cut_is_triggered_like_any_event_where_the_plant_s_alignment_trigger_lands() -> None:
    case = LUMPED.case(axial_drive=False, outrigger=False, start=lambda config: swinging(config, -0.3, 5e-3))
    plant, start = LUMPED.build(case)
    aligned = located(LUMPED, plant, start, AlignmentTrigger(end1_up=True), CONTROL_STEP_S)
    cut = {"id": "snip", "kind": "sever", "end": 1, "at": 0.5, "trigger": "end1_up", "time": 0.0}
    scenario = scenario_run(LUMPED, case.start, [cut], CONTROL_STEP_S)
    report = scenario.advance(Controls())
    (event,) = report.events
    assert (event.kind, event.end, event.released_body_id) == (EventKind.SEVER, 1, "snip.end1")
    assert event.time == pytest.approx(aligned.time, abs=LOCATION_TOLERANCE_S)
    (body,) = report.released
    assert body.release_time == event.time
    assert scenario.status is RunStatus.COMPLETED
    assert lumped(scenario.plant).chain.broken == (lumped(plant).chain.facility_index + 1,)  # 3 segments: the 2nd
