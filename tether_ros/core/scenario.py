"""Scenario files: one YAML document describes a run, validated before anything starts.

The schema is strict: an unknown key, a wrong type, a missing physical quantity or a non-physical value is
refused with a :class:`ScenarioError` whose message names the offending key (``tether.half_length: ...``).
All quantities are SI units and radians, as in the messages (REP 103); the README lists every key.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Annotated, Any, Literal

import yaml
from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)

from tether_ros.core.constants import MU_EARTH_PAPERS_M3PS2


class ScenarioError(ValueError):
    """A scenario file that cannot be run; the message names the file and the key."""


class _KeyedError(ValueError):
    """Raised by a cross-section check, naming the key (relative to the section) that is wrong."""

    def __init__(self, key: str, message: str) -> None:
        super().__init__(message)
        self.key = key


Positive = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(ge=0.0, allow_inf_nan=False)]
Finite = Annotated[float, Field(allow_inf_nan=False)]
Vector2 = Annotated[list[Finite], Field(min_length=2, max_length=2, description="x, y in frame 'eci'")]
Limit = Annotated[float, Field(allow_inf_nan=True)]
"""An actuator limit: positive, ``.inf`` (unlimited) allowed; checked by the validator below."""


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)


class Earth(_Section):
    mu: Positive = MU_EARTH_PAPERS_M3PS2


class Facility(_Section):
    mass: Positive
    radius: NonNegative = 0.5


class Taper(_Section):
    """Constant-stress taper of Sun et al.: each sub-span sized for its end body at a design tip speed."""

    strength: Positive
    design_tip_speed: Positive
    """m/s; Sun et al. take 1.08 times the capture speed of the tip relative to the facility."""
    design_tip_mass: Positive
    """kg, the end body (payload plus capture equipment) each sub-span is sized to carry."""


class Tether(_Section):
    half_length: Positive
    material_density: Positive
    cross_section_area: Positive | None = None
    taper: Taper | None = None

    @model_validator(mode="after")
    def _one_mass_law(self) -> Tether:
        if (self.cross_section_area is None) == (self.taper is None):
            raise ValueError("give exactly one of cross_section_area (uniform) and taper")
        return self


class EndBody(_Section):
    equipment_mass: NonNegative = 0.0
    payload_mass: NonNegative = 0.0
    radius: NonNegative = 0.5


class Ends(_Section):
    end1: EndBody
    end2: EndBody


class Outrigger(_Section):
    counter_mass: Positive
    half_length: Positive
    line_density: NonNegative = 0.0


MotorReaction = Literal["inertial", "lvlh", "outrigger"]


class Actuators(_Section):
    motor_reaction: MotorReaction = "inertial"
    tau_max: Limit = math.inf
    power_max: Positive | None = None
    force_max: Limit = math.inf
    z_max: Positive | None = None

    @field_validator("tau_max", "force_max")
    @classmethod
    def _positive_or_unlimited(cls, value: float) -> float:
        if not value > 0.0:
            raise ValueError(f"must be a positive number or .inf, not {value}")
        return value


class Coordinates(_Section):
    """The papers' form: the facility's polar state and the tether's angle, with z along the tether."""

    r: Positive
    theta: Finite = 0.0
    r_dot: Finite = 0.0
    theta_dot: Finite
    psi: Finite = 0.0
    psi_dot: Finite = 0.0
    z: Finite = 0.0
    z_dot: Finite = 0.0
    beta: Finite = 0.0
    beta_dot: Finite = 0.0


class ComOrbit(_Section):
    """The centre of mass's osculating orbit, with the tether's spin state."""

    perigee_radius: Positive
    apogee_radius: Positive | None = None
    eccentricity: Annotated[float, Field(ge=0.0, lt=1.0)] | None = None
    argument_of_perigee: Finite = 0.0
    true_anomaly: Finite = 0.0
    psi: Finite = 0.0
    spin_rate: Finite | None = None
    psi_dot: Finite | None = None

    @model_validator(mode="after")
    def _consistent(self) -> ComOrbit:
        if (self.apogee_radius is None) == (self.eccentricity is None):
            raise ValueError("give exactly one of apogee_radius and eccentricity")
        if self.apogee_radius is not None and self.apogee_radius < self.perigee_radius:
            raise ValueError("apogee_radius must not be below perigee_radius")
        if self.spin_rate is not None and self.psi_dot is not None:
            raise ValueError("give at most one of spin_rate (inertial) and psi_dot")
        return self


