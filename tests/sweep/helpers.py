"""Small sweep files for the tests: S6 cut to a few tens of simulated seconds (a tenth of a second a case)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

REPOSITORY_ROOT = Path(__file__).resolve().parents[2]
S6_SCENARIO = REPOSITORY_ROOT / "scenarios" / "s6_loss_circular_50.yaml"


def small_sweep(**changes: Any) -> dict[str, Any]:
    """A sweep of S6 cut to 30 s: the fraction lost on a list, the drive's force drawn (seeded)."""
    document: dict[str, Any] = {
        "name": "small",
        "base": str(S6_SCENARIO),
        "overrides": {"duration": 30.0},
        "parameters": [
            {"path": "events[loss_end2].fraction", "name": "fraction", "values": [0.1, 0.5]},
            {"path": "actuators.force_max", "name": "force_max", "uniform": {"low": 3000.0, "high": 9000.0}},
        ],
        "samples": 2,
        "seed": 11,
        "metrics": ["max_abs_z", "final_spin_rate", "com_orbit_after_events", "ended_early"],
    }
    document.update(changes)
    return document


def write_sweep(directory: Path, document: dict[str, Any], name: str = "sweep.yaml") -> Path:
    path = directory / name
    path.write_text(yaml.safe_dump(document, sort_keys=False), encoding="utf-8")
    return path
