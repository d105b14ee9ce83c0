"""The standard figures of a run, as PNG files (matplotlib's object API, no pyplot state).

Every time plot carries the applied payload events (``/tether/events``) as dashed lines. A
figure whose topic is not in the bag is skipped with the reason, not an error.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from numpy.typing import NDArray

from . import topics
from .analysis import TopicTable, read_topic
from .errors import BagError
from .reader import BagReader

EARTH_RADIUS_M = 6_371_000.0
METRES_PER_KM = 1_000.0
FIGURE_SIZE_IN = (10.0, 7.5)
DPI = 110
SECONDS_PER = {"s": 1.0, "min": 60.0, "h": 3600.0}
EVENT_COLOUR = "tab:red"


@dataclass(frozen=True)
class PlotResult:
    written: tuple[Path, ...]
    skipped: dict[str, str]  # figure name -> why


class MissingTopicError(Exception):
    """A figure needs a topic that the bag does not have (the figure is skipped)."""


class UnknownFigureError(BagError):
    """A figure name is not one of :data:`FIGURES`."""


@dataclass
class RunData:
    """The topics of one bag, loaded on first use."""

    reader: BagReader
    _tables: dict[str, TopicTable] = field(default_factory=dict)

    def table(self, topic: str) -> TopicTable:
        if topic not in self.reader.topics or self.reader.topics[topic].message_count == 0:
            raise MissingTopicError(f"the bag has no {topic} messages")
        if topic not in self._tables:
            self._tables[topic] = read_topic(self.reader, topic)
        return self._tables[topic]

    def has(self, topic: str) -> bool:
        return topic in self.reader.topics and self.reader.topics[topic].message_count > 0

    @cached_property
    def time_unit(self) -> str:
        duration_s = self.reader.metadata.duration_ns / 1e9
        return "h" if duration_s > 3 * 3600 else "min" if duration_s > 600 else "s"

    def t(self, table: TopicTable) -> NDArray[np.float64]:
        return table.time_s / SECONDS_PER[self.time_unit]

    @cached_property
    def events(self) -> list[tuple[float, str]]:
        """(time in the plot unit, label) of each applied event."""
        if not self.has(topics.EVENTS):
            return []
        table = self.table(topics.EVENTS)
        return [(float(t), str(label)) for t, label in zip(self.t(table), table.column("id"), strict=True)]


def _mark_events(axes: Axes, data: RunData, label: bool) -> None:
    for time, name in data.events:
        axes.axvline(time, color=EVENT_COLOUR, linestyle="--", linewidth=0.8, alpha=0.7)
        if label:
            axes.annotate(
                name, (time, 1.0), xycoords=("data", "axes fraction"), rotation=90, va="top", ha="right", fontsize=7
            )


def _time_series(
    data: RunData, title: str, panels: Sequence[tuple[str, Sequence[tuple[TopicTable, str, str, float]]]]
) -> Figure:
    """One panel per (y label, [(table, column, legend, scale)]), shared time axis."""
    figure = Figure(figsize=FIGURE_SIZE_IN, dpi=DPI, layout="constrained")
    axes_list = figure.subplots(len(panels), 1, sharex=True, squeeze=False)[:, 0]
    for index, (axes, (ylabel, series)) in enumerate(zip(axes_list, panels, strict=True)):
        for table, column, legend, scale in series:
            axes.plot(data.t(table), table.column(column) * scale, label=legend, linewidth=1.0)
        axes.set_ylabel(ylabel)
        axes.grid(True, alpha=0.3)
        if len(series) > 1:
            axes.legend(fontsize=8, loc="best")
        _mark_events(axes, data, label=index == 0)
    axes_list[-1].set_xlabel(f"simulation time ({data.time_unit})")
    figure.suptitle(title)
    return figure


def orbit_plane(data: RunData) -> Figure:
    state = data.table(topics.STATE)
    figure = Figure(figsize=(8.0, 8.0), dpi=DPI, layout="constrained")
    axes = figure.subplots()
    angle = np.linspace(0.0, 2 * np.pi, 361)
    earth_km = EARTH_RADIUS_M / METRES_PER_KM
    axes.fill(earth_km * np.cos(angle), earth_km * np.sin(angle), color="tab:blue", alpha=0.15, label="Earth")
    for prefix, legend in (("facility_position", "facility"), ("com_position", "centre of mass")):
        x = state.column(f"{prefix}.x") / METRES_PER_KM
        y = state.column(f"{prefix}.y") / METRES_PER_KM
        axes.plot(x, y, linewidth=1.0, label=legend)
    if data.has(topics.RELEASED):
        released = data.table(topics.RELEASED)
        for body in np.unique(released.column("id")):
            rows = released.select(released.column("id") == body)
            axes.plot(
                rows.column("position.x") / METRES_PER_KM,
                rows.column("position.y") / METRES_PER_KM,
                linewidth=1.0,
                linestyle=":",
                label=f"released: {body}",
            )
    for time_s, name in data.events:
        nearest = int(np.argmin(np.abs(data.t(state) - time_s)))
        axes.plot(
            state.column("com_position.x")[nearest] / METRES_PER_KM,
            state.column("com_position.y")[nearest] / METRES_PER_KM,
            "x",
            color=EVENT_COLOUR,
        )
        axes.annotate(
            name,
            (
                state.column("com_position.x")[nearest] / METRES_PER_KM,
                state.column("com_position.y")[nearest] / METRES_PER_KM,
            ),
            fontsize=7,
        )
    axes.set_aspect("equal")
    axes.set_xlabel("x eci (km)")
    axes.set_ylabel("y eci (km)")
    axes.grid(True, alpha=0.3)
    axes.legend(fontsize=8, loc="upper right")
    figure.suptitle("Orbit in the plane")
    return figure


def orbit_elements(data: RunData) -> Figure:
    state = data.table(topics.STATE)
    orbit = data.table(topics.ORBIT)
    bodies = [
        orbit.select(orbit.column("body") == body) for body in (topics.ORBIT_BODY_COM, topics.ORBIT_BODY_FACILITY)
    ]
    bodies = [b for b in bodies if len(b)]
    km = 1 / METRES_PER_KM
    return _time_series(
        data,
        "Radius and orbit elements",
        [
            ("r (km)", [(state, "r", "facility r", km)]),
            ("a (km)", [(b, "semi_major_axis", str(b.column("body")[0]), km) for b in bodies]),
            ("e", [(b, "eccentricity", str(b.column("body")[0]), 1.0) for b in bodies]),
            (
                "perigee, apogee (km)",
                [
                    (b, column, f"{b.column('body')[0]} {column.split('_')[0]}", km)
                    for b in bodies
                    for column in ("perigee_radius", "apogee_radius")
                ],
            ),
        ],
    )


def spin_rate(data: RunData) -> Figure:
    state = data.table(topics.STATE)
    return _time_series(
        data,
        "Spin rate",
        [
            ("rate (rad/s)", [(state, "spin_rate", "inertial spin rate", 1.0), (state, "psi_dot", "psi_dot", 1.0)]),
        ],
    )


def attitude_and_offset(data: RunData) -> Figure:
    state = data.table(topics.STATE)
    return _time_series(
        data,
        "Tether angle, facility position and centre-of-mass offset",
        [
            ("psi (rad)", [(state, "psi", "psi", 1.0)]),
            ("z (m)", [(state, "z", "z", 1.0)]),
            ("COM offset (m)", [(state, "com_offset", "com offset", 1.0)]),
        ],
    )


def energy_and_work(data: RunData) -> Figure:
    state = data.table(topics.STATE)
    return _time_series(
        data,
        "Energies and actuator work",
        [
            (
                "energy (J)",
                [
                    (state, "kinetic_energy", "kinetic", 1.0),
                    (state, "potential_energy", "potential", 1.0),
                    (state, "total_energy", "total", 1.0),
                ],
            ),
            ("work (J)", [(state, "motor_work", "motor", 1.0), (state, "axial_work", "axial drive", 1.0)]),
            ("H (kg m²/s)", [(state, "angular_momentum", "angular momentum", 1.0)]),
        ],
    )


def root_loads(data: RunData) -> Figure:
    state = data.table(topics.STATE)
    return _time_series(
        data,
        "Root loads and stresses",
        [
            ("load (N)", [(state, "end1_root_load", "end 1", 1.0), (state, "end2_root_load", "end 2", 1.0)]),
            ("stress (MPa)", [(state, "end1_root_stress", "end 1", 1e-6), (state, "end2_root_stress", "end 2", 1e-6)]),
        ],
    )


def commands(data: RunData) -> Figure:
    command = data.table(topics.COMMAND)
    panels: list[tuple[str, list[tuple[TopicTable, str, str, float]]]] = [
        ("torque (N m)", [(command, "motor_torque", "commanded", 1.0)]),
        ("axial force (N)", [(command, "axial_force", "commanded", 1.0)]),
    ]
    if data.has(topics.STATE):
        state = data.table(topics.STATE)
        panels[0][1].append((state, "motor_torque", "applied", 1.0))
        panels[1][1].append((state, "axial_force", "applied", 1.0))
    return _time_series(data, "Actuator commands", panels)


#: file stem -> figure builder, in the order they are written.
FIGURES: dict[str, Callable[[RunData], Figure]] = {
    "orbit_plane": orbit_plane,
    "orbit_elements": orbit_elements,
    "spin_rate": spin_rate,
    "attitude_offset": attitude_and_offset,
    "energy_work": energy_and_work,
    "root_loads": root_loads,
    "commands": commands,
}


def plot_bag(bag: BagReader | Path | str, out_dir: Path | str, names: Sequence[str] | None = None) -> PlotResult:
    """Write ``<out_dir>/<figure>.png`` for each standard figure the bag has data for."""
    reader = bag if isinstance(bag, BagReader) else BagReader(bag)
    data = RunData(reader)
    chosen = list(FIGURES) if names is None else list(names)
    unknown = [name for name in chosen if name not in FIGURES]
    if unknown:
        raise UnknownFigureError(f"unknown figure(s) {', '.join(unknown)}; known: {', '.join(FIGURES)}")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    skipped: dict[str, str] = {}
    for name in chosen:
        try:
            figure = FIGURES[name](data)
        except MissingTopicError as reason:
            skipped[name] = str(reason)
            continue
        path = out / f"{name}.png"
        figure.savefig(path)
        written.append(path)
    return PlotResult(tuple(written), skipped)


def plot_comparison(differences: dict[str, NDArray[np.float64]], time_s: NDArray[np.float64], path: Path) -> Path:
    """b - a of each compared field over time, one panel per field."""
    count = max(len(differences), 1)
    figure = Figure(figsize=(FIGURE_SIZE_IN[0], min(2.0 * count + 1.0, 30.0)), dpi=DPI, layout="constrained")
    axes_list = figure.subplots(count, 1, sharex=True, squeeze=False)[:, 0]
    for axes, (name, values) in zip(axes_list, differences.items(), strict=False):
        axes.plot(time_s, values, linewidth=1.0)
        axes.set_ylabel(f"Δ {name}", fontsize=8)
        axes.grid(True, alpha=0.3)
    axes_list[-1].set_xlabel("simulation time (s)")
    figure.suptitle("Difference (second bag - first bag)")
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path)
    return path
