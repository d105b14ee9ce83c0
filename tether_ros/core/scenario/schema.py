"""Scenario files: one YAML document describes a run, validated before anything starts.

The schema is strict: an unknown key, a wrong type, a missing physical quantity or a non-physical value is
refused with a :class:`ScenarioError` whose message names the offending key (``tether.half_length: ...``).
All quantities are SI units and radians, as in the messages (REP 103); docs/scenarios.md lists every key.
"""

from __future__ import annotations

import math
import re
import stat
from pathlib import Path
from typing import Annotated, Any, Union

import yaml
from pydantic import (
    BaseModel,
    Discriminator,
    Field,
    SerializerFunctionWrapHandler,
    Tag,
    ValidationError,
    field_serializer,
    model_validator,
)
from pydantic.fields import FieldInfo

from tether_ros.core import registry
from tether_ros.core.errors import CoreError
from tether_ros.core.physics.model import SystemParameters
from tether_ros.core.physics.orbits import EARTH_RADIUS_M
from tether_ros.core.run.control import LAWS
from tether_ros.core.scenario.bounds import (
    MAX_CONTROL_STEPS,
    MAX_EVENTS,
    MAX_GRAVITY_ELEMENTS,
    MAX_INTEGER_CHARS,
    MAX_NAME_CHARS,
    MAX_NESTING_DEPTH,
    MAX_SCENARIO_BYTES,
    MAX_TURNS,
    MIN_CONTROL_STEP_S,
    STAMP_MAX_S,
)
from tether_ros.core.scenario.events import check_event_order
from tether_ros.core.scenario.keys import event_key, located, suggestion, without_tags
from tether_ros.core.scenario.sections import (
    Actuators,
    Controller,
    Earth,
    Ends,
    Event,
    Facility,
    InitialState,
    Integrator,
    KeyedValueError,
    Outrigger,
    Publish,
    Record,
    Section,
    Tether,
    Time,
)
from tether_ros.core.spec import ModelSpec

TETHER_TYPE_MESSAGE = "Input should be a valid dictionary or instance of Tether"
"""What a ``tether`` that is no mapping is told (as pydantic tells a section that is none)."""


class ScenarioError(CoreError, ValueError):
    """A scenario file that cannot be run; the message names the file and the key."""


