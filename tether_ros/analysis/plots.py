"""The standard figures of a run, as PNG files (matplotlib's object API, no pyplot state).

Every time plot carries the applied payload events (``/tether/events``) as dashed lines. A figure
whose topic is not in the bag, or whose every signal is identically zero, is skipped with the reason,
not an error. What the figures promise a reader, and where each rule lives:

- tick labels show values whole, never as an offset (``1e-7+2.1254e-1``): :data:`STYLE`;
- a quantity far from 1 takes an SI prefix (GJ, kN) rather than a ``1e11`` multiplier: :func:`unit_scale`;
- a panel whose signals are identically zero, or rounding (below :data:`NOISE_FLOOR` of its panel's reference
  scale), is left out and named under the figure; angles wrapped; the first event zoomed beside the whole
  run: :mod:`tether_ros.analysis.time_series`;
- curves of one panel differ in style, the first widest and underneath, so equal curves stay visible, and
  the legend says when one equals another: :data:`SERIES_STYLES`;
- released bodies carry the scenario's names for them and their whole conic, out to the Moon's orbit.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from numpy.typing import NDArray

from tether_ros.bags import topics
from tether_ros.bags.reader import BagReader
from tether_ros.bags.tables import TopicTable
from tether_ros.bags.types import unit_of_field
from tether_ros.core.physics.orbits import EARTH_RADIUS_M, MOON_ORBIT_RADIUS_M, sample_conic

from .cut_plots import cut_figure, has_cut
from .figures import (
    EVENT_CLUSTER_FRACTION,
    EVENT_COLOUR,
    FIGURE_SIZE_IN,
    METRES_PER_KM,
    SERIES_STYLES,
    STYLE,
    AllZeroError,
    MissingTopicError,
    RunData,
    SkippedFigureError,
    UnknownFigureError,
    new_figure,
    plot_style,
    unit_scale,
)
from .recorded import recorded_scenario, released_body_name
from .shape_plots import shape_around_events, shape_at_instants, tension_map
from .time_series import Limit, Panel, Series, time_series

__all__ = ["FIGURES", "STYLE", "AllZeroError", "MissingTopicError", "PlotResult", "RunData", "plot_bag", "unit_scale"]

ORBIT_FIGURE_SIZE_IN = (15.0, 7.5)
MOON_COLOUR = "0.45"
NO_LEGEND = "_nolegend_"
"""matplotlib's label of an artist the legend leaves out."""

CONIC_SAMPLES = 4000
CONIC_MAX_RADIUS_M = 1.5 * MOON_ORBIT_RADIUS_M
"""An unbound released body is drawn out to this distance."""
CONIC_COLOURS = ("tab:green", "tab:purple", "tab:brown", "tab:olive", "tab:cyan", "tab:pink")
"""Released bodies' colours: none is the events' red or the tracks' blue and orange."""
NEAR_VIEW_MARGIN = 1.15
WIDE_VIEW_FACTOR = 3.0
"""A released conic reaching beyond this many times the near view's extent gets the wide view beside it."""


@dataclass(frozen=True)
class PlotResult:
    written: tuple[Path, ...]
    skipped: dict[str, str]  # figure name -> why


def _half_length_m(state: TopicTable) -> float:
    """The tether's half-length from the recorded end positions: the scale of offsets along it."""
    dx = state.column("end1_position.x") - state.column("end2_position.x")
    dy = state.column("end1_position.y") - state.column("end2_position.y")
    return float(np.max(np.hypot(dx, dy))) / 2.0


