"""`tether bag plot` of a cut tether: the ``cut`` figure draws the pieces around the break, beside the facility."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from matplotlib.figure import Figure

from tether_ros.analysis.figures import RunData, SkippedFigureError
from tether_ros.analysis.plots import FIGURES, default_figures, plot_bag
from tether_ros.bags.reader import BagReader
from tether_ros.bags.tables import read_topic
from tether_ros.core.scenario.schema import load_scenario
from tether_ros.runner.headless import run_headless

from tests.bags.helpers import REFERENCE_DIR, REPO_ROOT

METRE_KM = 1e-3


@pytest.fixture(scope="module")
def tss1r_bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("v6_tss1r_cut") / "run"
    run_headless(load_scenario(REPO_ROOT / "scenarios" / "v6_tss1r_cut.yaml"), path)
    return path


@pytest.fixture(scope="module")
def cut_figure(tss1r_bag: Path) -> Figure:
    return FIGURES["cut"](RunData(BagReader(tss1r_bag)))


def _labels(figure: Figure) -> list[list[str]]:
    """Each panel's lines' legend labels (matplotlib's hidden ones, starting with ``_``, left out)."""
    return [[label for line in axes.get_lines() if not (label := str(line.get_label())).startswith("_")]
            for axes in figure.axes]  # fmt: skip


def test_the_plot_of_a_cut_writes_the_cut_figure_beside_the_others(tss1r_bag: Path, tmp_path: Path) -> None:
    result = plot_bag(tss1r_bag, tmp_path)
    assert tmp_path / "cut.png" in result.written
    assert (tmp_path / "cut.png").stat().st_size > 0
    assert tmp_path / "orbit_plane.png" in result.written


def test_the_cut_figure_draws_the_tether_before_the_rest_after_and_the_piece_s_path_and_rod(cut_figure: Figure) -> None:
    local, heights = _labels(cut_figure)
    assert local == [
        "tether before the cut (t = 0 s)",
        "the rest at t = 2,800 s",
        "facility",
        "break (679 kg): its centre's path",
        "break (679 kg) at t = 2,800 s",
    ]
    assert heights == ["facility", "break (679 kg)", "cut break (t = 0 s)"]


def test_the_piece_leaves_from_above_the_facility_and_falls_behind_it(cut_figure: Figure) -> None:
    """Cut off above the facility, the satellite's end rises to a higher, slower orbit: it drifts back along the
    track (TSS-1R's satellite fell behind the Shuttle), starting on the local vertical within the rod's length."""
    local = cut_figure.axes[0]
    path = next(line for line in local.get_lines() if str(line.get_label()).endswith("its centre's path"))
    along, up = np.asarray(path.get_xdata(), dtype=float), np.asarray(path.get_ydata(), dtype=float)
    assert abs(along[0]) < 1.0 * METRE_KM
    assert 0.0 < up[0] < 19_695.0 * METRE_KM
    assert along[-1] < -100.0
    assert np.all(np.diff(along) < 0.0)
    rod = next(line for line in local.get_lines() if str(line.get_label()).endswith("at t = 2,800 s") and
               str(line.get_label()).startswith("break"))  # fmt: skip
    xs, ys = np.asarray(rod.get_xdata(), dtype=float), np.asarray(rod.get_ydata(), dtype=float)
    assert np.hypot(xs[1] - xs[0], ys[1] - ys[0]) == pytest.approx(19_695.0 * METRE_KM, rel=1e-9)


def test_a_bag_without_a_cut_has_no_cut_figure_and_asked_for_it_says_why(tmp_path: Path) -> None:
    bag = REFERENCE_DIR / "s10_hanging_release_headless"
    assert "cut" not in default_figures(RunData(BagReader(bag)))
    with pytest.raises(SkippedFigureError, match="no cut of the tether"):
        FIGURES["cut"](RunData(BagReader(bag)))
    result = plot_bag(bag, tmp_path, names=["cut"])
    assert result.written == ()
    assert "no cut of the tether" in result.skipped["cut"]


def test_the_pieces_seen_from_the_facility_span_an_orbit_of_the_rest_and_their_heights_the_run(tmp_path: Path) -> None:
    """S4's tether cut at a perigee, the run going on past an orbit of the rest: the left panel stops at one
    period after the cut (the pieces' drift over many orbits would hide the break), the heights go on."""
    document = yaml.safe_load((REPO_ROOT / "scenarios" / "s4_spinup_elliptic.yaml").read_text(encoding="utf-8"))
    document.update(
        name="s4_snip",
        duration=20_000.0,
        events=[{"id": "snip", "kind": "sever", "end": 1, "trigger": "perigee", "time": 100.0, "at": 0.4}],
    )
    path = tmp_path / "s4_snip.yaml"
    path.write_text(yaml.safe_dump(document, sort_keys=False), encoding="utf-8")
    run_headless(load_scenario(path), tmp_path / "bag")
    reader = BagReader(tmp_path / "bag")
    events = read_topic(reader, "/tether/events")
    cut_s, period_s = float(events.column("time")[0]), float(events.column("com_orbit_after.period")[0])
    assert cut_s + period_s < 20_000.0  # the run goes on past the window
    figure = FIGURES["cut"](RunData(reader))
    local, heights = _labels(figure)
    (rod,) = [label for label in local if label.startswith("snip (") and " at t = " in label]
    rod_s = float(rod.rsplit("at t = ", 1)[1].removesuffix(" s").replace(",", ""))
    assert cut_s < rod_s <= cut_s + period_s
    assert cut_s + period_s - rod_s <= 100.0  # the last sample within it (every 100 s)
    height = next(line for line in figure.axes[1].get_lines() if line.get_label() == "snip (2,828 kg)")
    end = float(RunData(reader).time_in_unit(20_000.0))  # the run's end, in the panel's unit
    assert float(np.max(np.asarray(height.get_xdata(), dtype=float))) == pytest.approx(end, rel=1e-12)