class Scenario(Section):
    name: Annotated[str, Field(min_length=1, max_length=MAX_NAME_CHARS, pattern=r"^[A-Za-z0-9_.-]+$")]
    description: str = ""
    duration: Annotated[float, Field(gt=0.0, le=STAMP_MAX_S, allow_inf_nan=False)]
    control_step: Annotated[float, Field(ge=MIN_CONTROL_STEP_S, allow_inf_nan=False)]
    earth: Earth = Earth()
    facility: Facility
    tether: Tether
    """The section of the model ``tether.model`` names (:func:`tether_sections`, set below)."""
    ends: Ends
    outrigger: Outrigger | None = None
    gravity_elements: Annotated[int, Field(le=MAX_GRAVITY_ELEMENTS)] = SystemParameters.gravity_elements
    axial_drive: bool = SystemParameters.axial_drive
    actuators: Actuators = Actuators()
    initial_state: InitialState
    controller: Controller = Controller()
    events: Annotated[list[Event], Field(max_length=MAX_EVENTS)] = Field(default_factory=list)
    integrator: Integrator = Integrator()
    time: Time = Time()
    record: Record = Record()
    publish: Publish = Publish()

    @model_validator(mode="before")
    @classmethod
    def _the_model_s_keys(cls, data: object) -> object:
        """The tether's keys of other models refused naming the model (left out when null), and the model's
        integrator for a scenario without an ``integrator`` section."""
        if not isinstance(data, dict):
            return data
        tether = data.get("tether")
        if not isinstance(tether, dict):
            return data
        spec = _spec_of(tether)
        foreign = _foreign_keys(spec)
        for key, value in tether.items():
            if key in foreign and value is not None:
                others = " or ".join(foreign[key])
                raise KeyedValueError(
                    f"tether.{key}",
                    f"applies to the {others} model only, and this tether is {spec.name} (set model: {others})",
                )
        data = {**data, "tether": {key: value for key, value in tether.items() if key not in foreign}}
        if "integrator" not in data and spec.integrator is not None:
            data["integrator"] = dict(spec.integrator)
        return data

    @field_serializer("tether", mode="wrap")
    def _every_model_s_keys(self, tether: Tether, serialize: SerializerFunctionWrapHandler) -> dict[str, Any]:
        """Every registered model's keys, null where this tether's model has none, in the table's order: the
        canonical YAML of a scenario (in a bag's metadata) is the same whatever the model."""
        dumped: dict[str, Any] = serialize(tether)
        keys = dict.fromkeys(key for spec in registry.MODELS.values() for key in spec.section.model_fields)
        return {key: dumped.get(key) for key in keys}

    @model_validator(mode="after")
    def _cross_checks(self) -> Scenario:
        if self.control_step > self.duration:
            raise KeyedValueError("control_step", f"must not exceed duration ({self.duration} s)")
        steps = self.duration / self.control_step
        if steps > MAX_CONTROL_STEPS:
            raise KeyedValueError(
                "control_step",
                f"{self.control_step} s makes {steps:.4g} steps of duration {self.duration} s, more than "
                f"{MAX_CONTROL_STEPS:,}",
            )
        self._check_rates()
        self._check_initial_position()
        wanted_modes = set(self.controller.modes).union(*self.controller.on_event.values())
        for mode, law in LAWS.items():
            if mode in wanted_modes and law.needs_axial_drive and not self.axial_drive:
                raise KeyedValueError("axial_drive", f"controller mode {mode} needs axial_drive: true")
        seen: dict[str, int] = {}
        first_of_group: dict[str, Event] = {}
        for index, event in enumerate(self.events):
            if event.id in seen:
                raise KeyedValueError(
                    f"events.{index}.id", f"duplicate id {event.id!r} (events.{seen[event.id]} has it too)"
                )
            seen[event.id] = index
            if not event.group:
                continue
            first = first_of_group.setdefault(event.group, event)
            for key in ("kind", "trigger", "time"):
                if getattr(event, key) != getattr(first, key):
                    raise KeyedValueError(
                        f"{event_key(event.id)}.{key}", f"differs from {first.id!r} in the same group {event.group!r}"
                    )
        z = self.initial_state.start_z
        tips = (self.tether.half_length, -self.tether.half_length)
        bodies = (self.ends.end1.core(), self.ends.end2.core())
        cuts = registry.MODELS[self.tether.model].cut_rule(self.tether)
        check_event_order(bodies, tips, z, self.events, self.duration, self.axial_drive, cuts)
        return self

    def _check_rates(self) -> None:
        """Rates within :data:`MAX_TURNS` over the run; the gains of the loops that may run within the stability
        of a loop sampled once a control step (each law's ``unstable`` of :data:`~tether_ros.core.run.control.LAWS`)."""
        step = self.control_step
        rates: list[tuple[str, float | None]] = []
        coordinates, orbit = self.initial_state.coordinates, self.initial_state.com_orbit
        if coordinates is not None:
            rates += [
                ("initial_state.coordinates.theta_dot", coordinates.theta_dot),
                ("initial_state.coordinates.psi_dot", coordinates.psi_dot),
                ("initial_state.coordinates.psi_dot", coordinates.theta_dot + coordinates.psi_dot),
                ("initial_state.coordinates.beta_dot", coordinates.beta_dot),
            ]
        if orbit is not None:
            rates += [("initial_state.com_orbit.spin_rate", orbit.spin_rate)]
            rates += [("initial_state.com_orbit.psi_dot", orbit.psi_dot)]
        spin = self.controller.spin_rate
        if spin is not None:
            rates += [("controller.spin_rate.target_spin_rate", spin.target_spin_rate)]
            shortest_tip_radius = self.tether.half_length - (self.actuators.z_max or 0.0)
            # A z_max beyond the tether has no tip radius: the core refuses it (build_run), not a rate here.
            if spin.target_tip_speed is not None and shortest_tip_radius > 0.0:
                rates += [("controller.spin_rate.target_tip_speed", spin.target_tip_speed / shortest_tip_radius)]
        for key, rate in rates:
            if rate is not None and not abs(rate) <= max_rate(self.duration):
                raise KeyedValueError(
                    key,
                    f"{rate:.4g} rad/s turns more than {MAX_TURNS:g} times in {self.duration} s "
                    f"(at most {max_rate(self.duration):.4g} rad/s)",
                )
        wanted = set(self.controller.modes).union(*self.controller.on_event.values())
        unstable = [
            found for mode, law in LAWS.items() if mode in wanted for found in law.unstable(self.controller, step)
        ]
        if unstable:
            raise KeyedValueError(*unstable[0])

    def _check_initial_position(self) -> None:
        """The facility on the tether and within its end stops; the whole tether above the Earth's surface."""
        half_length = self.tether.half_length
        initial = self.initial_state
        z, z_key, z_max = initial.start_z, f"initial_state.{initial.form}.z", self.actuators.z_max
        if not abs(z) < half_length:
            raise KeyedValueError(z_key, f"{z} m is off the tether (half_length {half_length} m)")
        if z_max is not None and not abs(z) <= z_max:
            raise KeyedValueError(z_key, f"{z} m is beyond actuators.z_max")
        # The rates of what the model holds fixed (z without the axial drive, beta without an outrigger) are the
        # core's rule: the plant's layout refuses them (build_run).
        coordinates, orbit = initial.coordinates, initial.com_orbit
        if coordinates is not None:
            key, lowest = "initial_state.coordinates.r", coordinates.r
        else:
            assert orbit is not None  # InitialState requires one of the two forms
            key, lowest = "initial_state.com_orbit.perigee_radius", orbit.perigee_radius
        if not lowest - half_length > EARTH_RADIUS_M:
            raise KeyedValueError(
                key,
                f"{lowest} m puts the tether (half_length {half_length} m) into the Earth (radius {EARTH_RADIUS_M} m)",
            )