def orbit_elements(data: RunData) -> Figure:
    state = data.table(topics.STATE)
    orbit = data.table(topics.ORBIT)
    bodies = [
        orbit.select(orbit.column("body") == body) for body in (topics.ORBIT_BODY_COM, topics.ORBIT_BODY_FACILITY)
    ]
    bodies = [b for b in bodies if len(b)]
    km = 1 / METRES_PER_KM
    return time_series(
        data,
        "Radius and orbit elements",
        [
            Panel("r", "km", [Series(state, "r", "facility r", km)]),
            Panel("a", "km", [Series(b, "semi_major_axis", str(b.column("body")[0]), km) for b in bodies]),
            Panel("e", "", [Series(b, "eccentricity", str(b.column("body")[0])) for b in bodies]),
            Panel(
                "perigee, apogee",
                "km",
                [
                    Series(b, column, f"{b.column('body')[0]} {column.split('_')[0]}", km)
                    for b in bodies
                    for column in ("perigee_radius", "apogee_radius")
                ],
            ),
        ],
    )


def spin_rate(data: RunData) -> Figure:
    state = data.table(topics.STATE)
    return time_series(
        data,
        "Spin rate",
        [
            Panel(
                "rate", "rad/s", [Series(state, "spin_rate", "inertial spin rate"), Series(state, "psi_dot", "psi_dot")]
            ),
            # The events change the spin by parts per million of it: invisible beside the rate itself.
            Panel("change since t = 0", "rad/s", [Series(state, "spin_rate", "inertial spin rate", from_first=True)]),
        ],
    )


def attitude_and_offset(data: RunData) -> Figure:
    state = data.table(topics.STATE)
    half_length = _half_length_m(state)
    return time_series(
        data,
        "Tether angle from the local vertical (psi, end 1 up = 0), facility position and centre-of-mass offset",
        [
            Panel("psi wrapped", "rad", [Series(state, "psi", "psi", wrapped=True)]),
            Panel("z", "m", [Series(state, "z", "z")], reference=half_length),
            Panel("COM offset", "m", [Series(state, "com_offset", "com offset")], reference=half_length),
        ],
    )


def energy_and_work(data: RunData) -> Figure:
    state = data.table(topics.STATE)
    return time_series(
        data,
        "Energies and actuator work",
        [
            Panel(
                "energy",
                "J",
                [
                    Series(state, "kinetic_energy", "kinetic"),
                    Series(state, "potential_energy", "potential"),
                    Series(state, "total_energy", "total"),
                ],
            ),
            Panel("work", "J", [Series(state, "motor_work", "motor"), Series(state, "axial_work", "axial drive")]),
            Panel("H", "kg m²/s", [Series(state, "angular_momentum", "angular momentum")]),
        ],
    )


def root_loads(data: RunData) -> Figure:
    state = data.table(topics.STATE)
    strength = _strength_pa(data)
    limits = [] if strength is None else [Limit(strength, "strength (tether.taper.strength)")]
    return time_series(
        data,
        "Root loads and stresses",
        [
            Panel("load", "N", [Series(state, "end1_root_load", "end 1"), Series(state, "end2_root_load", "end 2")]),
            Panel(
                "stress",
                "Pa",
                [Series(state, "end1_root_stress", "end 1"), Series(state, "end2_root_stress", "end 2")],
                limits=limits,
            ),
        ],
    )


def _strength_pa(data: RunData) -> float | None:
    """A tapered tether's strength, from the recorded scenario."""
    tether = recorded_scenario(data.reader).get("tether")
    taper = tether.get("taper") if isinstance(tether, Mapping) else None
    strength = taper.get("strength") if isinstance(taper, Mapping) else None
    return float(strength) if isinstance(strength, int | float) and strength > 0 else None


def commands(data: RunData) -> Figure:
    command = data.table(topics.COMMAND)
    torque = [Series(command, "motor_torque", "commanded")]
    force = [Series(command, "axial_force", "commanded")]
    if data.has(topics.STATE):
        state = data.table(topics.STATE)
        torque.append(Series(state, "motor_torque", "applied"))
        force.append(Series(state, "axial_force", "applied"))
    return time_series(data, "Actuator commands", [Panel("torque", "N m", torque), Panel("axial force", "N", force)])


