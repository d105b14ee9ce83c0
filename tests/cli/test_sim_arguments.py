"""`tether sim` refuses arguments it cannot honour before anything starts."""

from __future__ import annotations

from pathlib import Path

import pytest

from tether_ros.cli.main import main

SCENARIO = Path(__file__).resolve().parents[2] / "scenarios" / "s3_motorised_circular.yaml"


def test_wait_for_is_refused_for_a_headless_run(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    status = main(["sim", str(SCENARIO), "-o", str(tmp_path / "bag"), "--headless", "--wait-for", "/tether/state"])
    assert status == 2
    assert "--wait-for needs DDS: a headless run publishes nothing" in capsys.readouterr().err
    assert not (tmp_path / "bag").exists()


def test_wait_for_is_refused_for_a_topic_the_run_does_not_have(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    status = main(["sim", str(SCENARIO), "-o", str(tmp_path / "bag"), "--wait-for", "/tether/state,/tether/nothing"])
    assert status == 2
    assert "--wait-for /tether/nothing: not a topic of the run" in capsys.readouterr().err
    assert not (tmp_path / "bag").exists()


@pytest.mark.parametrize("timeout", ["-1", "inf", "nan"])
def test_a_wait_timeout_that_is_not_a_finite_non_negative_number_is_a_usage_error(
    tmp_path: Path, timeout: str, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as exit_info:
        main(["sim", str(SCENARIO), "-o", str(tmp_path / "bag"), "--wait-timeout", timeout])
    assert exit_info.value.code == 2
    assert "--wait-timeout: must be a finite number >= 0" in capsys.readouterr().err
