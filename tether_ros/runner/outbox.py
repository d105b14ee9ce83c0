"""What is published at each step boundary, in order: one list that the dynamics node and headless share.

At the boundary that ends step ``k``: ``/clock`` (every ``clock_every`` steps and at the end), the reports
of the events applied during the step and the bodies they released (each stamped at its own instant), the
state, the orbits of the centre of
mass and the facility every ``orbit_every`` steps, every released body's track and orbit every
``released_every`` steps, and the markers every ``markers_every`` steps (the ``publish`` section of the
scenario). A plant with a shape (the lumped-mass tether) adds ``/tether/shape`` at the start, every
``shape_every`` steps, at the end of a step in which an event was applied and at the last boundary, and
before them the shapes of the step's burst (``shape_burst``: densely around events, stamped at their own
instants inside the step, ``step`` the step they fall in); its markers draw the tether through its nodes.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from tether_ros import convert, topics
from tether_ros.convert import Fields
from tether_ros.core.constants import NANOSECONDS_PER_SECOND
from tether_ros.core.run.loop import Run, RunStatus, StepReport

Message = tuple[topics.Topic, Fields]


def boundary_messages(run: Run, report: StepReport | None = None) -> list[Message]:
    """Messages for the boundary the run is at: the initial state (``report`` None) or the end of a step."""
    time_ns = run.time_ns
    publish = run.setup.settings
    outputs = report.outputs if report is not None else run.outputs()
    # /clock every clock_every steps (gazebo_ros's clock publish_rate), and always at the last boundary, so
    # that simulation time ends where the run does.
    clock_every = publish.clock_every
    last = run.step >= run.setup.step_count or (report is not None and run.status is not RunStatus.RUNNING)
    messages: list[Message] = []
    if run.step % clock_every == 0 or last:
        messages.append((topics.CLOCK, convert.clock_fields(time_ns)))
    if report is not None:
        for event in report.events:
            messages.append((topics.EVENTS, convert.event_report_fields(event, convert.time_to_ns(event.time))))
        for body in report.released:  # at its release, stamped then (the message's position is at its stamp)
            at_release = body.state_at(body.release_time)
            messages.append(
                (topics.RELEASED, convert.released_fields(at_release, convert.time_to_ns(body.release_time)))
            )
    messages.append((topics.STATE, convert.state_fields(outputs, run.step, time_ns, run.event_count)))
    if run.step % publish.orbit_every == 0:
        messages.append((topics.ORBIT, convert.orbit_fields(outputs.com_orbit, time_ns)))
        messages.append((topics.ORBIT, convert.orbit_fields(outputs.facility_orbit, time_ns)))
    if run.released and run.step % publish.released_every == 0:
        for body in run.released:
            state = body.state_at(time_ns / NANOSECONDS_PER_SECOND)
            messages.append((topics.RELEASED, convert.released_fields(state, time_ns)))
            messages.append((topics.ORBIT, convert.orbit_fields(state.orbit, time_ns)))
    markers_now = run.step % publish.markers_every == 0
    # A plant with a shape (the lumped model's ``shape``); the rigid one has none. getattr, not isinstance
    # with a runtime-checkable protocol: that costs 10 us a boundary, on the lockstep loop's path.
    shape_of: Callable[[Any], Any] | None = getattr(run.plant, "shape", None)
    shape = None
    if shape_of is not None:
        for sample in report.samples if report is not None else ():
            sample_shape = getattr(sample.plant, "shape")(sample.state)  # noqa: B009 (as shape_of above)
            sample_ns = convert.time_to_ns(sample.state.time)
            messages.append((topics.SHAPE, convert.shape_fields(sample_shape, run.step, sample_ns)))
        event_step = report is not None and bool(report.events)
        shape_now = run.step % publish.shape_every == 0 or last or event_step
        shape = shape_of(run.state) if shape_now or markers_now else None
        if shape_now:
            messages.append((topics.SHAPE, convert.shape_fields(shape, run.step, time_ns)))
    if markers_now:
        points = None if shape is None else shape.positions
        messages.append((topics.MARKERS, convert.marker_fields(outputs, time_ns, tether_points=points)))
    return messages