# --- the orbit plane ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class Conic:
    """A released body's path from its release on: its whole orbit, cut where it meets Earth."""

    name: str
    km: NDArray[np.float64]  # (n, 2)
    fate: str

    @property
    def extent_km(self) -> float:
        return float(np.max(np.hypot(self.km[:, 0], self.km[:, 1])))


def _cut(points_m: NDArray[np.float64]) -> tuple[NDArray[np.float64], str]:
    """The points up to the first below Earth's surface or beyond :data:`CONIC_MAX_RADIUS_M`, and why."""
    radii = np.hypot(points_m[:, 0], points_m[:, 1])
    below = np.flatnonzero(radii[1:] < EARTH_RADIUS_M)
    beyond = np.flatnonzero(radii[1:] > CONIC_MAX_RADIUS_M)
    if below.size and (not beyond.size or below[0] < beyond[0]):
        return points_m[: below[0] + 2], "meets Earth"
    if beyond.size:
        return points_m[: beyond[0] + 2], "leaves the view"
    return points_m, f"apogee {float(np.max(radii)) / METRES_PER_KM:,.0f} km"


def _released_conics(data: RunData) -> list[Conic]:
    if not data.has(topics.RELEASED):
        return []
    released = data.table(topics.RELEASED)
    scenario = recorded_scenario(data.reader)
    ids = released.column("id")
    conics = []
    for body in dict.fromkeys(ids.tolist()):
        row = int(np.flatnonzero(ids == body)[0])
        value = {name: released.column(name)[row] for name in released.columns}
        momentum = value["position.x"] * value["velocity.y"] - value["position.y"] * value["velocity.x"]
        points = sample_conic(
            float(value["orbit.perigee_radius"]),
            float(value["orbit.eccentricity"]),
            float(value["orbit.argument_of_perigee"]),
            float(value["orbit.true_anomaly"]),
            CONIC_SAMPLES,
            prograde=bool(momentum >= 0.0),
        )
        kept, fate = _cut(points)
        name = released_body_name(scenario, str(body), int(value["end"]))
        conics.append(Conic(f"{name} ({float(value['mass']):,.0f} kg)", kept / METRES_PER_KM, fate))
    return conics


def _circle(axes: Axes, radius_km: float, **style: object) -> None:
    angle = np.linspace(0.0, 2 * np.pi, 721)
    axes.plot(radius_km * np.cos(angle), radius_km * np.sin(angle), **style)  # type: ignore[arg-type]


def _draw_earth(axes: Axes) -> None:
    angle = np.linspace(0.0, 2 * np.pi, 361)
    radius = EARTH_RADIUS_M / METRES_PER_KM
    axes.fill(radius * np.cos(angle), radius * np.sin(angle), color="tab:blue", alpha=0.15, label="Earth")


def _draw_tracks(axes: Axes, state: TopicTable, labelled: bool = True) -> None:
    """Facility and centre of mass, the first wide and underneath: they coincide when the COM stays put."""
    for index, (prefix, legend) in enumerate((("facility_position", "facility"), ("com_position", "centre of mass"))):
        style, width = SERIES_STYLES[index]
        axes.plot(
            state.column(f"{prefix}.x") / METRES_PER_KM,
            state.column(f"{prefix}.y") / METRES_PER_KM,
            linestyle=style,
            linewidth=width,
            label=legend if labelled else NO_LEGEND,
        )


def _draw_conics(axes: Axes, conics: Sequence[Conic], legend_from_km: float = 0.0) -> None:
    """Each body's conic; only those reaching ``legend_from_km`` or further are in the legend (in a wide view,
    a body that stays near Earth is a speck under Earth's disc)."""
    for index, conic in enumerate(conics):
        colour = CONIC_COLOURS[index % len(CONIC_COLOURS)]
        label = conic.name if conic.extent_km >= legend_from_km else NO_LEGEND
        axes.plot(conic.km[:, 0], conic.km[:, 1], linestyle=":", linewidth=1.8, color=colour, label=label)
        axes.plot(conic.km[0, 0], conic.km[0, 1], "o", markersize=3, color=colour)