def _spec_of(tether: dict[Any, Any]) -> ModelSpec:
    """The model a tether mapping names (the default model's when it does not say); refused naming the models."""
    name = tether.get("model", registry.DEFAULT_MODEL)
    spec = registry.MODELS.get(name) if isinstance(name, str) else None
    if spec is None:
        names = [repr(known) for known in registry.MODELS]
        choices = f"{', '.join(names[:-1])} or {names[-1]}" if len(names) > 1 else names[0]
        raise KeyedValueError("tether.model", f"Input should be {choices}")
    return spec


def _foreign_keys(spec: ModelSpec) -> dict[str, list[str]]:
    """The tether keys of the other models that ``spec``'s section does not have, each with those models."""
    own = spec.section.model_fields
    foreign: dict[str, list[str]] = {}
    for other in registry.MODELS.values():
        for key in other.section.model_fields:
            if key not in own:
                foreign.setdefault(key, []).append(other.name)
    return foreign


def _model_of(tether: Any) -> str | None:
    """The tag of a tether for the union of sections: its model, the default model's when a mapping does not
    say (a name the table does not have was refused before, by :meth:`Scenario._the_model_s_keys`)."""
    if isinstance(tether, dict):
        name = tether.get("model", registry.DEFAULT_MODEL)
        return name if isinstance(name, str) else None
    return getattr(tether, "model", None)


