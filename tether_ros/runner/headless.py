"""Headless mode: the whole scenario in one process on the core, no DDS, into a bag of the same topics.

It follows the lockstep protocol of the nodes exactly, so a headless bag decodes to the same state
messages as one recorded through DDS: at each step boundary the state and orbit of step ``k`` are
written (and ``/clock``), then the controller's command for step ``k + 1``, stamped at the same instant.
A live view (``tether sim --headless --foxglove``) is handed every message's bytes as they are written, the
run's topics whether recorded or not, and a pacer holds each boundary to its wall time.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from contextlib import nullcontext
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from tether_ros import cdr, convert, topics
from tether_ros.bags.errors import BagExistsError
from tether_ros.bags.metadata import RUN_MODE_KEY, RUN_STATUS_KEY, RUN_STOP_REASON_KEY, SCENARIO_KEY, SCENARIO_NAME_KEY
from tether_ros.bags.writer import BagWriter, WriterOptions
from tether_ros.core.constants import NANOSECONDS_PER_SECOND
from tether_ros.core.enumerations import EVENT_KINDS
from tether_ros.core.records.controls import Controls
from tether_ros.core.run.breaking import StrengthPeak
from tether_ros.core.run.build import build_run
from tether_ros.core.run.control import Controller
from tether_ros.core.run.loop import EventRefusal, Run, RunStatus, stop_description
from tether_ros.core.scenario.schema import Scenario, scenario_to_yaml
from tether_ros.runner import outbox
from tether_ros.runner.message_log import MessageLog
from tether_ros.runner.pacing import Pacer
from tether_ros.runner.progress import Progress

INTERRUPTED_STATUS = "interrupted"
MessageSink = Callable[[str, bytes], None]
"""Given each message's topic and CDR bytes as it is written (a live view's ``log``)."""


@dataclass(frozen=True)
class RunSummary:
    bag_dir: Path | None
    """None: a run without a bag (its messages kept in memory, or none)."""
    status: RunStatus
    steps: int
    simulated_s: float
    wall_s: float
    nfev: int
    events: int
    message_count: int
    """Messages written to the bag (0 without one)."""
    refusals: tuple[EventRefusal, ...] = ()
    stop_reason: str = ""
    """Why the run ended early, for the user ('' when it completed)."""
    interrupted: bool = False
    """A signal (Ctrl-C, SIGTERM) ended the run; the bag holds the steps before it, and is closed."""
    strength_peak: StrengthPeak | None = None
    """The largest stress over strength the run's strength watch saw (``core/run/breaking.py``); None: the line
    does not break at its strength (``tether.break_at_strength`` off, or the rigid model)."""

    @property
    def real_time_factor(self) -> float:
        return self.simulated_s / self.wall_s if self.wall_s > 0 else float("inf")


def writer_options(scenario: Scenario, mode: str) -> WriterOptions:
    record = scenario.record
    return WriterOptions(
        compression=record.compression,
        max_file_size_bytes=int(record.split_size or 0),
        max_file_duration_ns=round((record.split_duration or 0.0) * NANOSECONDS_PER_SECOND),
        custom_data={
            SCENARIO_KEY: scenario_to_yaml(scenario),
            SCENARIO_NAME_KEY: scenario.name,
            RUN_MODE_KEY: mode,
        },
    )


def scheduled_requests(scenario: Scenario) -> list[outbox.Message]:
    """The scenario's events as requests, as capture_event_node publishes them at start."""
    return [(topics.EVENT_REQUESTS, convert.event_request_fields(event, 0)) for event in scenario.events]


def recorded_topics(scenario: Scenario) -> tuple[topics.Topic, ...]:
    """The run's topics (a rigid tether has no shape) that ``record.topics`` keeps."""
    wanted = scenario.record.topics
    return tuple(topic for topic in topics.run_topics(scenario.tether.model) if wanted == "all" or topic.name in wanted)