def _mark_orbit_events(axes: Axes, data: RunData, state: TopicTable, view_km: float) -> None:
    """A cross at the centre of mass at each event; events at nearly one place share one label, inside."""
    places: list[tuple[NDArray[np.float64], list[str]]] = []
    for time_s, name in data.events:
        nearest = int(np.argmin(np.abs(state.time_s - time_s)))
        point = np.array([state.column("com_position.x")[nearest], state.column("com_position.y")[nearest]])
        point /= METRES_PER_KM
        axes.plot(*point, "x", color=EVENT_COLOUR, markersize=8, zorder=5)
        text = f"{name} (t = {time_s:,.0f} s)"
        close = next((p for p in places if np.hypot(*(p[0] - point)) < EVENT_CLUSTER_FRACTION * view_km), None)
        if close is None:
            places.append((point, [text]))
        else:
            close[1].append(text)
    for point, texts in places:
        inward = -point / max(float(np.hypot(*point)), 1e-9)  # towards Earth: the label stays inside the view
        axes.annotate(
            "\n".join(texts),
            tuple(point),
            xytext=tuple(40.0 * inward),
            textcoords="offset points",
            ha="center",
            va="center",
            fontsize=8,
            color=EVENT_COLOUR,
            bbox={"boxstyle": "round", "facecolor": "white", "alpha": 0.8, "edgecolor": "none"},
            arrowprops={"arrowstyle": "-", "color": EVENT_COLOUR, "linewidth": 0.6},
        )


def _finish_plane(axes: Axes, title: str, half_width_km: float) -> None:
    axes.set_xlim(-half_width_km, half_width_km)
    axes.set_ylim(-half_width_km, half_width_km)
    axes.set_aspect("equal")
    axes.set_xlabel("x eci (km)")
    axes.set_ylabel("y eci (km)")
    axes.grid(True, alpha=0.3)
    axes.legend(fontsize=8, loc="upper left")
    axes.set_title(title, fontsize=10)


def orbit_plane(data: RunData) -> Figure:
    """Near Earth: the tracks, events and departures; beside it, when a body goes far, the whole transfer."""
    state = data.table(topics.STATE)
    tracks_km = np.hypot(state.column("facility_position.x"), state.column("facility_position.y")) / METRES_PER_KM
    near_km = NEAR_VIEW_MARGIN * max(float(np.max(tracks_km)), EARTH_RADIUS_M / METRES_PER_KM)
    conics = _released_conics(data)
    far = max((conic.extent_km for conic in conics), default=0.0) > WIDE_VIEW_FACTOR * near_km
    figure = new_figure(ORBIT_FIGURE_SIZE_IN if far else (8.0, 8.0))
    axes_list = figure.subplots(1, 2 if far else 1, squeeze=False)[0]
    near = axes_list[0]
    _draw_earth(near)
    _draw_tracks(near, state)
    _draw_conics(near, conics)
    _mark_orbit_events(near, data, state, near_km)
    _finish_plane(near, "near Earth", near_km)
    if far:
        wide = axes_list[1]
        moon_km = MOON_ORBIT_RADIUS_M / METRES_PER_KM
        extent = max(moon_km, *(conic.extent_km for conic in conics))
        _draw_earth(wide)
        _draw_tracks(wide, state, labelled=False)  # under Earth's disc at this scale: the near view has them
        _circle(
            wide, moon_km, color=MOON_COLOUR, linestyle="-.", linewidth=1.0, label=f"Moon's orbit ({moon_km:,.0f} km)"
        )
        _draw_conics(wide, conics, legend_from_km=WIDE_VIEW_FACTOR * near_km)
        _finish_plane(wide, "out to the Moon's distance", NEAR_VIEW_MARGIN * extent)
        wide.text(0.99, 0.01, f"within {near_km:,.0f} km of Earth: the near view", transform=wide.transAxes,
                  ha="right", va="bottom", fontsize=8, color="0.35")  # fmt: skip
    figure.suptitle("Orbit in the plane")
    return figure


