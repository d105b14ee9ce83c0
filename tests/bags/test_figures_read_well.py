"""The standard figures of the demo and an S6 run read as the README tells them (issue 11, item 9).

Checked by eye as well; these assert what can be asserted: no offset notation on any axis, no panel of
identically zero signals unless asked for, rounding shown as rounding, the bodies by their scenario
names, the whole lunar transfer with the Moon's orbit, and labels that neither overlap nor leave the figure.
"""

from __future__ import annotations

import io
from collections.abc import Iterator
from functools import cache
from pathlib import Path

import numpy as np
import pytest
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.text import Annotation

from tether_ros.analysis.plots import (
    CUT_FIGURE,
    FIGURES,
    SHAPE_FIGURES,
    AllZeroError,
    RunData,
    default_figures,
    plot_bag,
    plot_style,
    unit_scale,
)
from tether_ros.bags.reader import BagReader
from tether_ros.bags.tables import read_topic
from tether_ros.core.physics.orbits import MOON_ORBIT_RADIUS_M

TIME_FIGURES = [name for name in FIGURES if name not in {"orbit_plane", CUT_FIGURE} and name not in SHAPE_FIGURES]
P2_APOGEE_KM = 384_350.2  # `tether bag summary` of the demo
ROUNDING_NOTE = "0 to rounding"
PSI_LABEL = "psi wrapped (rad)"


@cache  # drawing is the slow part; the tests only look
def _figure(bag: Path, name: str, zero_panels: bool = False) -> Figure:
    """The figure drawn, as `tether bag plot` draws it."""
    with plot_style():
        figure = FIGURES[name](RunData(BagReader(bag), zero_panels=zero_panels))
        FigureCanvasAgg(figure)
        figure.savefig(io.BytesIO(), format="png")
    return figure


def _figures(bag: Path) -> Iterator[tuple[str, Figure]]:
    for name in default_figures(RunData(BagReader(bag))):
        try:
            yield name, _figure(bag, name)
        except AllZeroError:
            continue


def _curves(axes: Axes) -> list[Line2D]:
    """The plotted signals, without the events' vertical lines (two points each)."""
    return [line for line in axes.lines if len(np.asarray(line.get_xdata())) > 2]


def _notes(axes: Axes) -> str:
    return " ".join(text.get_text() for text in axes.texts)


@pytest.fixture(params=["demo", "s6"])
def run_bag(request: pytest.FixtureRequest, demo_bag: Path, s6_bag: Path) -> Path:
    return demo_bag if request.param == "demo" else s6_bag


def test_no_axis_of_any_figure_uses_offset_notation(run_bag: Path) -> None:
    for name, figure in _figures(run_bag):
        for axes in figure.axes:
            for axis in (axes.xaxis, axes.yaxis):
                formatter = axis.get_major_formatter()
                assert formatter.get_offset() == "", f"{name}: {axes.get_ylabel()!r} shows {formatter.get_offset()!r}"


def test_no_panel_is_identically_zero_unless_asked_for(run_bag: Path) -> None:
    for name, figure in _figures(run_bag):
        if name == "orbit_plane":
            continue
        for axes in figure.axes:
            if ROUNDING_NOTE in _notes(axes):
                continue
            peaks = [float(np.nanmax(np.abs(np.asarray(line.get_ydata(), dtype=float)))) for line in _curves(axes)]
            assert max(peaks) > 0.0, f"{name}: panel {axes.get_ylabel()!r} is all zeros"


def _panel(figure: Figure, ylabel: str) -> Axes:
    """The whole run's axes of a panel (its zoom beside it has no y label)."""
    (axes,) = [axes for axes in figure.axes if axes.get_ylabel() == ylabel]
    return axes


def test_identically_zero_and_rounding_panels_are_named_under_the_figure_and_drawn_when_asked_for(
    demo_bag: Path,
) -> None:
    figure = _figure(demo_bag, "attitude_offset")
    assert [axes.get_ylabel() for axes in figure.axes if axes.get_ylabel()] == [PSI_LABEL]
    assert figure.get_supxlabel() == (
        "not drawn, identically 0 over the run: z (m); 0 to rounding: |COM offset| ≤ 5.5e-15 m, below 1e-09 of "
        "10,000 m"
    )
    assert len([axes for axes in _figure(demo_bag, "attitude_offset", zero_panels=True).axes if axes.get_ylabel()]) == 3