class _Recorder:
    """Serialises message fields and writes them, skipping topics the scenario leaves out of the bag.

    ``log`` (a sweep case's) keeps the fields of its topics as they are, before any encoding, bag or none.

    Messages are packed by :mod:`tether_ros.cdr`, as the dynamics and controller nodes publish them: the
    same bytes. ``on_message`` gets every topic of the run, as the nodes publish them all whatever is recorded.
    """

    def __init__(
        self,
        bag: BagWriter | None,
        scenario: Scenario,
        on_message: MessageSink | None = None,
        log: MessageLog | None = None,
    ) -> None:
        self.bag = bag
        self.topics = {topic.name: topic for topic in recorded_topics(scenario)} if bag is not None else {}
        self.on_message = on_message
        self.log = log
        encoded = topics.run_topics(scenario.tether.model) if on_message is not None else self.topics.values()
        self.encoders = {topic.name: cdr.encoder(topic.type_name) for topic in encoded}
        if bag is not None:
            for topic in self.topics.values():
                bag.add_topic(topic.name, topic.type_name, [topic.qos])

    def write(self, topic: topics.Topic, fields: dict[str, Any], log_time_ns: int) -> None:
        if self.log is not None:
            self.log.write(topic, fields, log_time_ns)
        encoder = self.encoders.get(topic.name)
        if encoder is None:
            return
        data = encoder(fields)
        if self.bag is not None and topic.name in self.topics:
            stamp = fields.get("header", {}).get("stamp")
            publish_ns = log_time_ns if stamp is None else stamp["sec"] * NANOSECONDS_PER_SECOND + stamp["nanosec"]
            self.bag.write(topic.name, data, log_time_ns, publish_ns)
        if self.on_message is not None:
            self.on_message(topic.name, data)  # after the bag: a view never holds up what is recorded


def run_headless(
    scenario: Scenario,
    output: Path | str | None,
    progress: Progress | None = None,
    on_message: MessageSink | None = None,
    pacer: Pacer | None = None,
    log: MessageLog | None = None,
) -> RunSummary:
    """Run ``scenario`` to its end (or an end stop) and write the bag ``output``; refuses an existing bag.

    ``on_message`` is handed every message of the run as it is written; ``pacer`` holds each step boundary
    to its wall time (None: flat out); ``log`` keeps its topics' messages in memory. ``output`` None writes
    no bag (a sweep case whose metrics read ``log``).
    """
    output = Path(output) if output is not None else None
    if output is not None and output.exists():
        raise BagExistsError(output)
    setup = build_run(scenario)
    run = Run(setup)
    controller = Controller(setup.controller)
    started = time.monotonic()
    bag = BagWriter(output, writer_options(scenario, "headless")) if output is not None else None
    refusals: list[EventRefusal] = []
    interrupted = False
    mode = ""
    with bag if bag is not None else nullcontext():
        try:  # from the bag's opening: a signal at any point after it leaves a closed bag that says so
            recorder = _Recorder(bag, scenario, on_message, log)
            for topic, fields in scheduled_requests(scenario) + outbox.boundary_messages(run):
                recorder.write(topic, fields, 0)
            if pacer is not None:
                pacer.wait_until(run.time_ns)  # starts its clock at the first boundary
            while run.status is RunStatus.RUNNING:
                time_ns = run.time_ns
                command = controller.command(run.control_inputs(), setup.settings.control_step)
                mode = command.mode
                recorder.write(topics.COMMAND, convert.command_fields(command, run.step + 1, time_ns), time_ns)
                report = run.advance(Controls(command.motor_torque, command.axial_force))
                if pacer is not None:
                    pacer.wait_until(report.time_ns)
                for topic, fields in outbox.boundary_messages(run, report):
                    recorder.write(topic, fields, report.time_ns)
                for event in report.events:
                    controller.on_event(EVENT_KINDS[event.kind])
                refusals.extend(report.refusals)
                if progress is not None:
                    progress.update(report.time_ns / NANOSECONDS_PER_SECOND, run.event_count)
        except KeyboardInterrupt:
            interrupted = True  # the bag keeps every step written so far and is closed below
        reason = stop_description(run, mode)
        if bag is not None:
            bag.set_custom_data(RUN_STATUS_KEY, INTERRUPTED_STATUS if interrupted else run.status.value)
            if reason:  # only a run that ended early: a completed run's bag is as it was
                bag.set_custom_data(RUN_STOP_REASON_KEY, reason)
    if progress is not None:
        progress.finish(run.time_ns / NANOSECONDS_PER_SECOND, run.event_count)
    return RunSummary(
        bag_dir=output,
        status=run.status,
        steps=run.step,
        simulated_s=run.time_ns / NANOSECONDS_PER_SECOND,
        wall_s=time.monotonic() - started,
        nfev=run.nfev,
        events=run.event_count,
        message_count=bag.message_count if bag is not None else 0,
        refusals=tuple(refusals),
        stop_reason=reason,
        interrupted=interrupted,
        strength_peak=replace(run.strength_peak) if run.strength_peak.seen else None,  # a copy: frozen
    )
