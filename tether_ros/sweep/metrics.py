"""Named metric extractors, run on each finished case: a name in a sweep's ``metrics`` adds its columns.

Every extractor reads the case's messages (kept in memory as the run writes them: the same columns as its
bag's, which `tether bag summary` reads; :data:`METRIC_TOPICS` says which) and returns plain Python values
(float, bool, str), so a row is JSON as it is and Parquet once tabulated. A value the
run does not define (the reset time of a run that never settles, the orbit of a body never released)
is left out of the row, which pandas shows as missing. Columns of one event or body carry its name in
brackets, as paths do: ``com_after[catch].apogee_radius``, ``released[throw.end2].c3``.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import cached_property, partial
from pathlib import Path
from typing import TYPE_CHECKING, Any

from tether_ros.bags import topics as topic_names
from tether_ros.sweep.errors import SweepError

if TYPE_CHECKING:  # numpy and the bag readers are imported where a metric is computed, on the workers
    from tether_ros.bags.tables import TopicTable
    from tether_ros.core.scenario.schema import Scenario
    from tether_ros.runner.headless import RunSummary
    from tether_ros.runner.message_log import MessageLog

MetricValue = float | bool | str
Row = dict[str, MetricValue]

ORBIT_ELEMENTS = ("semi_major_axis", "eccentricity", "perigee_radius", "apogee_radius", "period", "c3")
RELEASED_ELEMENTS = ("perigee_radius", "apogee_radius", "c3", "escape")
RIGID_TWIN_METRIC = "rigid_twin_orbits"
RIGID_RELEASED = "rigid_released"
"""The rigid twin's released bodies' columns: ``rigid_released[throw.end2].apogee_radius``."""
LOSS_KIND = 1
"""PayloadEventRequest.KIND_LOSS, as reports carry it."""
LINE_CUT_METRIC = "line_cut"
PEAK_STRESS_METRIC = "peak_stress"


class RigidTwinError(SweepError):
    """The case's rigid twin could not be run (the rigid model refuses its scenario, or its run failed)."""


@dataclass
class FinishedRun:
    """A case after its run: its scenario, the runner's summary and its topics' tables (read on demand, once)."""

    scenario: Scenario
    summary: RunSummary
    read: Callable[[str], TopicTable]
    """A topic's table: the run's :class:`~tether_ros.runner.message_log.MessageLog`'s (:meth:`from_log`, what a
    case reads) or its bag's (:meth:`from_bag`): the same columns."""
    twin_document: Mapping[str, Any] | None = None
    """The scenario of the case's rigid twin (``rigid_twin.shift`` applied); None: the case's own."""
    _tables: dict[str, TopicTable] = field(default_factory=dict)

    @classmethod
    def from_log(
        cls, scenario: Scenario, summary: RunSummary, log: MessageLog, twin_document: Mapping[str, Any] | None = None
    ) -> FinishedRun:
        return cls(scenario, summary, log.table, twin_document)

    @classmethod
    def from_bag(cls, scenario: Scenario, summary: RunSummary, bag: Path) -> FinishedRun:
        from tether_ros.bags.tables import read_topic

        return cls(scenario, summary, partial(read_topic, bag))

    def topic(self, name: str) -> TopicTable:
        if name not in self._tables:
            self._tables[name] = self.read(name)
        return self._tables[name]

    @cached_property
    def states(self) -> TopicTable:
        return self.topic(topic_names.STATE)


def com_orbit_after_events(run: FinishedRun) -> Row:
    """The centre of mass's osculating elements just after each event (or group), by its report's id."""
    events = run.topic(topic_names.EVENTS)
    row: Row = {}
    for index, event_id in enumerate(events["id"]):
        for element in ORBIT_ELEMENTS:
            row[f"com_after[{event_id}].{element}"] = float(events[f"com_orbit_after.{element}"][index])
    return row


def released_orbits(run: FinishedRun) -> Row:
    """Each released body's orbit at its release: perigee, apogee, C3 and whether it escapes."""
    released = run.topic(topic_names.RELEASED)
    row: Row = {}
    for index, body_id in enumerate(released["id"]):
        prefix = f"released[{body_id}]"
        if f"{prefix}.c3" in row:
            continue  # later samples of the same body: two-body propagation, the same orbit
        for element in RELEASED_ELEMENTS:
            value = released[f"orbit.{element}"][index]
            row[f"{prefix}.{element}"] = bool(value) if element == "escape" else float(value)
    return row


