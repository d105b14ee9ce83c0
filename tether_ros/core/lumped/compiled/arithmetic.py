"""How the lumped model's kernels are compiled, the one piece of arithmetic they must copy from numpy, and the
geometry the right-hand side and the Jacobian both read from a state.

Every kernel is compiled with :data:`kernel`: cached on disk (``cache=True``; where, see docs/performance.md),
no fast-math (the operations are IEEE's, in the order written, so that they agree with the Python reference to
the last bits wherever the Python side is not a BLAS reduction), no bounds checks, and numpy's error model
(a division by zero gives inf or nan, as the Python path's numpy arrays do, instead of raising).

A segment's length in the Python right-hand side is numpy's complex ``abs``. numpy computes it with its SIMD
loop, ``larger * sqrt(fma(ratio, ratio, 1))`` (``ratio = smaller / larger``), not with C's ``hypot``: the two
differ by an ulp in about 40 % of lengths, and the nodes' accelerations relative to the facility (differences
of accelerations a hundred times larger) turn that ulp into 3e-11 relative. :func:`complex_abs` is numpy's
loop, with a fused multiply-add where numpy's dispatched loop has one (:data:`NUMPY_ABS_FUSED`).

Both kernels take the points' offsets from the facility out of the state vector (:func:`relative_points`) and
each segment's span and its rate from those (:func:`segment_span`), the same operations in the same order.
"""

from __future__ import annotations

import math
import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

import numpy as np
from llvmlite import ir
from numba import cfunc, njit, types
from numba.core import config as numba_config
from numba.extending import intrinsic
from numpy.typing import NDArray

from tether_ros.core.records.arrays import FloatArray

Function = TypeVar("Function", bound=Callable[..., Any])
IntArray = NDArray[np.intp]

KERNEL_OPTIONS: dict[str, Any] = {
    "cache": True,
    "fastmath": False,
    "boundscheck": False,
    "error_model": "numpy",
    "nogil": True,
}
"""The compilation of every lumped kernel (see the module's docstring)."""


NO_CACHE_LOCATION = "no locator available"
"""What numba's ``RuntimeError`` says when no cache directory it knows of can be written."""


def fallback_cache_directory() -> Path:
    """Where the kernels are cached when numba can write neither beside the source (a read-only install) nor in
    the user's cache directory (no writable home): a directory of this user's in the system's temporary one."""
    return Path(tempfile.gettempdir()) / f"tether_ros-numba-{os.getuid() if hasattr(os, 'getuid') else 'user'}"


def kernel(function: Function) -> Function:
    """``function`` compiled with :data:`KERNEL_OPTIONS`, cached where numba can (docs/performance.md).

    numba looks for a cache directory in ``NUMBA_CACHE_DIR``, beside the source, then in the user's cache
    directory, and raises if none can be written; the kernels then take :func:`fallback_cache_directory`, and
    failing that compile on every run without a cache (a second or two), rather than refuse to run.
    """
    compiled: Function = _cached(lambda options: njit(**options)(function))
    return compiled


def c_kernel(signature: Any) -> Callable[[Function], Any]:
    """A decorator: ``function`` as a C function of ``signature`` (numba's ``cfunc``: its ``address`` for C
    callers), compiled and cached as :func:`kernel`."""

    def decorate(function: Function) -> Any:
        return _cached(lambda options: cfunc(signature, **options)(function))

    return decorate


def _cached(compile_with: Callable[[dict[str, Any]], Any]) -> Any:
    """``compile_with(KERNEL_OPTIONS)``, cached where numba can (:func:`kernel`)."""
    try:
        return compile_with(KERNEL_OPTIONS)
    except RuntimeError as error:
        if NO_CACHE_LOCATION not in str(error):
            raise
        directory = fallback_cache_directory()
        try:
            directory.mkdir(mode=0o700, parents=True, exist_ok=True)
            setattr(numba_config, "CACHE_DIR", str(directory))  # noqa: B010 (no attribute in its stubs)
            return compile_with(KERNEL_OPTIONS)
        except (OSError, RuntimeError):
            return compile_with({**KERNEL_OPTIONS, "cache": False})


