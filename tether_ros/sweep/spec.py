"""Sweep files: a base scenario, the parameters to vary, the metrics to keep; validated before anything starts.

The schema is strict, as the scenario's: an unknown key, a wrong type, a path that does not exist in
the base scenario, an unknown metric or a distribution without a seed is refused with a
:class:`~tether_ros.sweep.errors.SweepError` naming the file and the key (``parameters.1.normal.std: ...``).
docs/sweeps.md lists every key.
"""

from __future__ import annotations

import math
import stat
from dataclasses import dataclass
from decimal import Decimal
from pathlib import Path
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from tether_ros.core.scenario.schema import (
    Scenario,
    ScenarioError,
    describe_validation_error,
    load_scenario,
    parse_scenario,
    read_yaml,
)
from tether_ros.core.scenario.sections import KeyedValueError
from tether_ros.sweep import paths
from tether_ros.sweep.errors import SweepError
from tether_ros.sweep.metrics import METRICS, PEAK_STRESS_METRIC, RIGID_TWIN_METRIC, breaking_stress, metric_of_column
from tether_ros.sweep.task import BOOKKEEPING_COLUMNS

MAX_SWEEP_BYTES = 1024 * 1024
"""Bytes of a sweep file (the shipped ones have under 3 KB)."""
MAX_CASES = 100_000
"""Cases of one sweep: each writes a result file; a million headless runs is beyond any cluster we know of."""
MAX_NAME_CHARS = 80
"""A sweep's name; each case's scenario is named ``<sweep>.<case id>``, within the scenario's 100 characters."""
NAME_PATTERN = r"^[A-Za-z0-9_.-]+$"

INT64_MIN, INT64_MAX = -(2**63), 2**63 - 1
"""Integers a sweep holds: the table's columns are Arrow's int64."""
MAX_VALUE_CHARS = 200
"""A string value of a parameter (an integrator's name, a mode)."""
Finite = Annotated[float, Field(allow_inf_nan=False)]
Number = int | Finite
"""An int stays an int (a float would take one beyond 64 bits): value_problem bounds it."""
VALUE_KINDS = {bool: "booleans", int: "numbers", float: "numbers", str: "strings"}
"""The types a parameter's value may have (one kind per parameter, a column of one type), by kind."""
DISTRIBUTIONS = ("uniform", "normal", "log_uniform", "choice")
AXES = ("values", "range", "linspace")


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)


def value_problem(value: Any) -> str | None:
    """Why ``value`` cannot be a parameter's value (a number, a string or a boolean, as a column holds), or None."""
    kind = VALUE_KINDS.get(type(value))
    if kind is None:
        return f"{value!r:.60} is not a value a sweep can vary (a number, a string or a boolean)"
    if type(value) is int and not INT64_MIN <= value <= INT64_MAX:
        return f"{value:.6g} is beyond a 64-bit integer (write it as a float, {float(value):.6g})"
    if type(value) is float and not math.isfinite(value):
        return f"{value} is not finite"
    if type(value) is str and len(value) > MAX_VALUE_CHARS:
        return f"a string of {len(value):,} characters, more than {MAX_VALUE_CHARS}"
    return None


def check_values(values: list[Any]) -> list[Any]:
    """A list of values of one kind, each a column can hold, none repeated; KeyedValueError names the first bad one."""
    for index, value in enumerate(values):
        problem = value_problem(value)
        if problem is not None:
            raise KeyedValueError(str(index), problem)
    kinds = sorted({VALUE_KINDS[type(value)] for value in values})
    if len(kinds) > 1:
        raise ValueError(f"mixes {' and '.join(kinds)}: a parameter's values are of one kind")
    if len(set(values)) != len(values):
        raise ValueError("must not repeat a value (cases would repeat)")
    return values


class Range(_Strict):
    """``start``, ``start + step``, ... up to ``stop`` included, computed in decimal from the numbers as
    written, so that ``-1 + 18 * 0.1`` is the float ``0.8`` a scenario file writes, not 0.8000000000000003."""

    start: Number
    stop: Number
    step: Number

    @model_validator(mode="after")
    def _direction(self) -> Range:
        for key in ("start", "stop", "step"):
            problem = value_problem(getattr(self, key))
            if problem is not None:
                raise KeyedValueError(key, problem)
        if self.step == 0 or (decimal_of(self.stop) - decimal_of(self.start)) * decimal_of(self.step) < 0:
            raise ValueError(f"step {self.step} never goes from {self.start} to {self.stop}")
        return self

    @property
    def count(self) -> int:
        """How many values, computed in decimal (without listing them)."""
        return int((decimal_of(self.stop) - decimal_of(self.start)) / decimal_of(self.step)) + 1


