"""Build the report: run the cases' scenarios, judge them, write report.md and its figures.

Bags go to a temporary directory (removed afterwards unless one is given). Everything the report writes
is staged beside the output directory and moved in at the end; in the output directory only the files
of the previous generation (listed in its manifest) are removed, so hand-written files there survive.
"""

from __future__ import annotations

import os
import shutil
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import partial
from pathlib import Path

import matplotlib

from tether_ros.validation.cases import run_specs, select
from tether_ros.validation.checks import CaseResult, Status
from tether_ros.validation.data import RunData
from tether_ros.validation.invariants import evaluate_invariants
from tether_ros.validation.markdown import report_markdown
from tether_ros.validation.runs import RunRecord, run_all, shortened

REPORT_NAME = "report.md"
MANIFEST_NAME = ".generated"
"""Lists the files of the last generation, one per line, so that the next one replaces only those."""


@dataclass(frozen=True)
class ReportOptions:
    scenario_dir: Path
    output_dir: Path
    jobs: int = 2
    case_ids: tuple[str, ...] | None = None
    """Only these cases (all for None)."""
    max_duration_s: float | None = None
    """Cap every run's duration (a quick structural check; the numbers then mean nothing)."""
    bag_dir: Path | None = None
    """Keep the bags here; None: a temporary directory, removed at the end."""


@dataclass(frozen=True)
class ReportResult:
    report_path: Path
    results: tuple[CaseResult, ...]
    """The cases in report order, then the invariants."""
    records: tuple[RunRecord, ...]
    files: tuple[str, ...]
    """Every file written into the output directory."""
    wall_s: float


def replace_generated(staging: Path, output: Path) -> tuple[str, ...]:
    """Move the staged files into ``output``, after removing the previous generation's files."""
    output.mkdir(parents=True, exist_ok=True)
    manifest = output / MANIFEST_NAME
    if manifest.is_file():
        for name in manifest.read_text(encoding="utf-8").split():
            (output / Path(name).name).unlink(missing_ok=True)
    names = tuple(sorted(path.name for path in staging.iterdir() if path.is_file()))
    for name in names:
        os.replace(staging / name, output / name)
    manifest.write_text("".join(f"{name}\n" for name in names), encoding="utf-8")
    return names


def build_report(options: ReportOptions, log: Callable[[str], None] = lambda _line: None) -> ReportResult:
    """Run and judge every selected case; write ``<output_dir>/report.md`` and its figures."""
    matplotlib.use("Agg")
    started = time.monotonic()
    cases = select(options.case_ids)
    specs = run_specs(cases, options.scenario_dir)
    if options.max_duration_s is not None:
        specs = tuple(shortened(spec, options.max_duration_s) for spec in specs)
    with tempfile.TemporaryDirectory(prefix="tether-validation-bags-") as scratch:
        bag_root = options.bag_dir or Path(scratch)
        bag_root.mkdir(parents=True, exist_ok=True)
        log(f"running {len(specs)} scenarios on {options.jobs} processes, bags in {bag_root}")
        records = run_all(
            specs,
            bag_root,
            options.jobs,
            on_done=lambda record: log(
                f"  {record.key}: {record.status.value}, {record.simulated_s:,.0f} s simulated in {record.wall_s:.1f} s"
            ),
        )
        runs = {key: RunData(record) for key, record in records.items()}
        options.output_dir.parent.mkdir(parents=True, exist_ok=True)
        staging = Path(tempfile.mkdtemp(prefix=".validation-staging-", dir=options.output_dir.parent))
        try:
            results = [_evaluate(case.case_id, partial(case.evaluate, runs, staging), log) for case in cases]
            results.append(_evaluate("invariants", partial(evaluate_invariants, runs, list(records), staging), log))
            wall_s = time.monotonic() - started
            text = report_markdown(results, list(records.values()), options.jobs, wall_s)
            (staging / REPORT_NAME).write_text(text, encoding="utf-8")
            files = replace_generated(staging, options.output_dir)
        finally:
            shutil.rmtree(staging, ignore_errors=True)
    return ReportResult(options.output_dir / REPORT_NAME, tuple(results), tuple(records.values()), files, wall_s)


def _evaluate(name: str, evaluate: Callable[[], CaseResult], log: Callable[[str], None]) -> CaseResult:
    started = time.monotonic()
    result = evaluate()
    log(f"  {name}: {result.status.value} ({time.monotonic() - started:.1f} s)")
    return result


def failed_cases(results: Sequence[CaseResult]) -> list[str]:
    return [result.case_id for result in results if result.status is not Status.PASS]