def _fused_multiply_add(typing_context: Any, a: Any, b: Any, c: Any) -> Any:
    """``a * b + c`` rounded once (LLVM's ``llvm.fma.f64``: the instruction where the CPU has it)."""
    signature = types.float64(types.float64, types.float64, types.float64)

    def generate(context: Any, builder: Any, _signature: Any, arguments: Any) -> Any:
        double = ir.DoubleType()
        function_type = ir.FunctionType(double, [double, double, double])
        function = builder.module.declare_intrinsic("llvm.fma", [double], function_type)
        return builder.call(function, arguments)

    return signature, generate


fused_multiply_add: Any = intrinsic(_fused_multiply_add)
"""``fused_multiply_add(a, b, c)`` in a kernel: ``a * b + c`` rounded once."""


@kernel
def complex_abs(x: float, y: float, fused: bool) -> float:
    """``abs(x + i y)`` as numpy's SIMD loop computes it (finite ``x``, ``y``: the states are checked finite)."""
    a = abs(x)
    b = abs(y)
    larger = max(a, b)
    smaller = min(a, b)
    if larger == 0.0:
        return 0.0
    ratio = smaller / larger
    if fused:
        return math.sqrt(fused_multiply_add(ratio, ratio, 1.0)) * larger
    return math.sqrt(ratio * ratio + 1.0) * larger


PROBE_SEED = 20261224
PROBE_SIZE = 4096


def _numpy_abs_is_fused() -> bool:
    """Whether this numpy's complex ``abs`` rounds ``ratio^2 + 1`` once (an FMA loop) or twice.

    Seeded random numbers: about 0.7 % of them tell the two apart, so the probe's 4,096 decide.
    """
    generator = np.random.default_rng(PROBE_SEED)
    values = generator.standard_normal(PROBE_SIZE) + 1j * generator.standard_normal(PROBE_SIZE)
    re, im = np.abs(values.real), np.abs(values.imag)
    larger, smaller = np.maximum(re, im), np.minimum(re, im)
    ratio = smaller / larger
    unfused = np.sqrt(ratio * ratio + 1.0) * larger
    return bool(np.any(np.abs(values) != unfused))


NUMPY_ABS_FUSED = _numpy_abs_is_fused()
"""True where numpy's complex ``abs`` loop uses a fused multiply-add (x86-64 with FMA3, AArch64)."""


@kernel
def relative_points(y: FloatArray, positions: IntArray, velocities: IntArray, facility: int
                    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:  # fmt: skip
    """Every point's offset from the facility and its rate, (x, y, vx, vy), read from the state ``y`` (the
    facility's own, which the state holds as its absolute position and velocity, are zero)."""
    count = positions.shape[0]
    ox = np.empty(count)
    oy = np.empty(count)
    ovx = np.empty(count)
    ovy = np.empty(count)
    relative_points_into(y, positions, velocities, facility, ox, oy, ovx, ovy)
    return ox, oy, ovx, ovy


@kernel
def relative_points_into(y: FloatArray, positions: IntArray, velocities: IntArray, facility: int, ox: FloatArray,
                         oy: FloatArray, ovx: FloatArray, ovy: FloatArray) -> None:  # fmt: skip
    """:func:`relative_points` into the given vectors (a solver's stages allocate nothing)."""
    for point in range(positions.shape[0]):
        ox[point] = y[positions[point, 0]]
        oy[point] = y[positions[point, 1]]
        ovx[point] = y[velocities[point, 0]]
        ovy[point] = y[velocities[point, 1]]
    ox[facility] = 0.0
    oy[facility] = 0.0
    ovx[facility] = 0.0
    ovy[facility] = 0.0


@kernel
def segment_span(ox: FloatArray, oy: FloatArray, ovx: FloatArray, ovy: FloatArray, segment: int
                 ) -> tuple[float, float, float, float]:  # fmt: skip
    """Segment ``segment``'s span from its inner point to its outer one and the span's rate, (dx, dy, wx, wy)."""
    return (
        ox[segment + 1] - ox[segment], oy[segment + 1] - oy[segment],
        ovx[segment + 1] - ovx[segment], ovy[segment + 1] - ovy[segment],
    )  # fmt: skip