class Linspace(_Strict):
    """``num`` evenly spaced values from ``start`` to ``stop``, both included (numpy.linspace)."""

    start: Finite
    stop: Finite
    num: Annotated[int, Field(ge=2, le=MAX_CASES)]

    @model_validator(mode="after")
    def _span(self) -> Linspace:
        if not math.isfinite(self.stop - self.start):
            raise ValueError(f"the span from {self.start} to {self.stop} overflows a float")
        return self


class Uniform(_Strict):
    low: Finite
    high: Finite

    @model_validator(mode="after")
    def _ordered(self) -> Uniform:
        if not self.low < self.high:
            raise ValueError(f"low ({self.low}) must be below high ({self.high})")
        if not math.isfinite(self.high - self.low):
            raise ValueError(f"the span from {self.low} to {self.high} overflows a float")
        return self


NORMAL_REACH_STD = 40.0
"""Standard deviations within which every draw of a normal lies (numpy's draws reach about 8)."""


class Normal(_Strict):
    mean: Finite
    std: Annotated[float, Field(gt=0.0, allow_inf_nan=False)]

    @model_validator(mode="after")
    def _finite_draws(self) -> Normal:
        if not math.isfinite(abs(self.mean) + NORMAL_REACH_STD * self.std):
            raise ValueError(f"draws of mean {self.mean} and std {self.std} overflow a float")
        return self


class LogUniform(_Strict):
    """Uniform in the logarithm: ``exp(uniform(log low, log high))``."""

    low: Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
    high: Annotated[float, Field(gt=0.0, allow_inf_nan=False)]

    @model_validator(mode="after")
    def _ordered(self) -> LogUniform:
        if not self.low < self.high:
            raise ValueError(f"low ({self.low}) must be below high ({self.high})")
        return self


class Choice(_Strict):
    values: Annotated[list[Any], Field(min_length=1, max_length=MAX_CASES)]
    weights: list[Annotated[float, Field(ge=0.0, allow_inf_nan=False)]] | None = None
    """Relative, normalised to 1; equal when left out."""

    _values = field_validator("values")(check_values)

    @model_validator(mode="after")
    def _weights(self) -> Choice:
        if self.weights is not None:
            if len(self.weights) != len(self.values):
                raise ValueError(f"{len(self.weights)} weights for {len(self.values)} values")
            total = sum(self.weights)  # inf when it overflows (math.fsum raises)
            if not total > 0.0:
                raise ValueError("weights must not all be 0")
            if not math.isfinite(total):
                raise ValueError(f"weights sum to {total}: they overflow a float (they are relative: scale them)")
        return self


class Parameter(_Strict):
    path: str | Annotated[list[str], Field(min_length=1)]
    """A dotted path into the scenario, or several set to the same value (events of one group)."""
    name: Annotated[str, Field(min_length=1)] | None = None
    """The column of the result table; the path when there is one."""
    unit: Annotated[str, Field(max_length=20)] = ""
    """Shown in summary.md and on the plots' axes (``m/s``, ``rad``)."""
    values: Annotated[list[Any], Field(min_length=1, max_length=MAX_CASES)] | None = None
    range: Range | None = None
    linspace: Linspace | None = None
    uniform: Uniform | None = None
    normal: Normal | None = None
    log_uniform: LogUniform | None = None
    choice: Choice | None = None

    @field_validator("values")
    @classmethod
    def _values(cls, values: list[Any] | None) -> list[Any] | None:
        return None if values is None else check_values(values)

    @model_validator(mode="after")
    def _one_kind(self) -> Parameter:
        given = [kind for kind in AXES + DISTRIBUTIONS if getattr(self, kind) is not None]
        if len(given) != 1:
            raise ValueError(
                f"give exactly one of {', '.join(AXES + DISTRIBUTIONS)} (given: {', '.join(given) or 'none'})"
            )
        if isinstance(self.path, list) and self.name is None:
            raise ValueError("a parameter of several paths needs a name")
        return self

    @property
    def kind(self) -> str:
        return next(kind for kind in AXES + DISTRIBUTIONS if getattr(self, kind) is not None)

    @property
    def is_distribution(self) -> bool:
        return self.kind in DISTRIBUTIONS

    @property
    def paths(self) -> tuple[str, ...]:
        return (self.path,) if isinstance(self.path, str) else tuple(self.path)

    @property
    def column(self) -> str:
        return self.name if self.name is not None else self.paths[0]

    @property
    def count(self) -> int:
        """The values of an axis (without listing them); 1 for a distribution (it draws per sample)."""
        if self.values is not None:
            return len(self.values)
        if self.range is not None:
            return self.range.count
        if self.linspace is not None:
            return self.linspace.num
        return 1


