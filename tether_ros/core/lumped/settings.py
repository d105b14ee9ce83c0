"""The lumped-mass model's own parameters (docs/flexible.md sections 1 and 2), validated at the boundary."""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum

from tether_ros.core.errors import ParameterError

DEFAULT_SEGMENTS = 10
"""Segments per sub-span when a scenario does not say (flexible.md section 1)."""


class LumpedKernels(StrEnum):
    """Which kernels compute the lumped model's right-hand side, Jacobian and per-step outputs."""

    COMPILED = "compiled"
    """numba's (``core/lumped/compiled``), the default: a right-hand side 14 to 28 times cheaper a call, a dense
    Jacobian 35 to 70 times; the Python path's numbers to 1e-12 (docs/flexible.md section 7)."""
    PYTHON = "python"
    """The numpy reference (``forces``, ``jacobian``, ``outputs``): the tests and the benchmark compare with it."""


class LumpedParameterError(ParameterError):
    """A lumped-model parameter is unusable, or the model does not support what a scenario asks of it.

    ``parameter`` is the scenario key (``tether.segments``, ``actuators.motor_reaction``, ...).
    """


def _number(parameter: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise LumpedParameterError(parameter, value, "must be a finite number")
    return float(value)


@dataclass(frozen=True)
class LumpedSettings:
    """How a tether is lumped and how stiff and damped it is."""

    segments: int = DEFAULT_SEGMENTS
    """Segments per sub-span, N >= 1."""
    youngs_modulus: float = math.nan
    """Pa, E of the tether material (a braided line's effective modulus is about half its fibre's); required
    (the NaN default only lets the fields keep the order of the scenario's keys)."""
    damping_ratio: float = 0.0
    """Of each segment's own oscillator, ``c_k = 2 zeta sqrt(EA_k / L0 m_k)``; 0 for none."""
    root_stiffness: float | None = None
    """N m/rad, of each root clamp; None: :func:`~tether_ros.core.lumped.chain.default_root_stiffness`."""
    root_damping: float | None = None
    """N m s/rad, of each root clamp; None: :func:`~tether_ros.core.lumped.chain.default_root_damping`, which
    damps the rotor and the root segments' swing on the clamps (give 0 for an undamped clamp)."""
    breaking_stress: float | None = None
    """Pa, the stress at which a segment breaks (``tether.break_at_strength``, :mod:`~.strength`); None: never."""

    def __post_init__(self) -> None:
        segments = self.segments
        if isinstance(segments, bool) or not isinstance(segments, int):
            raise LumpedParameterError("tether.segments", segments, "must be an integer")
        if segments < 1:
            raise LumpedParameterError("tether.segments", segments, "must be >= 1")
        if isinstance(self.youngs_modulus, float) and math.isnan(self.youngs_modulus):
            raise LumpedParameterError(
                "tether.youngs_modulus", self.youngs_modulus, "required: the material's modulus, Pa"
            )
        if _number("tether.youngs_modulus", self.youngs_modulus) <= 0.0:
            raise LumpedParameterError("tether.youngs_modulus", self.youngs_modulus, "must be > 0")
        if _number("tether.damping_ratio", self.damping_ratio) < 0.0:
            raise LumpedParameterError("tether.damping_ratio", self.damping_ratio, "must be >= 0")
        if self.root_stiffness is not None and _number("tether.root_stiffness", self.root_stiffness) <= 0.0:
            raise LumpedParameterError("tether.root_stiffness", self.root_stiffness, "must be > 0")
        if self.root_damping is not None and _number("tether.root_damping", self.root_damping) < 0.0:
            raise LumpedParameterError("tether.root_damping", self.root_damping, "must be >= 0")
        if self.breaking_stress is not None and not _number("tether.break_at_strength", self.breaking_stress) > 0.0:
            raise LumpedParameterError("tether.break_at_strength", self.breaking_stress, "needs a strength > 0, Pa")
