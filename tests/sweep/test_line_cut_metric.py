"""The ``line_cut`` metric: whether a case's line was cut or broke, from its run's applied sever events, so
that a sweep tells the fraction of cases whose line breaks (summary.md's flags)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pandas as pd

from tether_ros.core.scenario.schema import load_scenario, parse_scenario, read_yaml
from tether_ros.runner.headless import run_headless
from tether_ros.sweep.api import run_sweep
from tether_ros.sweep.metrics import FinishedRun, extract
from tether_ros.sweep.spec import load_sweep

from tests.sweep.helpers import REPOSITORY_ROOT, write_sweep

TSS1R_CUT = REPOSITORY_ROOT / "scenarios" / "v6_tss1r_cut.yaml"
DURATION_S = 200.0
CUT_TIMES_S = [0.0, 50.0, 150.0, 300.0, 1000.0]
"""The sever's time in each case: the last two come after the run's end, so only three cases are cut."""


def _cut_sweep() -> dict[str, Any]:
    return {
        "name": "cut_or_not",
        "base": str(TSS1R_CUT),
        "overrides": {"duration": DURATION_S},
        "parameters": [{"path": "events[break].time", "name": "cut_time", "values": CUT_TIMES_S}],
        "metrics": ["line_cut", "released_orbits"],
    }


def test_a_sweep_tells_which_cases_were_cut_when_and_the_share_cut(tmp_path: Path, dask_client: Any) -> None:
    sweep = write_sweep(tmp_path, _cut_sweep())
    outcome = run_sweep(load_sweep(sweep), tmp_path / "out", client=dask_client, progress=False, plots=False)
    table = pd.read_parquet(outcome.table).sort_values("cut_time")
    assert (table["status"] == "completed").all()
    expected_cut = [time <= DURATION_S for time in CUT_TIMES_S]
    assert table["line_cut"].astype(bool).tolist() == expected_cut
    assert not table["line_broke"].astype(bool).any()  # every cut is the scenario's own sever
    cut = table[table["line_cut"].astype(bool)]
    assert cut["first_cut_time"].tolist() == cut["cut_time"].tolist()
    assert table[~table["line_cut"].astype(bool)]["first_cut_time"].isna().all()
    assert cut["released[break.end1].perigee_radius"].notna().all()
    summary = (tmp_path / "out" / "summary.md").read_text(encoding="utf-8")
    share = sum(expected_cut) / len(CUT_TIMES_S)
    assert f"| `line_cut` | {len(CUT_TIMES_S)} | {sum(expected_cut)} | {share:.1%} |" in summary
    assert f"| `line_broke` | {len(CUT_TIMES_S)} | 0 | 0.0% |" in summary


def test_a_sever_the_scenario_did_not_schedule_is_a_break(tmp_path: Path) -> None:
    """The model's own cut (a break at strength) is a sever event the scenario does not list: here the run's
    cut 'break' is read against the same scenario with its sever named otherwise."""
    scenario = load_scenario(TSS1R_CUT)
    summary = run_headless(scenario, tmp_path / "bag")
    document = read_yaml(TSS1R_CUT.read_text(encoding="utf-8"))
    document["events"][0]["id"] = "scheduled_elsewhere"
    renamed = parse_scenario(document, "renamed.yaml")
    assert extract(FinishedRun.from_bag(scenario, summary, tmp_path / "bag"), ["line_cut"]) == {
        "line_cut": True, "line_broke": False, "first_cut_time": 0.0}  # fmt: skip
    assert extract(FinishedRun.from_bag(renamed, summary, tmp_path / "bag"), ["line_cut"]) == {
        "line_cut": True, "line_broke": True, "first_cut_time": 0.0}  # fmt: skip


def test_a_run_without_a_cut_is_neither_cut_nor_broken_and_has_no_cut_time(tmp_path: Path) -> None:
    """S10 releases its payload (an event, not a cut)."""
    document = read_yaml((REPOSITORY_ROOT / "scenarios" / "s10_hanging_release.yaml").read_text(encoding="utf-8"))
    scenario = parse_scenario(document, "s10_hanging_release.yaml")
    summary = run_headless(scenario, tmp_path / "bag")
    assert extract(FinishedRun.from_bag(scenario, summary, tmp_path / "bag"), ["line_cut"]) == {
        "line_cut": False, "line_broke": False}  # fmt: skip