class InitialState(_Section):
    coordinates: Coordinates | None = None
    com_orbit: ComOrbit | None = None

    @model_validator(mode="after")
    def _one_form(self) -> InitialState:
        if (self.coordinates is None) == (self.com_orbit is None):
            raise ValueError("give exactly one of coordinates and com_orbit")
        return self


ControllerMode = Literal["constant", "spin_rate", "axial_reset"]


class SpinRateGains(_Section):
    target_spin_rate: Finite | None = None
    target_tip_speed: Positive | None = None
    bandwidth: Positive = 0.01
    """Closed-loop bandwidth of the spin loop, rad/s."""

    @model_validator(mode="after")
    def _one_target(self) -> SpinRateGains:
        if (self.target_spin_rate is None) == (self.target_tip_speed is None):
            raise ValueError("give exactly one of target_spin_rate and target_tip_speed")
        return self


class AxialResetGains(_Section):
    natural_frequency: Positive = 0.05
    """Closed-loop natural frequency of the facility's position about the centre of mass, rad/s."""
    damping_ratio: Positive = 1.0
    tolerance: Positive = 1.0
    """COM offset, m, below which the facility counts as reset (for the reset time)."""


class Controller(_Section):
    modes: list[ControllerMode] = Field(default_factory=lambda: list[ControllerMode](["constant"]))
    motor_torque: Finite = 0.0
    axial_force: Finite = 0.0
    spin_rate: SpinRateGains | None = None
    axial_reset: AxialResetGains = AxialResetGains()
    on_event: dict[Literal["capture", "loss", "release"], list[ControllerMode]] = Field(default_factory=dict)

    @model_validator(mode="after")
    def _gains_present(self) -> Controller:
        wanted = set(self.modes).union(*self.on_event.values())
        if "spin_rate" in wanted and self.spin_rate is None:
            raise _KeyedError("spin_rate", "mode spin_rate needs a spin_rate section")
        if len(set(self.modes)) != len(self.modes):
            raise _KeyedError("modes", "must not repeat a mode")
        return self


class Velocity(_Section):
    mode: Literal["inertial", "relative", "ideal", "arrival_orbit"]
    vector: Vector2 | None = None
    dv: Finite = 0.0
    alpha: Finite = 0.0
    apogee: Positive | None = None

    @model_validator(mode="after")
    def _fields_for_mode(self) -> Velocity:
        if self.mode in ("inertial", "relative") and self.vector is None:
            raise ValueError(f"mode {self.mode} needs vector")
        if self.mode == "arrival_orbit" and self.apogee is None:
            raise ValueError("mode arrival_orbit needs apogee")
        return self


class Event(_Section):
    id: Annotated[str, Field(min_length=1, pattern=r"^[A-Za-z0-9_.-]+$")]
    kind: Literal["capture", "loss", "release"]
    end: Literal[1, 2]
    trigger: Literal["time", "perigee", "end1_up", "end1_down"] = "time"
    time: NonNegative = 0.0
    group: str = ""
    mass: Positive | None = None
    fraction: Annotated[float, Field(gt=0.0, le=1.0)] | None = None
    add_mass: bool = False
    velocity: Velocity | None = None
    separation_velocity: Vector2 = Field(default_factory=lambda: [0.0, 0.0])

    @model_validator(mode="after")
    def _fields_for_kind(self) -> Event:
        if self.kind == "capture":
            if self.mass is None or self.velocity is None:
                raise ValueError("a capture needs mass and velocity")
            if self.fraction is not None:
                raise ValueError("a capture takes mass, not fraction")
        elif (self.mass is None) == (self.fraction is None):
            raise ValueError(f"a {self.kind} needs exactly one of mass and fraction")
        return self


class Integrator(_Section):
    method: Literal["DOP853", "RK45", "Radau", "LSODA"] = "DOP853"
    rtol: Annotated[float, Field(gt=0.0, lt=1.0)] = 1e-10
    atol: Annotated[float, Field(gt=0.0)] = 1e-12


class Time(_Section):
    mode: Literal["lockstep", "paced"] = "lockstep"
    rate: Positive = 1.0
    """Paced mode: simulated seconds per wall second."""