def rigid_twin_orbits(run: FinishedRun) -> Row:
    """The released bodies' orbits of the case's scenario run again on the rigid model (its rigid twin, as
    ``tether bag summary`` tells a flexible run against it; the sweep's ``rigid_twin.shift`` applied):
    ``released_orbits``' columns for the rigid line, beside the stretched line's."""
    from tether_ros.analysis.rigid_twin import TwinNotRunError, rigid_twin
    from tether_ros.core.scenario.schema import read_yaml, scenario_to_yaml

    document = run.twin_document
    if document is None:
        document = read_yaml(scenario_to_yaml(run.scenario), "the case's scenario")
    try:
        twin = rigid_twin(document, max_steps=None)
    except TwinNotRunError as error:
        raise RigidTwinError(f"rigid_twin_orbits: {error}") from None
    row: Row = {}
    for body in twin.bodies.values():
        prefix = f"{RIGID_RELEASED}[{body.body_id}]"
        values = (float(body.perigee_m), float(body.apogee_m), float(body.c3), bool(body.escape))
        row.update({f"{prefix}.{element}": value for element, value in zip(RELEASED_ELEMENTS, values, strict=True)})
    return row


def reset_time(run: FinishedRun) -> Row:
    """s from the last loss (or t = 0) until the COM offset stays within controller.axial_reset.tolerance."""
    import numpy as np

    states = run.states
    time_s, offset = states["time_s"], states["com_offset"]
    events = run.topic(topic_names.EVENTS)
    losses = [float(t) for t, kind in zip(events["time"], events["kind"], strict=True) if int(kind) == LOSS_KIND]
    start = max(losses, default=0.0)
    outside = np.nonzero(np.abs(offset) > run.scenario.controller.axial_reset.tolerance)[0]
    if len(outside) == 0:
        return {"reset_time": max(0.0, float(time_s[0]) - start)}
    last = int(outside[-1])
    if last + 1 >= len(time_s):
        return {}  # never settled within the run
    return {"reset_time": float(time_s[last + 1]) - start}


def max_abs_z(run: FinishedRun) -> Row:
    """m, the largest excursion of the facility along the tether."""
    import numpy as np

    return {"max_abs_z": float(np.max(np.abs(run.states["z"])))}


def max_root_load(run: FinishedRun) -> Row:
    """N and Pa, the largest root load and stress of either sub-span."""
    import numpy as np

    states = run.states
    return {
        "max_root_load": float(max(np.max(states["end1_root_load"]), np.max(states["end2_root_load"]))),
        "max_root_stress": float(max(np.max(states["end1_root_stress"]), np.max(states["end2_root_stress"]))),
    }


def energy_balance(run: FinishedRun) -> Row:
    """The largest ``|E - E_k - (W - W_k)| / |E_k|`` between events, from the first state ``k`` after each
    event (W: motor and axial work); events themselves change the energy by what the payloads bring or take."""
    import numpy as np

    states = run.states
    energy = states["total_energy"]
    work = states["motor_work"] + states["axial_work"]
    counts = states["event_count"]
    worst = 0.0
    for count in np.unique(counts):
        index = np.nonzero(counts == count)[0]
        first = int(index[0])
        residual = np.abs(energy[index] - energy[first] - (work[index] - work[first])) / abs(energy[first])
        worst = max(worst, float(np.max(residual)))
    return {"energy_balance": worst}


def final_spin_rate(run: FinishedRun) -> Row:
    """rad/s, the inertial spin rate of the last state."""
    return {"final_spin_rate": float(run.states["spin_rate"][-1])}


def line_cut(run: FinishedRun) -> Row:
    """Whether the run's line was cut (any applied ``sever``), whether it broke (a ``sever`` the scenario did
    not schedule: the model's own, a break at strength), and the first cut's time (s; missing when none)."""
    from tether_ros.core.physics.event_specs import EventKind, Sever

    events = run.topic(topic_names.EVENTS)
    cuts = [(float(t), str(i)) for t, i, kind in zip(events["time"], events["id"], events["kind"], strict=True)
            if int(kind) == EventKind.SEVER]  # fmt: skip
    severs = [event for event in run.scenario.events if isinstance(event.core(), Sever)]
    scheduled = {name for event in severs for name in (event.id, event.group) if name}
    row: Row = {"line_cut": bool(cuts), "line_broke": any(event_id not in scheduled for _, event_id in cuts)}
    if cuts:
        row["first_cut_time"] = min(time for time, _ in cuts)
    return row


def breaking_stress(scenario: Scenario) -> float | None:
    """Pa, the stress the scenario's line breaks at (``tether.break_at_strength``); None: it does not break."""
    from tether_ros.core.lumped.spec import LumpedTether

    tether = scenario.tether
    return tether.breaking_stress if isinstance(tether, LumpedTether) else None


