"""The lumped plant through the seam: the run loop with a capture and an alignment-triggered release, its
outputs, its shape and what the controller measures; the pre-stretched start (what every model does: the
conformance suite, tests/models)."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from tether_ros.core.lumped.plant import LumpedPlant
from tether_ros.core.lumped.settings import LumpedSettings
from tether_ros.core.lumped.shape import TetherShapeRecord
from tether_ros.core.physics.event_specs import EventKind
from tether_ros.core.records.controls import Controls
from tether_ros.core.records.outputs import TetherOutputs
from tether_ros.core.rigid.plant import RigidPlant
from tether_ros.core.run.build import build_run, event_groups
from tether_ros.core.run.loop import Run, RunStatus
from tether_ros.core.scenario.schema import load_scenario
from tether_ros.core.scenario.sections import Event, Velocity

from tests.core.cases import circular_state, small_config
from tests.core.lumped.cases import IMPLICIT, lumped_start, plant, run

SCENARIOS = Path(__file__).resolve().parents[3] / "scenarios"
DYNEEMA_FIBRE_PA = 120e9


def test_a_lumped_tether_runs_through_the_run_loop_with_a_capture_and_a_release() -> None:
    scenario = load_scenario(SCENARIOS / "s11_small_libration.yaml")
    setup = build_run(scenario.model_copy(update={"duration": 1500.0, "control_step": 10.0}))
    lumped = LumpedPlant.of(setup.configuration, LumpedSettings(segments=4, youngs_modulus=DYNEEMA_FIBRE_PA))
    start = lumped.initial_state(setup.start)
    run_ = Run(replace(setup, integrator=IMPLICIT, plant=lumped, plant_state=start), schedule_scenario_events=False)
    run_.schedule(event_groups([
        Event(id="catch", kind="capture", end=2, trigger="time", time=200.0, mass=200.0, add_mass=True,
              velocity=Velocity(mode="relative", vector=[1.0, 0.5])),
        Event(id="throw", kind="release", end=1, trigger="end1_up", time=300.0, fraction=1.0),
    ]))  # fmt: skip
    reports = []
    while run_.status is RunStatus.RUNNING:
        reports.append(run_.advance(Controls()))
    assert run_.status is RunStatus.COMPLETED
    assert run_.step == 150
    capture, release = (event for report in reports for event in report.events)
    assert capture.kind is EventKind.CAPTURE
    assert capture.time == pytest.approx(200.0, abs=1e-9)
    assert capture.energy_dissipated > 0.0
    assert release.kind is EventKind.RELEASE
    assert 300.0 < release.time < 1500.0
    (body,) = run_.released
    assert body.mass == pytest.approx(1000.0, rel=1e-12)
    # The release was located where the chord to end 1's tip crossed the local vertical.
    release_state = next(report for report in reports if report.events and report.events[0].id == "throw")
    assert abs(math.sin(0.5 * (release_state.outputs.psi))) < 0.05
    final = run_.outputs()
    assert isinstance(final, TetherOutputs)
    assert final.end1_mass == 0.0
    assert final.end2_mass == pytest.approx(1200.0, rel=1e-12)
    assert isinstance(run_.plant, LumpedPlant)
    assert run_.plant is not lumped
    # After the release the tip node keeps only its half segment: the tether recoils and its root unloads.
    before = [report.outputs.end1_root_load for report in reports if report.outputs.time < capture.time]
    after = [report.outputs.end1_root_load for report in reports if report.outputs.time > release.time]
    # The end body held 466 N of the root's gravity-gradient load and the line alone holds 280 N; the tether
    # recoils undamped about that, through the earlier load and back.
    assert np.mean(after) < 0.8 * np.mean(before)
    assert max(after) > 1.1 * max(before)


def test_outputs_carry_every_field_with_the_lumped_meanings() -> None:
    config = small_config(end_masses=(100.0, 50.0))
    lumped = plant(config, segments=3, damping_ratio=0.1)
    start = lumped_start(lumped, circular_state(config, psi=0.2, psi_dot=0.01))
    outputs = lumped.outputs(start, Controls(motor_torque=10.0))
    shape = lumped.shape(start)
    assert isinstance(shape, TetherShapeRecord)
    assert shape.positions.shape == (7, 2)
    assert shape.tensions.shape == (6,)
    assert shape.strains.shape == (6,)
    assert shape.material_coordinate.tolist() == pytest.approx(np.linspace(-1e4, 1e4, 7).tolist(), abs=1e-9)
    assert outputs.end1_root_load == shape.tensions[3]
    assert outputs.end2_root_load == shape.tensions[2]
    assert outputs.max_tension == float(shape.tensions.max())
    assert outputs.end1_stretched_length == pytest.approx(1e4 * (1.0 + float(shape.strains[3:].mean())), rel=1e-12)
    assert outputs.psi == pytest.approx(0.2, abs=1e-12)
    assert outputs.z == 0.0
    assert outputs.beta == 0.0
    assert outputs.spin_rate == pytest.approx(outputs.theta_dot + 0.01, rel=1e-12)
    assert outputs.potential_energy == pytest.approx(lumped.potential_energy(start), rel=1e-15)
    assert outputs.elastic_energy > 0.0
    assert outputs.elastic_energy < 1e-6 * abs(outputs.potential_energy)
    assert outputs.motor_rate == start.rotor_rate  # the inertial reaction: the stator does not turn
    assert np.allclose(outputs.end1_position[:2], shape.positions[-1], rtol=1e-15)
    assert outputs.end1_root_stress == pytest.approx(outputs.end1_root_load / 5.0e-6, rel=1e-12)


def test_the_controller_measures_the_tip_radius_as_the_chord_to_end_1_s_tip() -> None:
    """(That the node measures a published state as the plant does, to the bit: the conformance suite.)"""
    config = small_config(end_masses=(100.0, 50.0))
    lumped = plant(config, segments=3)
    start = lumped_start(lumped, circular_state(config, psi=0.2, psi_dot=0.01))
    state = run(lumped, start, Controls(), 100.0, 50.0, IMPLICIT).states[-1]
    outputs = lumped.outputs(state, Controls())
    inputs = lumped.control_inputs(state)
    assert inputs.tip_radius == pytest.approx(math.dist(outputs.end1_position, outputs.facility_position), rel=1e-15)
    assert inputs.spin_inertia > 2.0 * 100.0 * 5e3**2


def test_the_controller_measures_a_state_whose_outputs_were_taken_as_it_measures_a_fresh_one_to_the_bit() -> None:
    config = small_config(end_masses=(100.0, 50.0))
    start = lumped_start(plant(config, segments=3), circular_state(config, psi=0.2, psi_dot=0.01))
    state = run(plant(config, segments=3), start, Controls(), 100.0, 50.0, IMPLICIT).states[-1]
    after_outputs, fresh = plant(config, segments=3), plant(config, segments=3)
    after_outputs.outputs(state, Controls(motor_torque=10.0))  # the plant keeps them for the measurement
    assert after_outputs.control_inputs(state) == fresh.control_inputs(state)
    later = run(fresh, state, Controls(), 10.0, 10.0, IMPLICIT).states[-1]  # a new state: measured afresh
    assert after_outputs.control_inputs(later) == fresh.control_inputs(later)


@pytest.mark.parametrize("segments", [4, 8])
def test_the_pre_stretched_start_has_the_rigid_model_s_root_load_and_a_steady_spin_does_not_breathe(
    segments: int,
) -> None:
    config = small_config(mu=1.0e-3)  # free space: the spin alone loads the tether
    lumped = plant(config, segments=segments, modulus=6e11)
    rigid = circular_state(config, psi_dot=0.05)
    start = lumped_start(lumped, rigid)
    loads = lumped.outputs(start, Controls())
    rigid_load = RigidPlant(config).root_load(rigid, Controls(), 1).load
    # The lumped masses differ from the line's by O(1/N^2) in their moment; the strain (5e-4) adds its own share.
    assert loads.end1_root_load == pytest.approx(rigid_load, rel=0.25 / segments**2 + 2e-3)
    track = run(lumped, start, Controls(), 200.0, 10.0, IMPLICIT)
    tensions = np.array([lumped.outputs(state, Controls()).end1_root_load for state in track.states])
    assert np.ptp(tensions) < 1e-6 * loads.end1_root_load
