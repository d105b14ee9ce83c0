"""The results of a sweep: one Parquet table (a row per case) and summary.md with its statistics.

Columns, in order: ``case_index``, ``case_id``, the parameters (by name), ``sample`` (draws only), the
metrics' columns in the order the metrics are listed, ``status`` (completed, end_stop, event_refused,
integration_failed, error), ``error`` and ``wall_s``.
"""

from __future__ import annotations

import math
import os
import uuid
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from tether_ros.sweep.cases import Case, Shape
from tether_ros.sweep.metrics import unit_of
from tether_ros.sweep.rows import DamagedRowError, read_row, result_path
from tether_ros.sweep.spec import LoadedSweep
from tether_ros.sweep.task import (
    BOOKKEEPING_COLUMNS,
    ERROR_STATUS,
    LEADING_COLUMNS,
    SAMPLE_COLUMN,
    TRAILING_COLUMNS,
)

if TYPE_CHECKING:
    import pandas as pd

TABLE_NAME = "results.parquet"
SUMMARY_NAME = "summary.md"
QUANTILES = (0.05, 0.5, 0.95)
ERRORS_LISTED = 20
"""Failed cases named one by one in summary.md; the rest are counted."""


def collect_rows(directory: Path, cases: Sequence[Case]) -> tuple[dict[str, dict[str, Any]], dict[Path, str]]:
    """The intact row of every case that has one, by case id in the sweep's order (each at the case's index in
    this expansion of the sweep), and the damaged rows' files with what is wrong with each."""
    rows: dict[str, dict[str, Any]] = {}
    damaged: dict[Path, str] = {}
    for case in cases:
        path = result_path(directory, case.case_id)
        if not path.exists() and not path.is_symlink():
            continue
        try:
            row = read_row(path, case.case_id, case.row_values)
        except DamagedRowError as error:
            damaged[path] = str(error)
            continue
        rows[case.case_id] = {**row, "case_index": case.index}
    return rows, damaged


def metric_columns(table: pd.DataFrame, sweep: LoadedSweep) -> list[str]:
    """The metrics' columns: every column that is neither bookkeeping nor a parameter."""
    fixed = set(BOOKKEEPING_COLUMNS) | {parameter.column for parameter in sweep.spec.parameters}
    return [column for column in table.columns if column not in fixed]


def to_table(rows: Sequence[dict[str, Any]], sweep: LoadedSweep) -> pd.DataFrame:
    import pandas as pd

    parameters = [parameter.column for parameter in sweep.spec.parameters]
    table = pd.DataFrame.from_records(list(rows))
    if table.empty:
        return pd.DataFrame(columns=[*LEADING_COLUMNS, *parameters, *TRAILING_COLUMNS])
    middle = [column for column in table.columns if column not in (*LEADING_COLUMNS, *parameters, *TRAILING_COLUMNS)]
    if SAMPLE_COLUMN in middle:
        middle.remove(SAMPLE_COLUMN)
        parameters.append(SAMPLE_COLUMN)
    table = table[[*LEADING_COLUMNS, *parameters, *middle, *TRAILING_COLUMNS]]
    return table.sort_values("case_index", kind="stable").reset_index(drop=True)


def write_table(table: pd.DataFrame, path: Path) -> None:
    """Parquet through pyarrow, written whole (temporary file, then os.replace)."""
    temporary = path.with_name(f".{path.name}.{uuid.uuid4().hex[:8]}.tmp")
    table.to_parquet(temporary, engine="pyarrow", index=False)
    os.replace(temporary, path)


MIN_DIGITS = 4
MAX_DIGITS = 17
"""Significant digits of summary.md's numbers: enough to tell a metric's min from its max (a perigee of
6.728e6 m that varies by metres needs 8), 17 at most (every digit a float has)."""
SPREAD_DIGITS = 3
"""Digits of the spread shown beyond the first that differs between min and max."""


def digits_for(values: Sequence[float]) -> int:
    """Significant digits that show the spread of ``values``: its span's first digits beside their magnitude."""
    finite = [value for value in values if math.isfinite(value)]
    if not finite:
        return MIN_DIGITS
    largest, span = max(abs(value) for value in finite), max(finite) - min(finite)
    if span == 0.0 or largest == 0.0:
        return MIN_DIGITS
    return max(MIN_DIGITS, min(MAX_DIGITS, math.ceil(math.log10(largest / span)) + SPREAD_DIGITS))


def _number(value: float, digits: int) -> str:
    if math.isnan(value):
        return ""
    return f"{value:.{digits}g}"