#: file stem -> figure builder, in the order they are written.
FIGURES: dict[str, Callable[[RunData], Figure]] = {
    "orbit_plane": orbit_plane,
    "orbit_elements": orbit_elements,
    "spin_rate": spin_rate,
    "attitude_offset": attitude_and_offset,
    "energy_work": energy_and_work,
    "root_loads": root_loads,
    "commands": commands,
    "cut": cut_figure,
    "shape": shape_at_instants,
    "shape_events": shape_around_events,
    "tension_map": tension_map,
}
SHAPE_FIGURES = frozenset({"shape", "shape_events", "tension_map"})
"""Figures of /tether/shape: in the default set only for a bag that has it (shape_events: and events)."""
CUT_FIGURE = "cut"
"""The pieces of a cut tether: in the default set only for a bag with a sever event."""


def default_figures(data: RunData) -> list[str]:
    """Every figure, without those of the shape for a bag that has none (a rigid run) and the cut's for a bag
    without a cut: they are not skipped one by one, they do not apply; with instants asked for, the shape
    figure is tried, to say why it cannot be drawn."""
    shown = [name for name in FIGURES if name not in SHAPE_FIGURES and (name != CUT_FIGURE or has_cut(data))]
    if data.has_shape:
        shown += ["shape", *(["shape_events"] if data.events else []), "tension_map"]
    elif data.shape_at_s:
        shown.append("shape")
    return shown


def plot_bag(
    bag: BagReader | Path | str,
    out_dir: Path | str,
    names: Sequence[str] | None = None,
    zero_panels: bool = False,
    shape_at_s: Sequence[float] = (),
) -> PlotResult:
    """Write ``<out_dir>/<figure>.png`` for each standard figure the bag has something to show for.

    ``shape_at_s``: the instants of the ``shape`` figure (the nearest recorded shape to each, in s).
    """
    reader = bag if isinstance(bag, BagReader) else BagReader(bag)
    data = RunData(reader, zero_panels=zero_panels, shape_at_s=tuple(shape_at_s))
    chosen = default_figures(data) if names is None else list(names)
    unknown = [name for name in chosen if name not in FIGURES]
    if unknown:
        raise UnknownFigureError(f"unknown figure(s) {', '.join(unknown)}; known: {', '.join(FIGURES)}")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    skipped: dict[str, str] = {}
    with plot_style():
        for name in chosen:
            try:
                figure = FIGURES[name](data)
            except SkippedFigureError as reason:
                skipped[name] = str(reason)
                continue
            path = out / f"{name}.png"
            figure.savefig(path)
            written.append(path)
    return PlotResult(tuple(written), skipped)


def plot_comparison(
    differences: dict[str, NDArray[np.float64]],
    time_s: NDArray[np.float64],
    path: Path,
    names: tuple[str, str] = ("first bag", "second bag"),
    units: Mapping[str, str] | None = None,
    topic: str = "",
) -> Path:
    """b - a of each compared field over time, one panel per field, with its unit; the title names the bags."""
    count = max(len(differences), 1)
    with plot_style():
        figure = new_figure((FIGURE_SIZE_IN[0], min(2.0 * count + 1.0, 30.0)))
        axes_list = figure.subplots(count, 1, sharex=True, squeeze=False)[:, 0]
        for axes, (name, values) in zip(axes_list, differences.items(), strict=False):
            axes.plot(time_s, values, linewidth=1.0)
            unit = unit_of_field(dict(units or {}), name)
            axes.set_ylabel(f"Δ {name}" + (f" ({unit})" if unit else ""), fontsize=8)
            axes.grid(True, alpha=0.3)
        axes_list[-1].set_xlabel("simulation time (s)")
        figure.suptitle(f"{topic + ': ' if topic else ''}{names[1]} − {names[0]}")
        path.parent.mkdir(parents=True, exist_ok=True)
        figure.savefig(path, format="png")  # exactly at path: with no suffix, matplotlib would add one
    return path
