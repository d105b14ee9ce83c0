"""The tether models the conformance suite runs on: every model of the registry (``core.registry.MODELS``) and
the models of the tests, each registered by one line (:func:`register`).

A model is its registry entry (:class:`~tether_ros.core.spec.ModelSpec`) plus what the suite needs to run it
briefly: the keys of its ``tether`` section for the suite's small case (beyond the shared ones, which the
suite sets), those that damp its line, and the integrators and tolerances its balances are held to. The suite
binds it to a :class:`Case` through the spec's own ``build`` (the run's neutral starting motion), measures its
published states through the spec's ``measure`` as the controller node does, and selects its checks by what
its plant declares (``Plant.capabilities`` and ``event_kinds``). A model of the tests is a package beside this
module, imported here, that calls :func:`register`; the suite puts it in the registry while it runs
(``registry.registered``).
"""

from __future__ import annotations

import importlib
import math
import pkgutil
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from types import SimpleNamespace
from typing import Any

from tether_ros.core import registry
from tether_ros.core.enumerations import EventKindName
from tether_ros.core.physics.model import Configuration, MotorReaction, Outrigger
from tether_ros.core.rigid.initial import state_from_com_orbit
from tether_ros.core.rigid.start import starting_motion
from tether_ros.core.rigid.state import MotionState
from tether_ros.core.run.feedback import ControlInputs
from tether_ros.core.run.plant import Capability, Plant
from tether_ros.core.run.settings import IntegratorSettings
from tether_ros.core.spec import ModelSpec

from tests.core.cases import (
    EXPLICIT,
    ORBIT_RADIUS_M,
    SMALL_TETHER,
    SOFT_MODULUS_PA,
    SOFT_ROOT_STIFFNESS,
    circular_state,
    small_config,
)
from tests.toy_model.spec import PENDULUM

TETHER = SMALL_TETHER
TETHER_KEYS = {
    "half_length": TETHER.half_length,
    "material_density": TETHER.material_density,
    "cross_section_area": TETHER.cross_section_area,
}
"""The shared keys of the ``tether`` section, for :data:`TETHER`."""
OUTRIGGER = Outrigger(counter_mass=1000.0, half_length=200.0, line_density=0.5)
END_MASSES_KG = (100.0, 100.0)
"""Payloads at the ends (each end also carries 30 kg of capture equipment)."""
EQUIPMENT_KG = 30.0
END_RADIUS_M = 0.5


@dataclass(frozen=True)
class Case:
    """A run the suite asks of a model: its bodies, its start, and whether its line dissipates (if it can)."""

    configuration: Configuration
    start: MotionState
    """The scenario's kind of start (the rigid model's coordinates), from which every model builds its own."""
    damped: bool = False


def configuration(
    *, reaction: MotorReaction = MotorReaction.LVLH, axial_drive: bool = False, outrigger: bool = False
) -> Configuration:
    """A 10 km tether (two sub-spans of 48.5 kg) on a 5 t facility, 130 kg at each end, Earth's mu."""
    return small_config(
        TETHER, end_masses=END_MASSES_KG, equipment_mass=EQUIPMENT_KG, end_radius=END_RADIUS_M, reaction=reaction,
        axial_drive=axial_drive, outrigger=OUTRIGGER if outrigger else None,
    )  # fmt: skip


def swinging(config: Configuration, psi: float = 0.3, psi_dot: float = 2e-3) -> MotionState:
    """On the hanging tether's circular orbit at 7,000 km, at ``psi`` from the vertical and turning at ``psi_dot``."""
    return circular_state(config, psi, psi_dot)


def eccentric(config: Configuration, true_anomaly: float = -0.4) -> MotionState:
    """The centre of mass on an e = 0.05 orbit (perigee at 7,000 km), before its perigee, spinning at 5e-3 rad/s."""
    return state_from_com_orbit(config, ORBIT_RADIUS_M, 0.05, 0.0, true_anomaly, 0.3, spin_rate=5e-3)


@dataclass(frozen=True)
class Accuracy:
    """What the suite holds a model to on one integrator (scipy's ``test_ivp`` holds each method to its own)."""

    settings: IntegratorSettings
    energy_tolerance: float
    """Of an energy balance over a run, relative to the energy scale ``|T| + |V|`` at its start."""
    work_tolerance: float
    """Of the same balance, relative to the work and dissipation it accounts for."""
    momentum_tolerance: float
    """Of angular momentum over a run and of both momenta at an event, relative to their size."""