class Record(_Section):
    topics: list[str] | Literal["all"] = "all"
    compression: Literal["none", "zstd"] = "none"
    split_size: Positive | None = None
    split_duration: Positive | None = None


class Publish(_Section):
    orbit_every: Annotated[int, Field(ge=1)] = 10
    """Publish the osculating elements of the centre of mass and the facility every this many control steps."""
    markers_every: Annotated[int, Field(ge=1)] = 10
    """Publish the MarkerArray every this many control steps."""
    released_every: Annotated[int, Field(ge=1)] = 10


class Scenario(_Section):
    name: Annotated[str, Field(min_length=1, pattern=r"^[A-Za-z0-9_.-]+$")]
    description: str = ""
    duration: Positive
    control_step: Positive
    earth: Earth = Earth()
    facility: Facility
    tether: Tether
    ends: Ends
    outrigger: Outrigger | None = None
    gravity_elements: Annotated[int, Field(ge=1, le=1000)] = 3
    axial_drive: bool = False
    actuators: Actuators = Actuators()
    initial_state: InitialState
    controller: Controller = Controller()
    events: list[Event] = Field(default_factory=list)
    integrator: Integrator = Integrator()
    time: Time = Time()
    record: Record = Record()
    publish: Publish = Publish()

    @model_validator(mode="after")
    def _cross_checks(self) -> Scenario:
        if self.control_step > self.duration:
            raise _KeyedError("control_step", f"must not exceed duration ({self.duration} s)")
        z_max = self.actuators.z_max
        if z_max is not None and z_max >= self.tether.half_length:
            raise _KeyedError(
                "actuators.z_max", f"{z_max} m must be below tether.half_length ({self.tether.half_length} m)"
            )
        reaction = self.actuators.motor_reaction
        if (self.outrigger is not None) != (reaction == "outrigger"):
            raise _KeyedError(
                "actuators.motor_reaction", "must be 'outrigger' exactly when an outrigger section is given"
            )
        wanted_modes = set(self.controller.modes).union(*self.controller.on_event.values())
        if "axial_reset" in wanted_modes and not self.axial_drive:
            raise _KeyedError("axial_drive", "controller mode axial_reset needs axial_drive: true")
        seen: set[str] = set()
        first_of_group: dict[str, Event] = {}
        for index, event in enumerate(self.events):
            if event.id in seen:
                raise _KeyedError(f"events.{index}.id", f"duplicate id {event.id!r}")
            seen.add(event.id)
            if not event.group:
                continue
            first = first_of_group.setdefault(event.group, event)
            for key in ("kind", "trigger", "time"):
                if getattr(event, key) != getattr(first, key):
                    raise _KeyedError(
                        f"events.{index}.{key}", f"differs from {first.id!r} in the same group {event.group!r}"
                    )
        return self


class _SafeLoaderWithFloats(yaml.SafeLoader):
    """PyYAML follows YAML 1.1, which reads ``1e-10`` as a string; scenario authors mean a number."""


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


def _describe(error: ValidationError, source: str) -> str:
    lines = []
    for problem in error.errors():
        parts = [str(part) for part in problem["loc"]]
        cause = problem.get("ctx", {}).get("error")
        if isinstance(cause, _KeyedError):
            parts.append(cause.key)
        location = ".".join(parts) or "(top level)"
        message = problem["msg"].removeprefix("Value error, ")
        if problem["type"] == "extra_forbidden":
            message = "unknown key"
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
        raise ScenarioError(_describe(error, source)) from None


def read_yaml(text: str, source: str = "<scenario>") -> Any:
    """Parse YAML safely, reading ``1e-10`` as a number (as YAML 1.2 does)."""
    try:
        return yaml.load(text, Loader=_SafeLoaderWithFloats)
    except yaml.YAMLError as error:
        raise ScenarioError(f"{source}: not valid YAML: {error}") from None


def load_scenario_text(text: str, source: str = "<scenario>") -> Scenario:
    return parse_scenario(read_yaml(text, source), source)


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as error:
        raise ScenarioError(f"{path}: cannot read scenario: {error.strerror}") from None
    return load_scenario_text(text, str(path))


def scenario_to_yaml(scenario: Scenario) -> str:
    """The scenario as canonical YAML (stored in a bag's metadata so a run can be traced to its input)."""
    text: str = yaml.safe_dump(scenario.model_dump(mode="json"), sort_keys=False)
    return text
