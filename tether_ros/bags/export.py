"""Export the topics of a bag as one CSV (and Parquet, when pyarrow is installed) file each."""

from __future__ import annotations

import importlib.util
from collections.abc import Collection, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from .analysis import TopicTable, read_topic
from .errors import BagError
from .reader import BagReader

CSV = "csv"
PARQUET = "parquet"
FORMATS = (CSV, PARQUET)
LENGTH_SUFFIX = ".length"  # an array or sequence field is exported as its length


class ExportFormatError(BagError):
    """An export format is unknown or its library is missing."""


def parquet_available() -> bool:
    return importlib.util.find_spec("pyarrow") is not None


def default_formats() -> tuple[str, ...]:
    return FORMATS if parquet_available() else (CSV,)


def file_stem(topic: str) -> str:
    """``/tether/state`` -> ``tether_state``."""
    return topic.strip("/").replace("/", "_") or "root"


@dataclass(frozen=True)
class ExportResult:
    files: tuple[Path, ...]
    rows: dict[str, int]  # topic -> exported rows


def flat_frame(table: TopicTable) -> pd.DataFrame:
    """The table as a DataFrame of scalars: sequences become their lengths."""
    frame = table.to_frame()
    for name in list(frame.columns):
        values = frame[name].to_numpy()
        if values.dtype == object and len(values) and not isinstance(values[0], str):
            frame[name + LENGTH_SUFFIX] = np.fromiter((len(v) for v in values), dtype=np.int64, count=len(values))
            frame = frame.drop(columns=name)
    return frame


def export_bag(
    bag: BagReader | Path | str,
    out_dir: Path | str,
    topics: Collection[str] | None = None,
    formats: Sequence[str] | None = None,
) -> ExportResult:
    """Write ``<out_dir>/<topic stem>.<format>`` for each topic (all topics by default)."""
    reader = bag if isinstance(bag, BagReader) else BagReader(bag)
    chosen = tuple(formats) if formats else default_formats()
    for fmt in chosen:
        if fmt not in FORMATS:
            raise ExportFormatError(f"unknown export format {fmt!r} (known: {', '.join(FORMATS)})")
        if fmt == PARQUET and not parquet_available():
            raise ExportFormatError("Parquet export needs pyarrow, which is not installed")
    names = list(reader.topics) if topics is None else list(topics)
    for name in names:
        reader.topic(name)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    rows: dict[str, int] = {}
    for name in names:
        frame = flat_frame(read_topic(reader, name))
        rows[name] = len(frame)
        for fmt in chosen:
            path = out / f"{file_stem(name)}.{fmt}"
            if fmt == CSV:
                frame.to_csv(path)
            else:
                frame.to_parquet(path)
            written.append(path)
    return ExportResult(tuple(written), rows)
