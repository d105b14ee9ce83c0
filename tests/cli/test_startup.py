"""`tether --help`, `tether version` and the help of each verb start without the heavy libraries.

matplotlib, pandas, SciPy and Dask take seconds to import on a cold machine; they are imported by the
verbs that use them, when they run. Checked by the modules loaded, not by a time.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPOSITORY_ROOT = Path(__file__).resolve().parents[2]
HEAVY_PACKAGES = ("matplotlib", "pandas", "scipy", "dask", "distributed")
TIMEOUT_S = 60.0

# Runs the tool in a fresh interpreter with its output swallowed, then prints which of the heavy
# packages it imported.
PROBE = """
import contextlib, io, json, sys
from tether_ros.cli.main import main
heavy = json.loads(sys.argv[1])
with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
    try:
        main(sys.argv[2:])
    except SystemExit:
        pass
print(json.dumps(sorted({name.split(".")[0] for name in sys.modules} & set(heavy))))
"""


def heavy_packages_imported_by(*arguments: str) -> list[str]:
    python_path = os.pathsep.join(filter(None, [str(REPOSITORY_ROOT), os.environ.get("PYTHONPATH")]))
    completed = subprocess.run(
        [sys.executable, "-c", PROBE, json.dumps(HEAVY_PACKAGES), *arguments],
        env={**os.environ, "PYTHONPATH": python_path},
        capture_output=True,
        text=True,
        timeout=TIMEOUT_S,
        check=True,
    )
    imported: list[str] = json.loads(completed.stdout)
    return imported


@pytest.mark.parametrize(
    "arguments",
    [
        ["--help"],
        ["version"],
        ["sim", "--help"],
        ["play", "--help"],
        ["bag", "--help"],
        ["bag", "info", "--help"],
        ["sweep", "--help"],
    ],
    ids=" ".join,
)
def test_help_and_version_import_neither_matplotlib_nor_pandas_nor_scipy_nor_dask(arguments: list[str]) -> None:
    assert heavy_packages_imported_by(*arguments) == []


def test_the_probe_sees_a_verb_that_does_import_them() -> None:
    # `bag plot --help` lists the figure names, which are defined next to the matplotlib code.
    assert "matplotlib" in heavy_packages_imported_by("bag", "plot", "--help")
