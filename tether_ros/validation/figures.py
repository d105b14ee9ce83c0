"""Figure helpers in the style of the papers: one quantity per panel, labelled as the paper labels it.

matplotlib's object API only (no pyplot state), so figures can be drawn in any process.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from numpy.typing import NDArray

from tether_ros.validation.checks import FigureFile

DPI = 100
PANEL_SIZE_IN = (4.2, 2.6)
SINGLE_PANEL_SIZE_IN = (7.0, 4.5)
LINE_WIDTH = 1.0
PUBLISHED_STYLE: dict[str, Any] = {"color": "black", "marker": "s", "markerfacecolor": "none", "linestyle": "none"}
"""Published readings: open black squares."""
REFERENCE_STYLE: dict[str, Any] = {"color": "grey", "linestyle": "--", "linewidth": 0.9}
"""Closed forms and limits: grey dashes."""
MINIMUM_RELATIVE_SPAN = 3e-7
"""Half the relative span of an axis whose values hardly vary (± 2 m on 6,728 km)."""


def panels(
    count: int, columns: int, title: str, panel_size_in: tuple[float, float] = PANEL_SIZE_IN
) -> tuple[Figure, list[Axes]]:
    """A figure of ``count`` panels in rows of ``columns``; unused cells are removed."""
    rows = -(-count // columns)
    figure = Figure(figsize=(panel_size_in[0] * columns, panel_size_in[1] * rows + 0.5), dpi=DPI,
                    layout="constrained")  # fmt: skip
    grid = figure.subplots(rows, columns, squeeze=False)
    cells: list[Axes] = list(grid.ravel())
    for spare in cells[count:]:
        spare.remove()
    figure.suptitle(title, fontsize=11)
    return figure, cells[:count]


def label(axes: Axes, caption: str, xlabel: str, ylabel: str) -> None:
    """The paper's panel caption ("(a) Kinetic energy"), axis labels and a light grid."""
    axes.set_title(caption, fontsize=9)
    axes.set_xlabel(xlabel, fontsize=8)
    axes.set_ylabel(ylabel, fontsize=8)
    axes.tick_params(labelsize=7)
    axes.grid(True, alpha=0.3)


def curve(axes: Axes, x: NDArray[np.float64], y: NDArray[np.float64], legend: str | None = None) -> None:
    axes.plot(x, y, linewidth=LINE_WIDTH, label=legend)


def plain_numbers(axes: Axes) -> None:
    """Full values on the y axis (8,544,150 m, not 1e6 and an offset), and a readable span when they hardly vary.

    000 plots its orbit elements this way: a nearly constant r_p over a few metres, not over the whole axis.
    """
    axes.ticklabel_format(axis="y", useOffset=False, style="plain")
    data = [np.asarray(line.get_ydata(), dtype=np.float64) for line in axes.get_lines()]
    if not data:
        return
    values = np.concatenate(data)
    middle = 0.5 * (float(np.max(values)) + float(np.min(values)))
    half_span = abs(middle) * MINIMUM_RELATIVE_SPAN
    if np.ptp(values) < 2.0 * half_span:
        axes.set_ylim(middle - half_span, middle + half_span)


def legend(axes: Axes) -> None:
    if axes.get_legend_handles_labels()[0]:
        axes.legend(fontsize=7, loc="best")


def save(figure: Figure, directory: Path, name: str, caption: str) -> FigureFile:
    """Write ``<directory>/<name>.png`` and describe it for the report."""
    directory.mkdir(parents=True, exist_ok=True)
    file_name = f"{name}.png"
    figure.savefig(directory / file_name)
    return FigureFile(file_name, caption)


def lettered(captions: Sequence[str]) -> list[str]:
    """``["Kinetic energy", ...]`` -> ``["(a) Kinetic energy", ...]``, the papers' panel naming."""
    return [f"({chr(ord('a') + index)}) {caption}" for index, caption in enumerate(captions)]


def time_grid(
    title: str,
    time_s: NDArray[np.float64],
    series: Sequence[tuple[str, str, NDArray[np.float64]]],
    columns: int = 2,
) -> Figure:
    """One panel per (caption, y label, values) against time in seconds, lettered (a), (b), ... in order."""
    figure, cells = panels(len(series), columns, title)
    captions = lettered([caption for caption, _, _ in series])
    for axes, caption, (_, ylabel, values) in zip(cells, captions, series, strict=True):
        curve(axes, time_s, values)
        label(axes, caption, "time (s)", ylabel)
    return figure