def _is_flag(column: pd.Series) -> bool:
    """A column of booleans (``ended_early``, ``escape``), possibly missing in some rows (object dtype then)."""
    import numpy as np

    present = column.dropna()
    return bool(len(present)) and all(isinstance(value, bool | np.bool_) for value in present)


def summary_markdown(table: pd.DataFrame, sweep: LoadedSweep, shape: Shape, total: int) -> str:
    """summary.md: the sweep, its cases by status, its failures, each metric's statistics, its fractions."""
    import pandas as pd

    spec = sweep.spec
    lines = [f"# Sweep {spec.name}", ""]
    if spec.description:
        lines += [spec.description, ""]
    lines += [f"Base scenario: `{sweep.base_path}`; shape: {shape}; {total} cases, {len(table)} with a result.", ""]
    lines += ["| parameter | unit | paths | values |", "|---|---|---|---|"]
    for parameter in spec.parameters:
        column = table[parameter.column] if parameter.column in table else pd.Series(dtype=float)
        described = parameter.kind if parameter.is_distribution else f"{column.nunique()} values"
        lines.append(
            f"| {parameter.column} | {parameter.unit} | {', '.join(f'`{path}`' for path in parameter.paths)} | "
            f"{parameter.kind}: {getattr(parameter, parameter.kind)!r} ({described}) |".replace("\n", " ")
        )
    lines += ["", "| status | cases |", "|---|---|"]
    for status, count in table["status"].value_counts().items() if len(table) else ():
        lines.append(f"| {status} | {count} |")
    failed = table[table["status"] == ERROR_STATUS] if len(table) else table
    if len(failed):
        lines += ["", "## Failed cases", ""]
        for _, row in failed.head(ERRORS_LISTED).iterrows():
            lines.append(f"- `{row['case_id']}`: {str(row['error']).splitlines()[0]}")
        if len(failed) > ERRORS_LISTED:
            lines.append(f"- and {len(failed) - ERRORS_LISTED} more (the table's `error` column)")
    completed = table[table["status"] != ERROR_STATUS] if len(table) else table
    columns = metric_columns(table, sweep)
    flags = [column for column in columns if _is_flag(completed[column])]
    numeric = [
        column
        for column in columns
        if column not in flags
        and pd.api.types.is_numeric_dtype(table[column])
        and not pd.api.types.is_bool_dtype(table[column])
    ]
    if numeric:
        lines += ["", "## Metrics (cases with a result, failures left out)", ""]
        lines += [
            "| metric | unit | count | mean | std | min | 5 % | median | 95 % | max |",
            "|---|---|---|---|---|---|---|---|---|---|",
        ]
        for column in numeric:
            values = pd.to_numeric(completed[column], errors="coerce").astype(float)
            finite = values[values.map(math.isfinite)]
            statistics = [finite.mean(), finite.std(), finite.min(), *finite.quantile(list(QUANTILES)), finite.max()]
            digits = digits_for(list(finite))
            lines.append(
                f"| `{column}` | {unit_of(column)} | {len(finite)} | "
                + " | ".join(_number(float(v), digits) for v in statistics)
                + " |"
            )
    if flags:
        lines += ["", "## Flags (cases with a result, failures left out)", ""]
        lines += ["| flag | cases with it | true | share true |", "|---|---|---|---|"]
        for column in flags:
            present = completed[column].dropna().astype(bool)
            true_share = f"{present.mean():.1%}" if len(present) else ""
            lines.append(f"| `{column}` | {len(present)} | {int(present.sum())} | {true_share} |")
    if spec.fractions:
        lines += ["", "## Fractions", ""]
        for fraction in spec.fractions:
            if fraction.column not in table:
                lines.append(f"- {fraction.name}: column `{fraction.column}` is not in the table")
                continue
            values = pd.to_numeric(completed[fraction.column], errors="coerce").astype(float)
            inside = int(((values >= fraction.min) & (values <= fraction.max)).sum())
            share = inside / len(completed) if len(completed) else float("nan")
            lines.append(
                f"- {fraction.name}: {inside} of {len(completed)} cases with a result ({share:.1%}) have "
                f"`{fraction.column}` in [{fraction.min:.6g}, {fraction.max:.6g}] {unit_of(fraction.column)}".rstrip()
            )
    wall = table["wall_s"].astype(float) if len(table) else pd.Series(dtype=float)
    if len(wall):
        lines += [
            "",
            f"Wall time per case: median {wall.median():.3g} s, max {wall.max():.3g} s, total {wall.sum():.4g} s.",
        ]
    return "\n".join(lines) + "\n"
