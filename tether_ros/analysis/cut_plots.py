"""The figure of a cut tether (``cut``): the pieces around the break, beside the facility.

A cut's pieces part by tens of km in an orbit of thousands: on the orbit plane (``orbit_plane``, which draws
their whole conics) they lie on one another. Here, left, they are seen from the facility, in its local frame
(along its track, and up the local vertical), for an orbit of the rest after the first cut (or the run, if
shorter): the tether at the last state before the first cut, the rest at the end of that orbit, each piece's
centre's path from its cut on and the piece itself (a rod of its length along its attitude) at its last
sample within it; right, for the whole run, each piece's height above the surface against time, beside the
facility's, with the cuts. A bag with no cut (no ``sever`` event) has no such figure.
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from numpy.typing import NDArray

from tether_ros.bags import topics
from tether_ros.bags.tables import TopicTable
from tether_ros.core.physics.orbits import EARTH_RADIUS_M

from .cuts import cut_pieces, sever_rows
from .figures import EVENT_COLOUR, METRES_PER_KM, RunData, SkippedFigureError, new_figure
from .recorded import recorded_scenario, released_body_name

CUT_FIGURE_SIZE_IN = (15.0, 7.0)
PIECE_COLOURS = ("tab:green", "tab:purple", "tab:brown", "tab:olive", "tab:cyan", "tab:pink")
"""As the orbit plane's released conics: none is the events' red or the tracks' blue and orange."""
BEFORE_COLOUR = "0.6"
NO_LEGEND = "_nolegend_"
"""matplotlib's label of an artist the legend leaves out."""
SAME_INSTANT_S = 1e-6
"""A released body's sample and a state this close in time are one instant (both are stamped on the steps)."""


def _frame(state: TopicTable, index: int) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """The facility's position and its local frame's unit vectors (along track, up) at state ``index``, in m."""
    facility = np.array([state.column("facility_position.x")[index], state.column("facility_position.y")[index]])
    up = facility / float(np.hypot(*facility))
    along = np.array([-up[1], up[0]])  # prograde for an orbit turning counter-clockwise, as the model's
    return facility, along, up


def _local_km(
    points_m: NDArray[np.float64], frame: tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]
) -> NDArray[np.float64]:
    """Inertial points (n, 2) in the facility's local frame (along, up), in km."""
    facility, along, up = frame
    offsets = points_m - facility
    return np.column_stack([offsets @ along, offsets @ up]) / METRES_PER_KM


def _ends_m(state: TopicTable, index: int) -> NDArray[np.float64]:
    return np.array(
        [[state.column(f"end{end}_position.x")[index], state.column(f"end{end}_position.y")[index]] for end in (2, 1)]
    )


def _state_index(state: TopicTable, time_s: float) -> int | None:
    nearest = int(np.argmin(np.abs(state.time_s - time_s)))
    return nearest if abs(float(state.time_s[nearest]) - time_s) <= SAME_INSTANT_S else None


def _draw_tether(axes: Axes, state: TopicTable, index: int, style: dict[str, object], label: str) -> None:
    line = _local_km(_ends_m(state, index), _frame(state, index))
    axes.plot(line[:, 0], line[:, 1], label=label, **style)  # type: ignore[arg-type]


def _sample_times(piece_rows: TopicTable) -> NDArray[np.float64]:
    """s, the instant of each sample of one body: the first is its state at the cut (``release_time``),
    whatever the step's end it was published at; the others are at their stamps."""
    times = np.array(piece_rows.time_s, dtype=np.float64)
    times[0] = float(piece_rows.column("release_time")[0])
    return times


def has_cut(data: RunData) -> bool:
    """The bag has a cut of the tether: a ``sever`` event on ``/tether/events``."""
    return data.has(topics.EVENTS) and bool(sever_rows(data.table(topics.EVENTS)))


