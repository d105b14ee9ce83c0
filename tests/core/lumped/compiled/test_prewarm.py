"""After ``make build``'s prewarm (``tether_ros.core.lumped.prewarm``), a lumped run compiles no kernel.

The prewarm runs in one fresh interpreter with its own ``NUMBA_CACHE_DIR``; then, in another, shipped lumped
scenarios run through the command line (a capture and a release on DOP853, the stiff one on Radau with the
Jacobian, one on CVODE_BDF with its band solver, and the capture and the CVODE one on a line that watches its
strength), and every top-level kernel's numba statistics must show cache hits and no miss (a miss is a
compilation: a signature the prewarm did not cache).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import yaml

REPOSITORY_ROOT = Path(__file__).resolve().parents[4]
SCENARIOS = REPOSITORY_ROOT / "scenarios"
TIMEOUT_S = 900.0
SHORT_DURATION_S = 30.0
"""Of the Radau and CVODE runs: a few control steps are all the kernels need to be called."""
NEVER_REACHED_PA = 1.0e12
"""Pa, the strength of the line whose strength watch the run evaluates at every solver step (never reached)."""
WATCHED: dict[str, object] = {"break_at_strength": True, "strength": NEVER_REACHED_PA}
TOP_LEVEL_KERNELS = (
    "rhs.right_hand_side", "cvode_callbacks.compiled_callbacks",
    "jacobian.jacobian_entries", "sums.point_sums",
    "dop853_kernels.initial_step", "dop853_kernels.step", "dop853_kernels.dense_polynomial",
    "dop853_kernels.dense_value", "stress.largest_stress",
)  # fmt: skip

# Runs the command line in-process on each scenario (argv[1]: a JSON list of [scenario, output]) with its output
# swallowed, then prints the exit codes and each top-level kernel's cache hits and misses.
PROBE = """
import contextlib, importlib, io, json, sys
from tether_ros.cli.main import main
codes = []
for scenario, output in json.loads(sys.argv[1]):
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        try:
            codes.append(main(["sim", scenario, "--headless", "-q", "-o", output]))
        except SystemExit as exit:
            codes.append(exit.code)
stats = {}
for name in json.loads(sys.argv[2]):
    module, function = name.split(".")
    kernel = getattr(importlib.import_module(f"tether_ros.core.lumped.compiled.{module}"), function)
    if hasattr(kernel, "stats"):
        stats[name] = {"hits": sum(kernel.stats.cache_hits.values()), "misses": sum(kernel.stats.cache_misses.values())}
    else:  # CVODE's C callbacks (numba's cfuncs): each loaded from the cache, or compiled (a miss)
        hits = [callback.cache_hits for callback in kernel()]
        stats[name] = {"hits": sum(hits), "misses": hits.count(0)}
print(json.dumps({"codes": codes, "stats": stats}))
"""


def python(arguments: list[str], cache: Path) -> str:
    python_path = os.pathsep.join(filter(None, [str(REPOSITORY_ROOT), os.environ.get("PYTHONPATH")]))
    completed = subprocess.run(
        [sys.executable, *arguments], env={**os.environ, "PYTHONPATH": python_path, "NUMBA_CACHE_DIR": str(cache)},
        capture_output=True, text=True, timeout=TIMEOUT_S, check=True, cwd=REPOSITORY_ROOT,
    )  # fmt: skip
    return completed.stdout


def variant(name: str, directory: Path, tether: dict[str, object] | None = None, **integrator: str) -> Path:
    """Scenario ``name`` shortened to :data:`SHORT_DURATION_S`, with ``tether``'s and ``integrator``'s keys
    replaced."""
    document = yaml.safe_load((SCENARIOS / f"{name}.yaml").read_text())
    document["duration"] = SHORT_DURATION_S
    document["tether"].update(tether or {})
    document["integrator"] = {**document.get("integrator", {}), **integrator}
    path = directory / f"{name}_{'_'.join([*integrator.values(), *(tether or {})])}.yaml"
    path.write_text(yaml.safe_dump(document))
    return path


def test_a_lumped_run_after_the_prewarm_loads_every_kernel_from_the_cache_and_compiles_none(tmp_path: Path) -> None:
    cache = tmp_path / "numba"
    python(["-m", "tether_ros.core.lumped.prewarm"], cache)
    scenarios = [
        SCENARIOS / "f6_capture_shock.yaml",
        SCENARIOS / "f7_release_recoil.yaml",
        variant("f5_rigid_limit", tmp_path, method="Radau"),
        variant("f3_spin_stretch", tmp_path, method="CVODE_BDF", linear_solver="band"),
        variant("f6_capture_shock", tmp_path, WATCHED),
        variant("f3_spin_stretch", tmp_path, WATCHED, method="CVODE_BDF", linear_solver="band"),
    ]
    runs = [[str(scenario), str(tmp_path / f"bag{number}")] for number, scenario in enumerate(scenarios)]
    result = json.loads(python(["-c", PROBE, json.dumps(runs), json.dumps(TOP_LEVEL_KERNELS)], cache).splitlines()[-1])
    assert result["codes"] == [0] * len(scenarios)
    assert {name: stats["misses"] for name, stats in result["stats"].items()} == dict.fromkeys(TOP_LEVEL_KERNELS, 0)
    assert all(stats["hits"] > 0 for stats in result["stats"].values()), result["stats"]


def test_the_prewarm_first_deletes_the_kernels_cache_files_and_nothing_else(tmp_path: Path) -> None:
    # numba checks a cached kernel against its own file only: a changed helper elsewhere would load old code
    from tether_ros.core.lumped.prewarm import clear_cache

    cache = tmp_path / "__pycache__"
    cache.mkdir()
    kept = [cache / "rhs.cpython-311.pyc", tmp_path / "rhs.py"]
    stale = [cache / "rhs.right_hand_side-81.py311.nbi", cache / "rhs.right_hand_side-81.py311.1.nbc"]
    for path in (*kept, *stale):
        path.write_bytes(b"x")
    assert clear_cache(tmp_path) == len(stale)
    assert [path.exists() for path in stale] == [False, False]
    assert [path.exists() for path in kept] == [True, True]
    assert clear_cache(tmp_path / "absent") == 0
