"""`tether bag ...`: output, exit status, and one-line errors (status 2) for bad input."""

from __future__ import annotations

from pathlib import Path

import pytest

from tether_ros.cli.main import main

from tests.bags.helpers import copy_bag

EXIT_USAGE = 2


def _run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    status = main(["bag", *argv])
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def test_info_lists_topics_counts_and_the_scenario(capsys: pytest.CaptureFixture[str], synthetic_bag: Path) -> None:
    status, out, _ = _run(capsys, "info", str(synthetic_bag), "--scenario")
    assert status == 0
    assert "scenario:  synthetic" in out
    state_line = next(line for line in out.splitlines() if "/tether/state" in line)
    assert "tether_msgs/msg/TetherState" in state_line
    assert " 301 " in state_line
    assert "duration:  300.000 s" in out
    assert "control_step: 1.0" in out


def test_export_prints_the_files_it_wrote(
    capsys: pytest.CaptureFixture[str], synthetic_bag: Path, tmp_path: Path
) -> None:
    status, out, _ = _run(
        capsys, "export", str(synthetic_bag), str(tmp_path), "--topics", "/tether/state", "--formats", "csv"
    )
    assert status == 0
    assert out.split() == [str(tmp_path / "tether_state.csv")]


def test_plot_prints_every_figure(capsys: pytest.CaptureFixture[str], synthetic_bag: Path, tmp_path: Path) -> None:
    status, out, _ = _run(capsys, "plot", str(synthetic_bag), str(tmp_path), "--figures", "spin_rate,commands")
    assert status == 0
    assert out.split() == [str(tmp_path / "spin_rate.png"), str(tmp_path / "commands.png")]


def test_compare_with_itself_exits_0(capsys: pytest.CaptureFixture[str], synthetic_bag: Path, tmp_path: Path) -> None:
    status, out, _ = _run(capsys, "compare", str(synthetic_bag), str(synthetic_bag), "--plot", str(tmp_path / "d.png"))
    assert status == 0
    assert out.splitlines()[-2:] == ["PASS", str(tmp_path / "d.png")]
    assert (tmp_path / "d.png").stat().st_size > 0


def test_compare_with_a_perturbed_copy_exits_1(
    capsys: pytest.CaptureFixture[str], synthetic_bag: Path, tmp_path: Path
) -> None:
    def shift_r(topic: str, message: object) -> object:
        if topic == "/tether/state":
            message.r += 1.0  # type: ignore[attr-defined]
        return message

    perturbed = copy_bag(synthetic_bag, tmp_path / "perturbed", change=shift_r)
    status, out, _ = _run(capsys, "compare", str(synthetic_bag), str(perturbed), "--fields", "r,z", "--rtol", "1e-9")
    assert status == 1
    assert "FAIL" in next(line for line in out.splitlines() if line.strip().startswith("r "))
    assert "pass" in next(line for line in out.splitlines() if line.strip().startswith("z "))


def test_repair_reports_an_intact_bag(capsys: pytest.CaptureFixture[str], synthetic_bag: Path, tmp_path: Path) -> None:
    bag = copy_bag(synthetic_bag, tmp_path / "copy")
    status, out, _ = _run(capsys, "repair", str(bag))
    assert status == 0
    assert out.startswith("intact   copy_0.mcap")


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["info", "{missing}"], "does not exist"),
        (["info", "{tmp}"], "no metadata.yaml"),
        (["export", "{bag}", "{tmp}/out", "--topics", "/tether/nope"], "unknown topic '/tether/nope'"),
        (["compare", "{bag}", "{bag}", "--fields", "radius"], "no field 'radius'"),
        (["compare", "{bag}", "{missing}"], "does not exist"),
        (["compare", "{bag}", "{bag}", "--atol", "-1"], "absolute tolerance"),
        (["plot", "{bag}", "{tmp}/out", "--figures", "pie"], "unknown figure"),
        (["repair", "{tmp}"], "no .mcap files"),
    ],
)
def test_bad_input_is_one_line_naming_the_problem_with_status_2(
    capsys: pytest.CaptureFixture[str], synthetic_bag: Path, tmp_path: Path, argv: list[str], message: str
) -> None:
    values = {"bag": synthetic_bag, "tmp": tmp_path, "missing": tmp_path / "missing"}
    status, out, err = _run(capsys, *(arg.format(**values) for arg in argv))
    assert status == EXIT_USAGE
    assert len(err.strip().splitlines()) == 1
    assert err.startswith("tether bag: error: ")
    assert message in err
    assert "Traceback" not in err