def test_a_figure_of_only_zero_signals_is_skipped_with_the_reason(demo_bag: Path, tmp_path: Path) -> None:
    result = plot_bag(demo_bag, tmp_path, names=["commands"])
    assert result.written == ()
    assert "identically zero" in result.skipped["commands"]
    assert plot_bag(demo_bag, tmp_path, names=["commands"], zero_panels=True).written == (tmp_path / "commands.png",)


def test_a_rounding_level_signal_asked_for_is_drawn_flat_and_labelled_as_rounding(demo_bag: Path) -> None:
    offset_axes = _panel(_figure(demo_bag, "attitude_offset", zero_panels=True), "COM offset (m)")
    assert ROUNDING_NOTE in _notes(offset_axes)
    assert list(offset_axes.get_yticks()) == [0.0]
    assert all(np.all(np.asarray(line.get_ydata()) == 0.0) for line in _curves(offset_axes))


def test_a_real_offset_is_drawn_as_a_signal(s6_bag: Path) -> None:
    offset_axes = _panel(_figure(s6_bag, "attitude_offset"), "COM offset (m)")
    assert ROUNDING_NOTE not in _notes(offset_axes)
    assert float(np.max(_curves(offset_axes)[0].get_ydata())) == pytest.approx(1985.0, abs=5.0)  # README's S6 table


def test_the_tether_angle_is_drawn_from_the_local_vertical_wrapped_to_a_half_turn(demo_bag: Path) -> None:
    (line,) = _curves(_panel(_figure(demo_bag, "attitude_offset"), PSI_LABEL))
    drawn = np.asarray(line.get_ydata(), dtype=float)
    psi = read_topic(demo_bag, "/tether/state", ["psi"]).column("psi")
    assert float(np.max(psi)) > 100 * np.pi, "the demo's tether turns hundreds of times"
    assert float(np.nanmax(np.abs(drawn))) <= np.pi
    kept = drawn[~np.isnan(drawn)]
    np.testing.assert_allclose(np.cos(kept), np.cos(psi), rtol=0, atol=1e-9)
    np.testing.assert_allclose(np.sin(kept), np.sin(psi), rtol=0, atol=1e-9)


def test_the_spin_rate_figure_shows_the_capture_s_change_of_spin(demo_bag: Path) -> None:
    axes = _panel(_figure(demo_bag, "spin_rate"), "change since t = 0 (µrad/s)")
    (line,) = _curves(axes)
    spin = read_topic(demo_bag, "/tether/state", ["spin_rate"]).column("spin_rate")
    np.testing.assert_allclose(np.asarray(line.get_ydata(), dtype=float), (spin - spin[0]) * 1e6, rtol=0, atol=1e-9)
    assert float(np.max(np.abs(spin - spin[0]))) > 1e-6, "the capture changes the spin by a few parts per million"


def test_the_root_stress_of_a_tapered_tether_is_drawn_against_its_strength(demo_bag: Path) -> None:
    axes = _panel(_figure(demo_bag, "root_loads"), "stress (GPa)")
    (limit,) = [line for line in axes.lines if line.get_label() == "strength (tether.taper.strength)"]
    assert list(np.asarray(limit.get_ydata(), dtype=float)) == [7.0, 7.0], "7 GPa, the demo's taper strength"


def test_a_time_figure_zooms_on_the_first_event_in_seconds(s6_bag: Path) -> None:
    figure = _figure(s6_bag, "attitude_offset")
    zooms = [axes for axes in figure.axes if axes.get_xlabel() == "simulation time (s)"]
    assert len(zooms) == 1, "one zoom column, its time axis labelled once"
    (title,) = [axes.get_title() for axes in figure.axes if axes.get_title().startswith("zoom:")]
    assert title == "zoom: loss_end2, -30 to 240 s", "1 % of S6's 3,000 s before the loss at 0, 8 % after"
    whole = _panel(figure, "COM offset (m)")
    assert whole.get_xlim()[1] > 45.0, "the whole run in minutes"


