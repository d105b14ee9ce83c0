"""What a bag says about the run that made it: its scenario, whether it is complete, the names of its bodies."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from tether_ros.core.scenario import ScenarioError, read_yaml

from .metadata import RUN_STATUS_KEY
from .reader import BagReader

COMPLETE_TOLERANCE_STEPS = 0.5
"""A run whose last state is within this many control steps of the scenario's duration is complete."""

RecordedScenario = Mapping[str, Any]
"""The recorded scenario as parsed YAML, read leniently: a bag of an older schema still tells what it can."""


def recorded_scenario(reader: BagReader) -> RecordedScenario:
    """The scenario stored in the bag's custom data; empty when it has none or it is not a YAML mapping."""
    try:
        document = read_yaml(reader.scenario_text or "", "the recorded scenario")
    except (ScenarioError, RecursionError):  # nested too deep to parse: nothing can be read of it
        return {}
    return document if isinstance(document, Mapping) else {}


def _number(scenario: RecordedScenario, key: str) -> float | None:
    value = scenario.get(key)
    return float(value) if isinstance(value, int | float) else None


@dataclass(frozen=True)
class Completeness:
    """How far a run got against what its scenario asked for."""

    last_state_s: float
    duration_s: float | None
    """The scenario's duration; None when the bag does not record its scenario."""
    control_step_s: float | None
    status: str | None
    """The run's recorded end (``completed``, ``end_stop``), when the runner stored one."""

    @property
    def complete(self) -> bool:
        if self.duration_s is None or self.control_step_s is None:
            return True  # nothing to measure against: no claim either way
        return self.last_state_s >= self.duration_s - COMPLETE_TOLERANCE_STEPS * self.control_step_s

    def describe(self) -> str:
        """One line for an incomplete run."""
        line = (
            f"INCOMPLETE: the states end at {self.last_state_s:,.1f} s, short of the scenario's "
            f"{self.duration_s or 0.0:,.1f} s"
        )
        if self.status and self.status != "completed":
            return f"{line} (the run ended with status {self.status})"
        return f"{line} (the run was interrupted or its recording cut short)"


def completeness(reader: BagReader, last_state_s: float) -> Completeness:
    scenario = recorded_scenario(reader)
    return Completeness(
        last_state_s,
        _number(scenario, "duration"),
        _number(scenario, "control_step"),
        reader.metadata.custom_data.get(RUN_STATUS_KEY),
    )


def released_body_name(scenario: RecordedScenario, body_id: str, end: int) -> str:
    """The scenario's name for a released body: the id of the release event that threw it.

    The dynamics names a body ``<event or group id>.end<N>``; for a group that is the group's name, which
    says nothing of the payload. The event of that group (or id) at that end is what the scenario calls it.
    """
    source = body_id.removesuffix(f".end{end}")
    events = scenario.get("events")
    if source == body_id or not isinstance(events, list):
        return body_id
    for event in events:
        if not isinstance(event, Mapping) or event.get("kind") == "capture" or event.get("end") != end:
            continue
        if source in (event.get("id"), event.get("group")):
            return str(event["id"])
    return body_id