@dataclass(frozen=True)
class ModelUnderTest:
    """A registered model as the suite runs it (:func:`register` adds one)."""

    spec: ModelSpec
    example: Mapping[str, Any]
    """The model's own keys of the ``tether`` section in the suite's cases."""
    methods: Mapping[str, Accuracy]
    """By integrator method; the first is the model's own, which the checks without a method axis run on."""
    damping: Mapping[str, Any] = field(default_factory=dict)
    """The keys that damp the line, in a damped case (a model with :attr:`Capability.DAMPING`)."""

    @property
    def name(self) -> str:
        return self.spec.name

    @property
    def own(self) -> Accuracy:
        return next(iter(self.methods.values()))

    def section(self, damped: bool = False) -> Any:
        """The model's ``tether`` section of the suite's cases, through the model's own schema."""
        keys = {"model": self.name, **TETHER_KEYS, **self.example, **(self.damping if damped else {})}
        return self.spec.section.model_validate(keys)

    def build(self, case: Case) -> tuple[Plant[Any], Any]:
        """The model's plant and initial state for ``case``, by its registry entry's ``build``."""
        start = starting_motion(case.configuration, case.start)
        return self.spec.build(self.section(case.damped), case.configuration, start)

    def measure(self, config: Configuration, data: bytes) -> ControlInputs:
        """What the controller node measures of a published ``TetherState`` (its bytes): the node's own path
        (decode, take the reported end masses, the model's ``measure``)."""
        from tether_ros.nodes.controller_node import ControllerNode, with_end_masses
        from tether_ros.nodes.state_reading import read_state

        sample = read_state(data)
        node = SimpleNamespace(
            model=self.spec, configuration=with_end_masses(config, sample.end1_mass, sample.end2_mass)
        )
        inputs: ControlInputs = ControllerNode.control_inputs(node, sample)  # type: ignore[arg-type]
        return inputs

    @cached_property
    def capabilities(self) -> frozenset[Capability]:
        return type(self._plant).capabilities

    @cached_property
    def event_kinds(self) -> tuple[EventKindName, ...]:
        return tuple(self._plant.event_kinds)

    @cached_property
    def _plant(self) -> Plant[Any]:
        """The model on the suite's plainest case: what it declares."""
        return self.build(Case(configuration(), swinging(configuration())))[0]

    def case(
        self, *, damped: bool = False, start: Callable[[Configuration], MotionState] = swinging, **options: Any
    ) -> Case:
        """The suite's configuration with what the model can have (an axial drive, an outrigger) unless
        ``options`` say otherwise."""
        capable = {
            "axial_drive": Capability.AXIAL_DRIVE in self.capabilities,
            "outrigger": Capability.OUTRIGGER in self.capabilities,
        }
        config = configuration(**(capable | options))
        return Case(config, start(config), damped and Capability.DAMPING in self.capabilities)


CONFORMANCE: dict[str, ModelUnderTest] = {}
"""Every model the suite runs, by name: the registry's and the tests' own."""
TEST_MODELS: list[ModelSpec] = []
"""The registry entries of the tests' models (the suite registers them while it runs)."""


def register(model: ModelUnderTest) -> ModelUnderTest:
    """Put ``model`` in the suite (and, if the registry does not hold it, in the registry while the suite runs)."""
    if model.name in CONFORMANCE:
        raise ValueError(f"a model named {model.name!r} is in the conformance suite already")
    CONFORMANCE[model.name] = model
    if model.name not in registry.MODELS:
        TEST_MODELS.append(model.spec)
    return model


CVODE_TOLERANCE = 1e-12
"""rtol and atol of CVODE's methods here: they are not symplectic, and drift (docs/model.md)."""


def cvode(energy: float, work: float, momentum: float) -> dict[str, Accuracy]:
    """CVODE's BDF and Adams methods at :data:`CVODE_TOLERANCE`, held to the same tolerances."""
    settings = {
        method: IntegratorSettings(method=method, rtol=CVODE_TOLERANCE, atol=CVODE_TOLERANCE)
        for method in ("CVODE_BDF", "CVODE_ADAMS")
    }
    return {method: Accuracy(each, energy, work, momentum) for method, each in settings.items()}


SOFT_LINE = {
    "segments": 3, "youngs_modulus": SOFT_MODULUS_PA, "root_stiffness": SOFT_ROOT_STIFFNESS, "root_damping": 0.0
}  # fmt: skip
"""Three segments a sub-span of the soft line, the rotor undamped on its clamps."""
DAMPED_LINE = {"damping_ratio": 0.2, "root_damping": 5.0e3}
"""0.2 of critical, and the rotor critically damped on its clamps (a torque step would set it ringing)."""

register(
    ModelUnderTest(
        registry.MODELS["rigid"],
        {},
        {"DOP853": Accuracy(IntegratorSettings(), 1e-13, 1e-6, 1e-13)} | cvode(1e-13, 1e-6, 1e-13),
    )
)
# On CVODE the lumped balances close to 1e-12 of the energy scale, a few 1e-5 of the work of a run (0.6 J).
BANDED = {
    "CVODE_BDF band": Accuracy(
        IntegratorSettings(method="CVODE_BDF", rtol=CVODE_TOLERANCE, atol=CVODE_TOLERANCE, linear_solver="band"),
        1e-11, 1e-3, 1e-11,
    )
}  # fmt: skip
"""The lumped model's band solver (its border dropped from the Newton matrix), held to the dense one's tolerances."""
register(
    ModelUnderTest(
        registry.MODELS["lumped"],
        SOFT_LINE,
        {"DOP853": Accuracy(EXPLICIT, 1e-13, 1e-6, 1e-13)} | cvode(1e-11, 1e-3, 1e-11) | BANDED,
        DAMPED_LINE,
    )
)
# The pendulum's Jacobi integral holds on a circular orbit of its facility, and the suite's start is the tether's
# (whose rate differs from the facility's Kepler rate by the gravity gradient): to about 1e-7 over a run.
register(
    ModelUnderTest(PENDULUM, {"bob_mass": 130.0}, {"DOP853": Accuracy(IntegratorSettings(), 1e-6, math.inf, math.inf)})
)


def _discover() -> None:
    """Import every package beside this module: each is a model of the tests and registers itself."""
    for module in pkgutil.iter_modules([str(Path(__file__).parent)]):
        if module.ispkg:
            importlib.import_module(f"tests.models.{module.name}")


_discover()