def tether_sections() -> Any:
    """The ``tether`` section's type: the registered models' sections, a union discriminated by ``model``."""
    members = tuple(Annotated[spec.section, Tag(name)] for name, spec in registry.MODELS.items())
    return Annotated[
        Union[members],  # noqa: UP007 (a union built from a tuple of types)
        Discriminator(_model_of, custom_error_type="tether_type", custom_error_message=TETHER_TYPE_MESSAGE),
    ]


def _rebuild_schema() -> None:
    """The scenario schema with the sections of the models registered now."""
    Scenario.model_fields["tether"] = FieldInfo.from_annotation(tether_sections())
    Scenario.model_rebuild(force=True)


_rebuild_schema()
registry.on_change(_rebuild_schema)


def max_rate(duration: float) -> float:
    """rad/s, the fastest rotation a run of ``duration`` seconds may have (:data:`MAX_TURNS`)."""
    return 2.0 * math.pi * MAX_TURNS / duration


class _SafeLoaderWithFloats(yaml.SafeLoader):
    """PyYAML follows YAML 1.1, which reads ``1e-10`` as a string; scenario authors mean a number.

    It also refuses what PyYAML lets through: a key given twice in one mapping (PyYAML keeps the last),
    nesting deeper than :data:`MAX_NESTING_DEPTH` (PyYAML recurses once per level, to a RecursionError) and
    an integer longer than :data:`MAX_INTEGER_CHARS` (Python refuses more than 4,300 digits).
    """

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self._depth = 0

    def compose_node(self, parent: yaml.Node | None, index: int) -> yaml.Node | None:
        self._depth += 1
        try:
            if self._depth > MAX_NESTING_DEPTH:
                mark = self.peek_event().start_mark  # type: ignore[no-untyped-call]
                raise yaml.YAMLError(
                    f"nested more than {MAX_NESTING_DEPTH} levels deep at line {mark.line + 1}, "
                    f"column {mark.column + 1}"
                )
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        first: dict[Any, yaml.Mark] = {}
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue  # merged keys may be overridden: that is what a merge is for
            key = self.construct_object(key_node, deep=deep)
            mark = key_node.start_mark
            try:
                earlier = first.setdefault(key, mark)
            except TypeError:
                continue  # an unhashable key: PyYAML's own construct_mapping refuses it below
            if earlier is not mark:
                raise yaml.YAMLError(f"duplicate key {key!r} {_places(earlier, mark)}")
        mapping: dict[Any, Any] = super().construct_mapping(node, deep=deep)
        return mapping

    def construct_yaml_int(self, node: yaml.ScalarNode) -> int:
        if len(node.value) > MAX_INTEGER_CHARS:
            mark = node.start_mark
            raise yaml.YAMLError(
                f"an integer of {len(node.value):,} characters at line {mark.line + 1}, column {mark.column + 1}: "
                f"more than {MAX_INTEGER_CHARS:,} (no scenario value needs more than 20)"
            )
        value: int = super().construct_yaml_int(node)
        return value


def _places(earlier: yaml.Mark, later: yaml.Mark) -> str:
    """Where a key was given twice: two lines, or two columns of one line (a flow mapping)."""
    if earlier.line != later.line:
        return f"on lines {earlier.line + 1} and {later.line + 1}"
    return f"on line {later.line + 1}, columns {earlier.column + 1} and {later.column + 1}"


_SafeLoaderWithFloats.add_constructor("tag:yaml.org,2002:int", _SafeLoaderWithFloats.construct_yaml_int)