class Fraction(_Strict):
    """Reported in summary.md: the fraction of completed cases whose ``column`` lies in [min, max]."""

    name: Annotated[str, Field(min_length=1)]
    column: Annotated[str, Field(min_length=1)]
    min: Annotated[float, Field(allow_inf_nan=True)] = -math.inf
    max: Annotated[float, Field(allow_inf_nan=True)] = math.inf


class RigidTwinSpec(_Strict):
    """How the ``rigid_twin_orbits`` metric runs each case again on the rigid model (its rigid twin)."""

    shift: dict[str, Annotated[float, Field(allow_inf_nan=False)]] = Field(default_factory=dict)
    """Added to the case's value at each path (a number in the base) for the twin: a release time moved to the
    rigid line's own alignment, so that each line is thrown at its own plus the case's timing error."""


class SweepSpec(_Strict):
    name: Annotated[str, Field(min_length=1, max_length=MAX_NAME_CHARS, pattern=NAME_PATTERN)]
    description: str = ""
    base: Annotated[str, Field(min_length=1)]
    """The base scenario file, relative to the sweep file."""
    overrides: dict[str, Any] = Field(default_factory=dict)
    """Fixed changes to the base, by path (a shorter duration, a trigger changed to a time)."""
    parameters: Annotated[list[Parameter], Field(min_length=1)]
    samples: Annotated[int, Field(ge=1, le=MAX_CASES)] | None = None
    """Draws of the distributions (for each point of the grid of the other parameters)."""
    seed: Annotated[int, Field(ge=0)] | None = None
    """One seed for the whole sweep: each distribution draws from its own stream of it (numpy SeedSequence)."""
    metrics: Annotated[list[str], Field(min_length=1)]
    fractions: list[Fraction] = Field(default_factory=list)
    sections: list[dict[str, Any]] = Field(default_factory=list)
    """Grids of two: lines of every metric along one parameter with the other held, ``{name: value}``."""
    rigid_twin: RigidTwinSpec | None = None
    """For the ``rigid_twin_orbits`` metric (None: each case's scenario as it is, on the rigid model)."""

    @field_validator("metrics")
    @classmethod
    def _known_metrics(cls, names: list[str]) -> list[str]:
        unknown = [name for name in names if name not in METRICS]
        if unknown:
            raise ValueError(f"unknown metric {unknown[0]!r} (known: {', '.join(METRICS)})")
        if len(set(names)) != len(names):
            raise ValueError("must not repeat a metric")
        return names

    @model_validator(mode="after")
    def _consistent(self) -> SweepSpec:
        distributions = any(parameter.is_distribution for parameter in self.parameters)
        if distributions and (self.seed is None or self.samples is None):
            raise ValueError("a sweep with distributions needs seed and samples")
        if not distributions and self.samples is not None:
            raise ValueError("samples is for distributions; this sweep has none")
        columns = [parameter.column for parameter in self.parameters]
        for index, column in enumerate(columns):
            if column in columns[:index]:
                raise KeyedValueError(f"parameters.{index}.name", f"{column!r} names two parameters")
            _check_not_a_column(index, column, self.metrics)
        counts = [parameter.count for parameter in self.parameters]  # counted, not listed: 1e10 cases refused at once
        total = math.prod(counts) * (self.samples or 1)
        if total > MAX_CASES:
            factors = " x ".join(f"{count:,}" for count in counts if count > 1)
            draws = f" x {self.samples:,} samples" if self.samples else ""
            raise ValueError(f"{factors}{draws} = {total:,} cases, more than {MAX_CASES:,}")
        if self.rigid_twin is not None and RIGID_TWIN_METRIC not in self.metrics:
            raise KeyedValueError("rigid_twin", f"is read by the metric {RIGID_TWIN_METRIC!r} only, not in metrics")
        axes = [parameter.column for parameter in self.parameters if not parameter.is_distribution]
        for index, section in enumerate(self.sections):
            if len(section) != 1 or next(iter(section)) not in axes:
                raise KeyedValueError(
                    f"sections.{index}", f"must be one {{axis: value}} (axes: {', '.join(axes) or 'none'})"
                )
            problem = value_problem(next(iter(section.values())))
            if problem is not None:
                raise KeyedValueError(f"sections.{index}.{next(iter(section))}", problem)
        return self


def _check_not_a_column(index: int, column: str, metrics: list[str]) -> None:
    """A parameter's column must not be one the table has already: the row would hold one value for both."""
    if column in BOOKKEEPING_COLUMNS:
        raise KeyedValueError(
            f"parameters.{index}.name",
            f"{column!r} is a column of the table itself ({', '.join(BOOKKEEPING_COLUMNS)}): "
            "give the parameter another name",
        )
    metric = metric_of_column(column, metrics)
    if metric is not None:
        raise KeyedValueError(
            f"parameters.{index}.name",
            f"{column!r} is a column of the metric {metric!r}: give the parameter another name",
        )


