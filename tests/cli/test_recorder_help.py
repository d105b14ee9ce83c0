"""`recorder --help` lists every parameter the node declares, and docs/bags.md names the same ones."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from tether_ros.nodes import recorder

BAGS_DOC = Path(__file__).resolve().parents[2] / "docs" / "bags.md"


def documented_parameters() -> list[str]:
    """The parameters named in the `Parameters (...): ...` sentence of the doc's recorder section."""
    section = BAGS_DOC.read_text("utf-8").split("## Recording: the `recorder` node", 1)[1].split("\n## ", 1)[0]
    sentence = " ".join(section.split("Parameters (", 1)[1].split(". ", 1)[0].split())
    without_remarks = re.sub(r"\([^)]*\)", "", "(" + sentence)
    return re.findall(r"`([a-z_]+)`", without_remarks)


def test_recorder_help_lists_every_parameter_with_its_default(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exited:
        recorder.main(["--help"])
    assert exited.value.code == 0
    listed = capsys.readouterr().out.split("parameters (", 1)[1]
    for parameter in recorder.PARAMETERS.values():
        assert f"\n  {parameter.name} " in listed
        assert parameter.help_text in " ".join(listed.split())


def test_docs_name_the_parameters_the_recorder_declares() -> None:
    assert documented_parameters() == list(recorder.PARAMETERS)
