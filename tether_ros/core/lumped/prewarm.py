"""Compiles the lumped model's kernels into numba's cache before a first run: ``make build`` runs this module.

numba compiles a kernel for the types of the arguments it is first called with (an array's dtype, dimensions,
layout and whether it is read-only), then caches that signature on disk (docs/performance.md). A run calls the
kernels through its plant (the right-hand side, the Jacobian, dense or sparse, and the per-step sums, of an initial
state and of the integrator's states; on DOP853 the compiled DOP853's initial step, step and dense output; on CVODE
its C callbacks with the band solver, else the in-place right-hand side and Jacobian on its arrays; the strength
watch's largest stress of either's vectors), with the arrays the plant builds; this module makes the same calls on
small plants of every motor reaction, so that a run after it loads every kernel from the cache
(``tests/core/lumped/compiled/test_prewarm.py`` checks a run compiles nothing). Imports numba.

It first deletes the kernels' cache: numba checks a cached kernel against its own source file only, so a kernel
whose helper in another file (``compiled/arithmetic.py``) changed would load its old machine code. ``make build``
runs this module again whenever a file of ``compiled/`` changes.
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

from tether_ros.core.constants import MU_EARTH_M3PS2
from tether_ros.core.lumped import compiled
from tether_ros.core.lumped.plant import LumpedPlant
from tether_ros.core.lumped.settings import LumpedSettings
from tether_ros.core.physics.model import (
    ActuatorLimits,
    Configuration,
    Earth,
    EndBody,
    Facility,
    MotorReaction,
    Outrigger,
    SystemParameters,
)
from tether_ros.core.physics.tether import UniformTether
from tether_ros.core.records.controls import Controls
from tether_ros.core.records.start import StartingMotion
from tether_ros.core.run.integrator import Leg
from tether_ros.core.run.settings import IntegratorSettings

ORBIT_RADIUS_M = 7.0e6
TETHER = UniformTether(half_length=10_000.0, material_density=970.0, cross_section_area=5.0e-6)
MODULUS_PA = 2.0e8
OUTRIGGER = Outrigger(counter_mass=1000.0, half_length=200.0, line_density=0.5)
SEGMENTS = (1, 20)
"""A sub-span's segments in the plants compiled on: a dense Jacobian, and a sparse one (a vector above
``jacobian.DENSE_UP_TO`` components)."""
TORQUE_NM = 1.0
BREAKING_STRESS_PA = 1.0e12
"""Pa, far above the plants' stress: their strength watch is evaluated (its kernel compiled), never reached."""
DOP853 = IntegratorSettings(method="DOP853")
CVODE_BDF = IntegratorSettings(method="CVODE_BDF")
"""Its callbacks give the kernels CVODE's own arrays, the state read-only (a signature of its own)."""
CVODE_BAND = IntegratorSettings(method="CVODE_BDF", linear_solver="band")
"""CVODE on the kernels' C callbacks (``compiled.cvode_callbacks``), the lumped default's."""
DENSE_SAMPLE_S = 1e-9
"""s, inside the first step of a DOP853 leg from t = 0: reaching it takes a step and evaluates its dense output."""
CACHE_PATTERNS = ("*.nbi", "*.nbc")
"""numba's cache files: an index per kernel, and its compiled signatures."""


def clear_cache(package: Path) -> int:
    """Deletes numba's cache files of the kernels in ``package`` (its ``__pycache__``); returns how many."""
    cache = package / "__pycache__"
    stale = [path for pattern in CACHE_PATTERNS for path in cache.glob(pattern)]
    for path in stale:
        path.unlink()
    return len(stale)


def configuration(reaction: MotorReaction) -> Configuration:
    """A 10 km line on a 5 t facility with 100 kg at each end, its motor reacting on ``reaction``."""
    rigged = reaction is MotorReaction.OUTRIGGER
    model = SystemParameters(
        earth=Earth(MU_EARTH_M3PS2), facility=Facility(5000.0, 0.5), tether=TETHER, limits=ActuatorLimits(),
        motor_reaction=reaction, outrigger=OUTRIGGER if rigged else None,
    )  # fmt: skip
    return Configuration(model, EndBody(0.0, 100.0, 0.5), EndBody(0.0, 100.0, 0.5))


def hanging_start() -> StartingMotion:
    """The facility on a circular orbit, the tether along its local vertical, turning with it."""
    rate = math.sqrt(MU_EARTH_M3PS2 / ORBIT_RADIUS_M**3)
    return StartingMotion(
        time=0.0, r=ORBIT_RADIUS_M, theta=0.0, psi=0.0, z=0.0, beta=0.0, r_dot=0.0, theta_dot=rate, psi_dot=0.0,
        z_dot=0.0, beta_dot=0.0, motor_work=0.0, axial_work=0.0,
        facility_position=np.array([ORBIT_RADIUS_M, 0.0]), facility_velocity=np.array([0.0, ORBIT_RADIUS_M * rate]),
        facility_acceleration=np.array([-MU_EARTH_M3PS2 / ORBIT_RADIUS_M**2, 0.0]),
    )  # fmt: skip


def prewarm() -> int:
    """Calls every compiled kernel as a run does, on each reaction's plants; returns the plants flown."""
    controls = Controls(motor_torque=TORQUE_NM)
    flown = 0
    for reaction in MotorReaction:
        for segments in SEGMENTS:
            settings = LumpedSettings(segments, MODULUS_PA, breaking_stress=BREAKING_STRESS_PA)
            plant = LumpedPlant.of(configuration(reaction), settings)
            state = plant.initial_state(hanging_start())
            vector = plant.layout.pack(state)
            plant.equations(controls, state)(0.0, vector)
            plant.jacobian(controls, state)(0.0, vector)
            plant.outputs(state, controls)
            plant.outputs(plant.layout.unpack(1.0, vector), controls)
            Leg(plant, state, controls, DOP853, 1.0).reach(DENSE_SAMPLE_S)  # the compiled DOP853's kernels
            Leg(plant, state, controls, CVODE_BDF, 1.0).reach(DENSE_SAMPLE_S)  # in place on CVODE's arrays
            Leg(plant, state, controls, CVODE_BAND, 1.0).reach(DENSE_SAMPLE_S)  # its C callbacks
            watch = plant.strength_watch()
            assert watch is not None
            for method in (DOP853, CVODE_BDF):  # the watch of each one's vectors (a step across its arming: no sample)
                Leg(plant, state, controls, method, 1.0, triggers=[watch]).reach(DENSE_SAMPLE_S)
            flown += 1
    return flown


def main() -> int:
    started = time.perf_counter()
    clear_cache(Path(compiled.__file__).parent)
    flown = prewarm()
    print(f"the lumped kernels compiled and cached on {flown} plants in {time.perf_counter() - started:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
