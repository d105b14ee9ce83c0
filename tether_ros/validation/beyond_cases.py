"""The cases from outside the three papers (docs/validation.md, "Beyond the papers"), in the report's order."""

from __future__ import annotations

from tether_ros.validation import (
    beyond_break,
    beyond_cut,
    beyond_flexible,
    beyond_libration,
    beyond_release,
    beyond_taper,
    beyond_throw,
)
from tether_ros.validation.definition import CaseDefinition

CASES: tuple[CaseDefinition, ...] = (
    *beyond_release.CASES,
    *beyond_libration.CASES,
    *beyond_taper.CASES,
    *beyond_throw.CASES,
    *beyond_flexible.CASES,
    *beyond_break.CASES,
    *beyond_cut.CASES,
)
ORDER: tuple[str, ...] = tuple(case.case_id for case in CASES)