def cut_figure(data: RunData) -> Figure:
    """The pieces around the break (left: from the facility; right: their heights against time)."""
    if not has_cut(data):
        raise SkippedFigureError("the bag has no cut of the tether (no sever event on /tether/events)")
    rows = sever_rows(data.table(topics.EVENTS))
    state = data.table(topics.STATE)
    released = data.table(topics.RELEASED) if data.has(topics.RELEASED) else None
    scenario = recorded_scenario(data.reader)
    figure = new_figure(CUT_FIGURE_SIZE_IN)
    local, heights = figure.subplots(1, 2)
    first = min(rows, key=lambda row: float(row["time"]))
    first_cut = float(first["time"])
    period = float(first["com_orbit_after.period"])
    until_s = first_cut + period if math.isfinite(period) and period > 0.0 else math.inf  # unbound: the run
    before = int(np.flatnonzero(state.time_s <= first_cut)[-1]) if np.any(state.time_s <= first_cut) else 0
    after = int(np.flatnonzero(state.time_s <= until_s)[-1])
    _draw_tether(local, state, before, {"color": BEFORE_COLOUR, "linewidth": 4.0},
                 f"tether before the cut (t = {float(state.time_s[before]):,.0f} s)")  # fmt: skip
    _draw_tether(local, state, after, {"color": "tab:blue", "linewidth": 2.0},
                 f"the rest at t = {float(state.time_s[after]):,.0f} s")  # fmt: skip
    local.plot(0.0, 0.0, "s", color="tab:blue", markersize=5, label="facility")
    height_km = np.hypot(state.column("facility_position.x"), state.column("facility_position.y")) - EARTH_RADIUS_M
    heights.plot(data.t(state), height_km / METRES_PER_KM, color="tab:blue", linewidth=2.0, label="facility")
    lowest_km = float(np.min(height_km)) / METRES_PER_KM
    pieces = [piece for row in rows for piece in cut_pieces(row, released)]
    for number, piece in enumerate(pieces):
        assert released is not None  # cut_pieces found it there
        samples = released.select(released.column("id") == piece.id)
        name = f"{released_body_name(scenario, piece.id, piece.end)} ({piece.mass_kg:,.0f} kg)"
        colour = PIECE_COLOURS[number % len(PIECE_COLOURS)]
        lowest_km = min(lowest_km, _draw_piece(local, heights, data, (state, until_s), samples, name, colour))
    for row in rows:
        heights.axvline(float(data.time_in_unit(float(row["time"]))), color=EVENT_COLOUR, linestyle="--",
                        linewidth=1.0, label=f"cut {row['id']} (t = {float(row['time']):,.0f} s)")  # fmt: skip
    if lowest_km < 0.0:
        heights.axhline(0.0, color="0.35", linewidth=1.0, label="Earth's surface")
    local.set_aspect("equal", adjustable="datalim")
    local.set_xlabel("along the facility's track (km)")
    local.set_ylabel("up the facility's local vertical (km)")
    span = f"t = {first_cut:,.0f} to {float(state.time_s[after]):,.0f} s"
    local.set_title(f"the pieces seen from the facility, {span} (an orbit of the rest, or to the end)", fontsize=10)
    heights.set_xlabel(f"simulation time ({data.time_unit})")
    heights.set_ylabel("height above the surface (km)")
    heights.set_title("heights", fontsize=10)
    for axes in (local, heights):
        axes.grid(True, alpha=0.3)
        axes.legend(fontsize=8, loc="best")
    figure.suptitle("The tether cut: its pieces around the break")
    return figure


def _draw_piece(
    local: Axes,
    heights: Axes,
    data: RunData,
    window: tuple[TopicTable, float],
    samples: TopicTable,
    name: str,
    colour: str,
) -> float:
    """One piece's centre's path and its rod at the last sample up to ``window``'s end (left: ``window`` is the
    states and that instant, s), its height over the run (right); its lowest height, km."""
    state, until_s = window
    times = _sample_times(samples)
    positions = np.column_stack([samples.column("position.x"), samples.column("position.y")])
    path: list[NDArray[np.float64]] = []
    last: tuple[int, int] | None = None
    for sample, time_s in enumerate(times):
        index = _state_index(state, float(time_s))
        if index is None or time_s > until_s:
            continue
        path.append(_local_km(positions[sample : sample + 1], _frame(state, index))[0])
        last = (sample, index)
    if path:
        track = np.array(path)
        local.plot(track[:, 0], track[:, 1], ":", color=colour, linewidth=1.8, label=f"{name}: its centre's path")
        local.plot(track[0, 0], track[0, 1], "o", color=colour, markersize=4, label=NO_LEGEND)
    if last is not None:
        sample, index = last
        half = 0.5 * float(samples.column("length")[sample])
        axis = np.array([np.cos(samples.column("attitude")[sample]), np.sin(samples.column("attitude")[sample])])
        rod = positions[sample] + np.outer([-half, half], axis)
        drawn = _local_km(rod, _frame(state, index))
        local.plot(drawn[:, 0], drawn[:, 1], "-", color=colour, linewidth=3.0,
                   label=f"{name} at t = {float(times[sample]):,.0f} s")  # fmt: skip
    height_km = (np.hypot(positions[:, 0], positions[:, 1]) - EARTH_RADIUS_M) / METRES_PER_KM
    heights.plot(data.time_in_unit(times), height_km, ":", color=colour, linewidth=1.8, marker=".", label=name)
    return float(np.min(height_km))
