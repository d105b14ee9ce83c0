"""The lumped model's entry in the registry (:mod:`tether_ros.core.registry`): its scenario section (the keys
of docs/flexible.md), its build from the run's starting motion, its default integrator, its topic
(``/tether/shape``) and burst of shapes, and what the controller node measures of its state.

The model's numerics (scipy, the kernels) are imported by the functions that use them: the scenario schema
reads this module, and loading a scenario stays light.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import TYPE_CHECKING, Annotated, Any, Literal

from pydantic import Field, model_validator

from tether_ros.core.lumped.cut_rule import lumped_cuts
from tether_ros.core.lumped.settings import LumpedSettings
from tether_ros.core.run.bursts import ShapeBurst
from tether_ros.core.scenario.bounds import (
    MAX_DAMPING_RATIO,
    MAX_ROOT_DAMPING_NMSPRAD,
    MAX_ROOT_STIFFNESS_NMPRAD,
    MAX_SEGMENTS,
    MAX_STRENGTH_PA,
    MAX_YOUNGS_MODULUS_PA,
    MIN_YOUNGS_MODULUS_PA,
)
from tether_ros.core.scenario.sections import KeyedValueError, Tether
from tether_ros.core.spec import ModelSpec

if TYPE_CHECKING:
    from tether_ros.core.physics.model import Configuration
    from tether_ros.core.records.start import StartingMotion
    from tether_ros.core.run.feedback import ControlInputs
    from tether_ros.core.run.plant import Plant

SHAPE_TOPIC = "shape"
"""The key of the topic only this model publishes, ``/tether/shape`` (``tether_ros.topics.MODEL_TOPICS``)."""

LUMPED_INTEGRATOR_DEFAULT: dict[str, Any] = {"method": "CVODE_BDF", "rtol": 1e-9, "atol": 1e-7, "linear_solver": "band"}
"""The integrator of a lumped tether whose scenario has no ``integrator`` section (docs/flexible.md section 7):
its default root clamps are too stiff for the rigid model's DOP853 at 1e-10; CVODE's BDF takes the model's
analytic Jacobian. Chosen by measurement (``benchmarks/bench_lumped.py``, compiled kernels): the fastest of the
candidates that keep the node offsets within 1e-3 of the half-length and the thrown payloads' apogees within
1e-4 of a reference at rtol 1e-10, on the benchmark's day (2.9 times Radau at 1e-6, the default before) and a
900 s demo_flexible with its throw (1.5 times); at 1e-6 it was 3.8 and 5.2 times faster but 2.4 km off on the
day's nodes and 7e-3 on the demo's apogee. Its band solver (the layout's band, ``LumpedPlant.bandwidths``) costs
a step as much as its dense LU at N = 10 (within the machine's load), 1.1 to 1.4 times less at N = 20 (the
shipped scenarios' N) and 6.3 times less at N = 100, on the same steps (``bench_lumped.py banded``)."""


class LumpedTether(Tether):
    """A lumped-mass tether (docs/flexible.md: point masses joined by elastic segments); each key left out
    (None) takes the model's default (:class:`~tether_ros.core.lumped.settings.LumpedSettings`: 10 segments,
    no damping), but the modulus, which it needs."""

    model: Literal["lumped"]
    segments: Annotated[int, Field(le=MAX_SEGMENTS)] | None = None
    """Segments per sub-span (N); the model's default (10) when left out."""
    youngs_modulus: (
        Annotated[float, Field(ge=MIN_YOUNGS_MODULUS_PA, le=MAX_YOUNGS_MODULUS_PA, allow_inf_nan=False)] | None
    ) = None
    """Pa, required."""
    damping_ratio: Annotated[float, Field(le=MAX_DAMPING_RATIO, allow_inf_nan=False)] | None = None
    """Of each segment's own oscillator; the model's default (0, no damping) when left out."""
    root_stiffness: Annotated[float, Field(le=MAX_ROOT_STIFFNESS_NMPRAD, allow_inf_nan=False)] | None = None
    """N m/rad, the root clamp's spring; the model's default when left out."""
    root_damping: Annotated[float, Field(le=MAX_ROOT_DAMPING_NMSPRAD, allow_inf_nan=False)] | None = None
    """N m s/rad, the root clamp's damper; the model's default when left out."""
    break_at_strength: bool | None = None
    """A segment whose stress reaches the line's strength breaks there and then, as a cut (docs/flexible.md
    section 3); off when left out (None, as another model's scenario leaves it): the line then carries any
    tension."""
    strength: Annotated[float, Field(gt=0.0, le=MAX_STRENGTH_PA, allow_inf_nan=False)] | None = None
    """Pa, what the line breaks at (with ``break_at_strength``); the taper's strength when left out."""

    @model_validator(mode="after")
    def _a_modulus(self) -> LumpedTether:
        if self.youngs_modulus is None:
            raise KeyedValueError(
                "youngs_modulus", "missing required key: a lumped tether (model: lumped) needs its modulus, Pa"
            )
        if self.break_at_strength and self.strength is None and self.taper is None:
            raise KeyedValueError(
                "strength", "missing: break_at_strength needs the line's strength, Pa (or a taper, whose it takes)"
            )
        if self.strength is not None and not self.break_at_strength:
            raise KeyedValueError(
                "strength", "is read only with break_at_strength: true (the stress a segment breaks at)"
            )
        return self

    @property
    def breaking_stress(self) -> float | None:
        """Pa, the stress a segment breaks at: None unless ``break_at_strength``."""
        if not self.break_at_strength:
            return None
        if self.strength is not None:
            return self.strength
        assert self.taper is not None  # _a_modulus
        return self.taper.strength

    def settings(self) -> LumpedSettings:
        """The model's settings: the keys the scenario gives, the model's defaults for the others."""
        own = (name for name in type(self).model_fields if name not in {*Tether.model_fields, *BREAK_KEYS})
        keys = {key: value for key in own if (value := getattr(self, key)) is not None}
        return LumpedSettings(**keys, breaking_stress=self.breaking_stress)


BREAK_KEYS = ("break_at_strength", "strength")
"""The section's keys that make :attr:`LumpedSettings.breaking_stress`."""


def build(section: LumpedTether, configuration: Configuration, start: StartingMotion) -> tuple[Plant[Any], Any]:
    """The lumped plant, its tether straight along ``start`` and pre-stretched."""
    from tether_ros.core.lumped.plant import LumpedPlant

    plant = LumpedPlant.of(configuration, section.settings())
    return plant, plant.initial_state(start)


def measure(configuration: Configuration, fields: Mapping[str, Any]) -> ControlInputs:
    """:func:`~tether_ros.core.lumped.outputs.control_inputs_from_fields`, as the plant measures itself."""
    from tether_ros.core.lumped.outputs import control_inputs_from_fields

    return control_inputs_from_fields(configuration, fields)


def shape_burst(section: LumpedTether) -> ShapeBurst | None:
    """The burst of shapes around events, from the tether's wave transit ``l sqrt(rho / E)``."""
    if section.youngs_modulus is None:
        return None
    return ShapeBurst.for_transit(section.half_length * math.sqrt(section.material_density / section.youngs_modulus))


LUMPED = ModelSpec(
    name="lumped",
    section=LumpedTether,
    build=build,
    measure=measure,
    integrator=LUMPED_INTEGRATOR_DEFAULT,
    topics=(SHAPE_TOPIC,),
    shape_burst=shape_burst,
    cut_rule=lumped_cuts,
)


def segments_given(tether: Tether) -> int | None:
    """The segments a scenario's tether gives: None when it leaves them to the model, or is not lumped."""
    return tether.segments if isinstance(tether, LumpedTether) else None


def modulus_given(tether: Tether) -> float | None:
    """The Young's modulus a scenario's tether gives, Pa: None when it is not lumped."""
    return tether.youngs_modulus if isinstance(tether, LumpedTether) else None
