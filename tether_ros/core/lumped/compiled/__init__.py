"""The lumped model's right-hand side, Jacobian and per-step outputs compiled with numba (issue 25).

Importing this package imports numba (about 0.3 s) and, on a cold cache, compiles the kernels (see
docs/performance.md); the plant imports it only when it is built with the compiled kernels, so the command line's
help, the rigid model and any rigid run never do. The Python kernels (``forces``, ``jacobian``, ``outputs``) stay
the reference the tests compare these with.
"""

from __future__ import annotations

from tether_ros.core.lumped.compiled.bound import (
    CompiledEquations,
    CompiledJacobian,
    compiled_point_sums,
    compiled_solver,
    kernel_data,
)
from tether_ros.core.lumped.compiled.stress import CompiledStress

__all__ = [
    "CompiledEquations", "CompiledJacobian", "CompiledStress", "compiled_point_sums", "compiled_solver", "kernel_data",
]  # fmt: skip
