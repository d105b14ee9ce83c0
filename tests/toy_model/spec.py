"""The pendulum's entry in the registry: a ``tether`` section with a key of its own (``bob_mass``), its build
from the run's starting motion, and its measurements from a ``TetherState`` message's fields."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Annotated, Any, Literal

from pydantic import Field

from tether_ros.core.physics.model import Configuration
from tether_ros.core.records.start import StartingMotion
from tether_ros.core.run.feedback import ControlInputs
from tether_ros.core.run.plant import Plant
from tether_ros.core.scenario.sections import Tether
from tether_ros.core.spec import ModelSpec

from tests.toy_model.plant import ARM_M, PendulumPlant, PendulumState

NAME = "pendulum"


class PendulumTether(Tether):
    """The shared keys (which the pendulum ignores: its arm is massless) and the bob's mass."""

    model: Literal["pendulum"]
    bob_mass: Annotated[float, Field(gt=0.0, le=1e6, allow_inf_nan=False)] = 100.0
    """kg."""


def build(section: PendulumTether, configuration: Configuration, start: StartingMotion) -> tuple[Plant[Any], Any]:
    """The pendulum with the section's bob, on the start's orbit at its ``psi``."""
    state = PendulumState(
        time=start.time, r=start.r, theta=start.theta, psi=start.psi,
        r_dot=start.r_dot, theta_dot=start.theta_dot, psi_dot=start.psi_dot,
    )  # fmt: skip
    return PendulumPlant(mass=section.bob_mass), state


def measure(configuration: Configuration, fields: Mapping[str, Any]) -> ControlInputs:
    """What :meth:`PendulumPlant.control_inputs` measures, from the fields its outputs fill."""
    mass = fields["end1_mass"]
    return ControlInputs(fields["spin_rate"], fields["psi_dot"], mass * ARM_M**2, 0.0, 0.0,
                         1.0, mass, mass * ARM_M, ARM_M)  # fmt: skip


PENDULUM = ModelSpec(name=NAME, section=PendulumTether, build=build, measure=measure)