def test_the_wide_orbit_view_lists_only_what_shows_at_its_scale(demo_bag: Path) -> None:
    _, wide = _figure(demo_bag, "orbit_plane").axes
    legend = wide.get_legend()
    assert legend is not None
    assert [text.get_text() for text in legend.get_texts()] == ["Earth", "Moon's orbit (384,400 km)",
                                                                "throw_p2 (500 kg)"]  # fmt: skip


def test_curves_of_one_panel_are_told_apart_by_their_style(run_bag: Path) -> None:
    for name, figure in _figures(run_bag):
        if name == "orbit_plane":  # released bodies differ by colour, the tracks by style (below)
            continue
        for axes in figure.axes:
            drawn = [(line.get_linestyle(), line.get_linewidth()) for line in _curves(axes)]
            assert len(set(drawn)) == len(drawn), f"{name}: {axes.get_ylabel()!r} draws two curves alike"


def test_the_demo_orbit_shows_the_whole_transfer_out_to_the_moons_orbit(demo_bag: Path) -> None:
    near, wide = _figure(demo_bag, "orbit_plane").axes
    lines = {str(line.get_label()): line for line in wide.lines}
    moon = next(line for label, line in lines.items() if label.startswith("Moon's orbit"))
    moon_radius_km = np.hypot(np.asarray(moon.get_xdata()), np.asarray(moon.get_ydata()))
    np.testing.assert_allclose(moon_radius_km, MOON_ORBIT_RADIUS_M / 1e3, rtol=1e-12)
    p2 = lines["throw_p2 (500 kg)"]
    p2_radius_km = np.hypot(np.asarray(p2.get_xdata()), np.asarray(p2.get_ydata()))
    assert float(np.max(p2_radius_km)) == pytest.approx(P2_APOGEE_KM, abs=5.0), "out to its apogee"
    assert wide.get_xlim()[1] > MOON_ORBIT_RADIUS_M / 1e3


def test_released_bodies_carry_the_names_the_scenario_gives_them(demo_bag: Path) -> None:
    labels = [str(line.get_label()) for axes in _figure(demo_bag, "orbit_plane").axes for line in axes.lines]
    assert "throw_p1 (500 kg)" in labels
    assert "throw_p2 (500 kg)" in labels
    assert not any("throw.end" in label for label in labels)


def test_events_at_one_place_share_one_label_inside_the_figure(demo_bag: Path) -> None:
    figure = _figure(demo_bag, "orbit_plane")
    near = figure.axes[0]
    (label,) = [text for text in near.texts if isinstance(text, Annotation)]
    assert "catch" in label.get_text()
    assert "throw" in label.get_text()
    renderer = figure.canvas.get_renderer()  # type: ignore[attr-defined]  # Agg's
    assert figure.bbox.contains(*label.get_window_extent(renderer).p0)
    assert near.bbox.contains(*label.get_window_extent(renderer).p1)


def test_event_labels_of_time_plots_stay_inside_the_figure_and_apart(demo_bag: Path) -> None:
    for name in TIME_FIGURES:
        try:
            figure = _figure(demo_bag, name)
        except AllZeroError:
            continue
        renderer = figure.canvas.get_renderer()  # type: ignore[attr-defined]  # Agg's
        boxes = [text.get_window_extent(renderer) for axes in figure.axes for text in axes.texts
                 if isinstance(text, Annotation)]  # fmt: skip
        assert [b for b in boxes if not (figure.bbox.contains(*b.p0) and figure.bbox.contains(*b.p1))] == [], name
        assert not any(a.overlaps(b) for i, a in enumerate(boxes) for b in boxes[i + 1 :]), name


@pytest.mark.parametrize(
    ("unit", "peak", "factor", "label"),
    [
        ("J", 3.2e11, 1e-9, "GJ"),
        ("N", 6.7e5, 1e-3, "kN"),
        ("rad/s", 0.23, 1.0, "rad/s"),
        ("km", 8544.0, 1.0, "km"),
        ("kg m²/s", 5.07e14, 1e-12, "$10^{12}$ kg m²/s"),
    ],
)
def test_a_quantity_far_from_1_takes_a_prefix_not_a_multiplier(
    unit: str, peak: float, factor: float, label: str
) -> None:
    scale, text = unit_scale(unit, peak)
    assert scale == pytest.approx(factor, rel=1e-12)
    assert text == label