def peak_stress(run: FinishedRun) -> Row:
    """How near the line came to breaking: its largest segment stress over the strength it breaks at (1: it
    broke), that stress (Pa) and when (s; a break's: the first), as the run's strength watch saw them at the
    solver's steps (``core/run/breaking.py``, ``StrengthPeak``). Missing for a line that does not break at its
    strength."""
    peak, strength = run.summary.strength_peak, breaking_stress(run.scenario)
    if peak is None or strength is None:
        return {}
    return {"peak_stress_ratio": peak.ratio, "peak_stress": peak.ratio * strength, "peak_stress_time": peak.time}


def ended_early(run: FinishedRun) -> Row:
    """Whether the run stopped before its duration (an end stop, a refused event), and why."""
    from tether_ros.core.run.loop import RunStatus

    return {"ended_early": run.summary.status is not RunStatus.COMPLETED, "stop_reason": run.summary.stop_reason}


METRICS: dict[str, Callable[[FinishedRun], Row]] = {
    "com_orbit_after_events": com_orbit_after_events,
    "released_orbits": released_orbits,
    RIGID_TWIN_METRIC: rigid_twin_orbits,
    "reset_time": reset_time,
    "max_abs_z": max_abs_z,
    "max_root_load": max_root_load,
    "energy_balance": energy_balance,
    "final_spin_rate": final_spin_rate,
    LINE_CUT_METRIC: line_cut,
    PEAK_STRESS_METRIC: peak_stress,
    "ended_early": ended_early,
}
"""Metric name (as a sweep file lists it) to its extractor; docs/sweeps.md lists their columns."""

METRIC_COLUMNS: dict[str, tuple[str, ...]] = {
    "com_orbit_after_events": (r"com_after\[.*\]\..*",),
    "released_orbits": (r"released\[.*\]\..*",),
    RIGID_TWIN_METRIC: (rf"{RIGID_RELEASED}\[.*\]\..*",),
    "reset_time": ("reset_time",),
    "max_abs_z": ("max_abs_z",),
    "max_root_load": ("max_root_load", "max_root_stress"),
    "energy_balance": ("energy_balance",),
    "final_spin_rate": ("final_spin_rate",),
    LINE_CUT_METRIC: ("line_cut", "line_broke", "first_cut_time"),
    PEAK_STRESS_METRIC: ("peak_stress_ratio", "peak_stress", "peak_stress_time"),
    "ended_early": ("ended_early", "stop_reason"),
}
"""Metric name to the columns it writes, as regular expressions matched whole (a parameter must not be named
like one: its values would overwrite the metric's in the row)."""

METRIC_TOPICS: dict[str, tuple[str, ...]] = {
    "com_orbit_after_events": (topic_names.EVENTS,),
    "released_orbits": (topic_names.RELEASED,),
    RIGID_TWIN_METRIC: (),
    "reset_time": (topic_names.STATE, topic_names.EVENTS),
    "max_abs_z": (topic_names.STATE,),
    "max_root_load": (topic_names.STATE,),
    "energy_balance": (topic_names.STATE,),
    "final_spin_rate": (topic_names.STATE,),
    LINE_CUT_METRIC: (topic_names.EVENTS,),
    PEAK_STRESS_METRIC: (),
    "ended_early": (),
}
"""Metric name to the topics it reads: a case keeps only these in memory."""


def metric_topics(names: list[str]) -> list[str]:
    """The topics the named metrics read, each once, in a fixed order."""
    return list(dict.fromkeys(topic for name in names for topic in METRIC_TOPICS[name]))


COLUMN_UNITS: tuple[tuple[str, str], ...] = (
    (r".*\.(semi_major_axis|perigee_radius|apogee_radius)", "m"),
    (r".*\.period", "s"),
    (r".*\.c3", "m²/s²"),
    (r"reset_time", "s"),
    (r"max_abs_z", "m"),
    (r"max_root_load", "N"),
    (r"max_root_stress", "Pa"),
    (r"final_spin_rate", "rad/s"),
    (r"first_cut_time", "s"),
    (r"peak_stress", "Pa"),
    (r"peak_stress_time", "s"),
)
"""A metric column's unit, by regular expression matched whole (columns not listed have none: eccentricity,
energy_balance, flags and reasons)."""


def unit_of(column: str) -> str:
    """The unit of a metric's column (SI, as the bag's), or "" for a number without one."""
    return next((unit for pattern, unit in COLUMN_UNITS if re.fullmatch(pattern, column)), "")


def metric_of_column(column: str, names: list[str]) -> str | None:
    """The metric of ``names`` that writes a column named ``column``, if any."""
    return next(
        (name for name in names if any(re.fullmatch(pattern, column) for pattern in METRIC_COLUMNS[name])), None
    )


def extract(run: FinishedRun, names: list[str]) -> Row:
    """Every column of the named metrics, in their order."""
    row: Row = {}
    for name in names:
        row.update(METRICS[name](run))
    return {key: value for key, value in row.items() if not (isinstance(value, float) and math.isnan(value))}