_SafeLoaderWithFloats.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(
        r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
        |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
        |\.[0-9_]+(?:[eE][-+][0-9]+)?
        |[-+]?\.(?:inf|Inf|INF)
        |\.(?:nan|NaN|NAN))$""",
        re.VERBOSE,
    ),
    list("-+0123456789."),
)


def describe_validation_error(
    error: ValidationError, source: str, model: type[BaseModel] | None = None, document: Any = None
) -> str:
    """One line per problem, ``SOURCE: dotted.key: message``, as every schema of the project reports them.

    With the ``model`` validated, an unknown key is told the known key it is near; with the ``document``, an
    event is named by its id (:mod:`tether_ros.core.scenario.keys`).
    """
    lines = []
    for problem in error.errors():
        parts: list[str | int] = list(problem["loc"])
        cause = problem.get("ctx", {}).get("error")
        if isinstance(cause, KeyedValueError):
            parts.append(cause.key)
        location = located(without_tags(model, parts) if model is not None else parts, document) or "(top level)"
        message = problem["msg"].removeprefix("Value error, ")
        if problem["type"] == "extra_forbidden":
            message = "unknown key" + (suggestion(model, parts) if model is not None else "")
        elif problem["type"] == "missing":
            message = "missing required key"
        lines.append(f"{source}: {location}: {message}")
    return "\n".join(lines)


def parse_scenario(document: Any, source: str = "<scenario>") -> Scenario:
    """Validate an already-parsed YAML document; raise :class:`ScenarioError` naming every bad key."""
    if not isinstance(document, dict):
        raise ScenarioError(f"{source}: a scenario must be a YAML mapping, not {type(document).__name__}")
    try:
        return Scenario.model_validate(document)
    except ValidationError as error:
        raise ScenarioError(describe_validation_error(error, source, Scenario, document)) from None


def read_yaml(text: str, source: str = "<scenario>") -> Any:
    """Parse YAML safely, reading ``1e-10`` as a number (as YAML 1.2 does)."""
    try:
        return yaml.load(text, Loader=_SafeLoaderWithFloats)
    except yaml.YAMLError as error:
        raise ScenarioError(f"{source}: not valid YAML: {error}") from None


def load_scenario_text(text: str, source: str = "<scenario>") -> Scenario:
    return parse_scenario(read_yaml(text, source), source)


def read_scenario_text(path: str | Path) -> str:
    """The text of a scenario file: a regular file of at most :data:`MAX_SCENARIO_BYTES`, in UTF-8.

    Checked before reading, so that a FIFO, a device (``/dev/zero``) or a directory is refused, not read
    without end or blocked on.
    """
    path = Path(path)
    try:
        status = path.stat()
        if not stat.S_ISREG(status.st_mode):
            raise ScenarioError(f"{path}: cannot read scenario: not a regular file ({_file_kind(status.st_mode)})")
        if status.st_size > MAX_SCENARIO_BYTES:
            raise ScenarioError(
                f"{path}: cannot read scenario: {status.st_size:,} bytes, more than {MAX_SCENARIO_BYTES:,}"
            )
        with path.open("rb") as stream:
            data = stream.read(MAX_SCENARIO_BYTES + 1)
    except OSError as error:
        raise ScenarioError(f"{path}: cannot read scenario: {error.strerror or error}") from None
    if len(data) > MAX_SCENARIO_BYTES:  # it grew after stat()
        raise ScenarioError(f"{path}: cannot read scenario: more than {MAX_SCENARIO_BYTES:,} bytes")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as error:
        raise ScenarioError(
            f"{path}: not UTF-8: byte 0x{data[error.start]:02x} at offset {error.start} ({error.reason})"
        ) from None


def _file_kind(mode: int) -> str:
    kinds = (
        (stat.S_ISDIR, "a directory"),
        (stat.S_ISFIFO, "a FIFO"),
        (stat.S_ISCHR, "a character device"),
        (stat.S_ISBLK, "a block device"),
        (stat.S_ISSOCK, "a socket"),
    )
    return next((name for test, name in kinds if test(mode)), "not a file")


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file."""
    return load_scenario_text(read_scenario_text(path), str(path))


def scenario_to_yaml(scenario: Scenario) -> str:
    """The scenario as canonical YAML (stored in a bag's metadata so a run can be traced to its input)."""
    text: str = yaml.safe_dump(scenario.model_dump(mode="json"), sort_keys=False)
    return text
