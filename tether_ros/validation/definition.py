"""A validation case as the report runs it: the runs it needs and how their bags are judged."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from tether_ros.validation.checks import CaseResult
from tether_ros.validation.data import RunSet
from tether_ros.validation.runs import RunSpec


@dataclass(frozen=True)
class CaseDefinition:
    case_id: str
    run_specs: Callable[[Path], tuple[RunSpec, ...]]
    """From the scenario directory; runs shared between cases have the same key and are run once."""
    evaluate: Callable[[RunSet, Path], CaseResult]
    """From the runs' bags, writing its figures into the given directory."""