def decimal_of(value: int | float) -> Decimal:
    # repr is the shortest text that reads back as the same float: 0.1, not 0.1000000000000000055...
    return Decimal(repr(value)) if isinstance(value, float) else Decimal(value)


@dataclass(frozen=True)
class LoadedSweep:
    """A validated sweep file with its base scenario, overrides applied."""

    spec: SweepSpec
    source: Path
    base_path: Path
    base: Scenario

    @property
    def base_document(self) -> dict[str, Any]:
        document: dict[str, Any] = self.base.model_dump()
        return document


def parse_sweep(document: Any, source: str = "<sweep>") -> SweepSpec:
    """Validate a parsed YAML document as a sweep (not yet against its base scenario)."""
    if not isinstance(document, dict):
        raise SweepError(f"{source}: a sweep must be a YAML mapping, not {type(document).__name__}")
    try:
        return SweepSpec.model_validate(document)
    except ValidationError as error:
        raise SweepError(describe_validation_error(error, source)) from None


def _read_text(path: Path) -> str:
    try:
        status = path.stat()
        if not stat.S_ISREG(status.st_mode):
            raise SweepError(f"{path}: cannot read sweep: not a regular file")
        if status.st_size > MAX_SWEEP_BYTES:
            raise SweepError(f"{path}: cannot read sweep: {status.st_size:,} bytes, more than {MAX_SWEEP_BYTES:,}")
        return path.read_text(encoding="utf-8")
    except OSError as error:
        raise SweepError(f"{path}: cannot read sweep: {error.strerror or error}") from None
    except UnicodeDecodeError as error:
        raise SweepError(f"{path}: not UTF-8 ({error.reason} at offset {error.start})") from None


def with_base(spec: SweepSpec, source: Path) -> LoadedSweep:
    """Load the base scenario, apply the overrides and check every path against it."""
    where = str(source)
    base_path = (source.parent / spec.base) if not Path(spec.base).is_absolute() else Path(spec.base)
    try:
        base = load_scenario(base_path)
    except ScenarioError as error:
        raise SweepError(f"{where}: base: {error}") from None
    document: dict[str, Any] = base.model_dump()
    for key in spec.overrides:
        try:
            paths.check_exists(document, key)
        except paths.PathError as error:
            raise SweepError(f"{where}: overrides.{key}: {error}") from None
    if spec.overrides:
        try:
            base = parse_scenario(paths.substitute(document, dict(spec.overrides)), f"{where}: overrides")
        except ScenarioError as error:
            raise SweepError(str(error)) from None
        document = base.model_dump()
    seen: dict[str, int] = {}
    for index, parameter in enumerate(spec.parameters):
        for path in parameter.paths:
            try:
                paths.check_exists(document, path)
            except paths.PathError as error:
                raise SweepError(f"{where}: parameters.{index}.path: {error}") from None
            if path in seen:
                raise SweepError(f"{where}: parameters.{index}.path: {path} is also varied by parameters.{seen[path]}")
            seen[path] = index
    for path in spec.rigid_twin.shift if spec.rigid_twin is not None else ():
        _check_shifted(document, path, where)
    if PEAK_STRESS_METRIC in spec.metrics and breaking_stress(base) is None:
        raise SweepError(
            f"{where}: metrics: {PEAK_STRESS_METRIC} is the stress over the strength the line breaks at, and the base "
            "(overrides applied) does not break: it needs a lumped tether with tether.break_at_strength: true"
        )
    return LoadedSweep(spec=spec, source=source, base_path=base_path, base=base)


def _check_shifted(document: dict[str, Any], path: str, where: str) -> None:
    """A path of ``rigid_twin.shift`` must hold a number in the base (overrides applied)."""
    try:
        value = paths.resolve(document, path)
    except paths.PathError as error:
        raise SweepError(f"{where}: rigid_twin.shift.{path}: {error}") from None
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise SweepError(f"{where}: rigid_twin.shift.{path}: holds {value!r} in the base, not a number to shift")


def load_sweep(path: str | Path) -> LoadedSweep:
    """Read and validate a sweep file and its base scenario; raises :class:`SweepError` naming the key."""
    source = Path(path)
    text = _read_text(source)
    try:
        document = read_yaml(text, str(source))
    except ScenarioError as error:
        raise SweepError(str(error)) from None
    return with_base(parse_sweep(document, str(source)), source)
