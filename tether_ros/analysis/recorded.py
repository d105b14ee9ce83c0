"""What a bag says about the run that made it: its scenario, whether it is complete, the names of its bodies."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from tether_ros.bags.metadata import RUN_STATUS_KEY, RUN_STOP_REASON_KEY
from tether_ros.bags.reader import BagReader
from tether_ros.core.scenario.schema import ScenarioError, read_yaml

from .diagnostics import CheckRecord, early_end, read_diagnostics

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


EARLY_END_WORDS = {
    "end_stop": "end stop",
    "event_refused": "event refused",
    "integration_failed": "integration failed",
    "tether_broken": "the tether broke: none of it is left",
}
"""The early ends a run reports itself (:class:`~tether_ros.core.run.loop.RunStatus`), in words."""
INTERRUPTED = "interrupted"
"""The headless runner's status of a run a signal stopped (``tether_ros.runner.headless.INTERRUPTED_STATUS``)."""


@dataclass(frozen=True)
class Completeness:
    """How far a run got against what its scenario asked for, and how it ended."""

    last_state_s: float
    duration_s: float | None
    """The scenario's duration; None when the bag does not record its scenario."""
    control_step_s: float | None
    status: str | None
    """The run's recorded end (``completed``, ``end_stop``, ...): a headless bag's metadata, or the dynamics
    node's ERROR on /diagnostics; None when neither says."""
    reason: str = ""
    """Why the run ended early, as the run told it ('' when it did not, or the bag does not say)."""

    @property
    def ended_early(self) -> bool:
        """The run itself ended before its duration (an end stop, a refused event, a failed integration): its
        recording is complete, the run was not."""
        return self.status in EARLY_END_WORDS

    @property
    def complete(self) -> bool:
        """Every state the scenario asked for is in the bag."""
        if self.duration_s is None or self.control_step_s is None:
            return True  # nothing to measure against: no claim either way
        return self.last_state_s >= self.duration_s - COMPLETE_TOLERANCE_STEPS * self.control_step_s

    def describe(self) -> str:
        """A line (and the run's reason) for a run that ended early or a recording short of its scenario ('' else)."""
        of = f"of the scenario's {self.duration_s:,.1f} s" if self.duration_s is not None else ""
        if self.ended_early:
            reason = f"\n    the run reported: {self.reason}" if self.reason else ""
            return (
                f"ENDED EARLY ({EARLY_END_WORDS[str(self.status)]}): the run stopped itself, its last state at "
                f"{self.last_state_s:,.1f} s {of}; the recording is complete: every state up to its end is in the "
                f"bag{reason}"
            )
        if self.complete:
            return ""
        line = (
            f"INCOMPLETE: the states end at {self.last_state_s:,.1f} s, short of the scenario's "
            f"{self.duration_s or 0.0:,.1f} s"
        )
        if self.status == INTERRUPTED:
            return f"{line} (the run was interrupted by a signal: the bag holds the steps before it)"
        if self.status and self.status != "completed":
            return f"{line} (the run ended with status {self.status})"
        return f"{line} (the run was interrupted or its recording cut short)"


def completeness(reader: BagReader, last_state_s: float, diagnostics: list[CheckRecord] | None = None) -> Completeness:
    """How the run ended: the headless runner's metadata, else the early end /diagnostics reports (``diagnostics``:
    the bag's, if already read)."""
    scenario = recorded_scenario(reader)
    custom = reader.metadata.custom_data
    status, reason = custom.get(RUN_STATUS_KEY), custom.get(RUN_STOP_REASON_KEY, "")
    if status is None:
        reported = early_end(read_diagnostics(reader) if diagnostics is None else diagnostics)
        if reported is not None:
            status, reason = reported.status, reported.reason
    return Completeness(last_state_s, _number(scenario, "duration"), _number(scenario, "control_step"), status, reason)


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
