"""The sections of a scenario file (``facility``, ``tether``, ``events``, ...), each a strict pydantic model.

Each section checks what a file may say of it: types, the enumerations' names, which keys go together, and
the bounds of :mod:`tether_ros.core.scenario.bounds`; a section that is one core object (:class:`CoreSection`)
builds it, so that the core's own rules are checked once, in the core, and reported under the scenario key.
The whole file, its cross-section checks and its loading are :mod:`tether_ros.core.scenario.schema`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Annotated, Any, ClassVar, Literal, Self, TypeVar

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    model_validator,
)

from tether_ros.core.constants import MU_EARTH_PAPERS_M3PS2
from tether_ros.core.enumerations import (
    VELOCITY_MODES_WITH_VECTOR,
    CompressionName,
    EventKindName,
    IntegratorMethod,
    LinearSolverName,
    MotorReactionName,
    TimeMode,
    TriggerName,
    VelocityMode,
)
from tether_ros.core.errors import CoreError, EventRefusedError, ParameterError
from tether_ros.core.physics import model as core_model
from tether_ros.core.physics.event_specs import PayloadEvent, check_event_keys, event_from_keys
from tether_ros.core.physics.tether import TaperedTether, UniformTether, tapered_subspan_mass
from tether_ros.core.physics.tether import Tether as CoreTether
from tether_ros.core.physics.velocities import (
    ArrivalOrbit,
    IdealCapture,
    InertialVelocity,
    PayloadVelocity,
    RelativeVelocity,
)
from tether_ros.core.run import control as core_control
from tether_ros.core.run import feedback as core_feedback
from tether_ros.core.run.control import ControllerMode
from tether_ros.core.run.settings import IntegratorSettings, RunSettings
from tether_ros.core.scenario.bounds import (
    MAX_AREA_M2,
    MAX_ATOL,
    MAX_DAMPING_RATIO,
    MAX_DENSITY_KGPM3,
    MAX_EVENT_ID_CHARS,
    MAX_INTEGRATOR_STEPS,
    MAX_LENGTH_M,
    MAX_MASS_KG,
    MAX_ORBIT_RADIUS_M,
    MAX_STRENGTH_PA,
    MAX_TIME_RATE,
    MIN_ATOL,
    MIN_RTOL,
    MIN_SPLIT_DURATION_S,
    MIN_SPLIT_SIZE_BYTES,
    MIN_TIME_RATE,
    MU_RANGE_FACTOR,
    STAMP_MAX_S,
    Angle,
    Finite,
    Gain,
    Instant,
    Length,
    Limit,
    Mass,
    MassOrNone,
    Offset,
    OrbitRadius,
    PositiveSpeed,
    Radius,
    Rate,
    Speed,
    Vector2,
)


class KeyedValueError(CoreError, ValueError):
    """Raised by a cross-section check, naming the key (relative to the section) that is wrong."""

    def __init__(self, key: str, message: str) -> None:
        super().__init__(message)
        self.key = key


# Each rule is checked in one layer. The schema checks what a file may say: types, the names of the
# enumerations' tables, which keys go together, and the bounds below. The physics' own rules of a core
# object (a mass >= 0, a tether's positive density, actuator limits > 0, z_max inside the tether, the
# lumped model's refusals, an event's end, masses, fraction and alpha) are the core's: a section that is one
# core object builds it and reports the core's refusal under the scenario key (Facility, EndBody, Tether,
# Actuators, Outrigger, Velocity, Event); what needs the whole model is reported by
# tether_ros.core.run.build.build_run, under the key too.

CORE_KEYS: tuple[tuple[str, str], ...] = (
    ("limits.", "actuators."),
    ("motor_reaction", "actuators.motor_reaction"),
    ("tether.strength", "tether.taper.strength"),
    ("tether.design_tip_speed", "tether.taper.design_tip_speed"),
    ("tether.design_tip_mass", "tether.taper.design_tip_mass"),
    ("initial_state.", "initial_state.{form}."),
    ("state.", "initial_state.{form}."),
)
"""The core's parameter names that differ from the scenario's keys, and the keys (a name ending in a dot
maps every name below it): the one table from the names in a core refusal to what a scenario author edits.
The core names a state's coordinate (``state.z_dot``, the lumped model's ``initial_state.z``), which a
scenario gives under the form of ``initial_state`` it uses (``{form}``: ``coordinates`` or ``com_orbit``); an
end body's names (``end_body.radius``) are within ``ends.end1`` or ``ends.end2``, whose section reports them."""


def scenario_key(parameter: str, state_form: str = "coordinates") -> str:
    """The scenario key of a core parameter name (:data:`CORE_KEYS`; any other name is the key itself), a
    state's coordinate under ``initial_state.<state_form>``."""
    for name, key in CORE_KEYS:
        if name.endswith(".") and parameter.startswith(name):
            return key.format(form=state_form) + parameter.removeprefix(name)
        if parameter == name:
            return key.format(form=state_form)
    return parameter


_Core = TypeVar("_Core")


def core_checked(section: str, build: Callable[[], _Core]) -> _Core:
    """``build()``, the core object a section describes; what the core refuses is the schema's error.

    The refusal names the key within ``section``, the scenario key of the object (``tether``; ``end_body``
    for an end, whose place in the scenario the validation error's location gives).
    """
    try:
        return build()
    except ParameterError as error:
        raise KeyedValueError(scenario_key(error.parameter).removeprefix(f"{section}."), str(error)) from None
    except EventRefusedError as error:  # a payload event's rules (tether_ros.core.physics.event_specs)
        raise KeyedValueError(scenario_key(error.parameter).removeprefix(f"{section}."), error.reason) from None


class Section(BaseModel):
    """A section of a scenario file: strict types, unknown keys refused, frozen."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)


class CoreSection(Section):
    """A section that is one core object (:meth:`core`): the core's rules of it are checked by building it."""

    core_key: ClassVar[str]
    """The object's scenario key in the core's parameter names (``facility``; ``end_body`` for an end)."""

    @model_validator(mode="after")
    def _core_rules(self) -> Self:
        core_checked(self.core_key, self.core)
        return self

    def core(self) -> object:
        """The core object the section describes."""
        raise NotImplementedError


class Earth(Section):
    mu: Annotated[
        float,
        Field(
            ge=MU_EARTH_PAPERS_M3PS2 / MU_RANGE_FACTOR, le=MU_EARTH_PAPERS_M3PS2 * MU_RANGE_FACTOR, allow_inf_nan=False
        ),
    ] = MU_EARTH_PAPERS_M3PS2


class Facility(CoreSection):
    core_key: ClassVar[str] = "facility"

    mass: Mass
    radius: Radius = 0.5

    def core(self) -> core_model.Facility:
        return core_model.Facility(self.mass, self.radius)


class Taper(Section):
    """Constant-stress taper of Sun et al.: each sub-span sized for its end body at a design tip speed."""

    strength: Annotated[float, Field(le=MAX_STRENGTH_PA, allow_inf_nan=False)]
    design_tip_speed: Speed
    """m/s; Sun et al. take 1.08 times the capture speed of the tip relative to the facility."""
    design_tip_mass: Mass
    """kg, the end body (payload plus capture equipment) each sub-span is sized to carry."""


class Tether(Section):
    """The keys every tether model shares: the mass law of the line (uniform or tapered)."""

    half_length: Length
    material_density: Annotated[float, Field(le=MAX_DENSITY_KGPM3, allow_inf_nan=False)]
    cross_section_area: Annotated[float, Field(le=MAX_AREA_M2, allow_inf_nan=False)] | None = None
    taper: Taper | None = None
    model: str
    """The tether model (``tether.model``): each model's section, a subclass with its own keys, narrows it to
    its name (:mod:`tether_ros.core.registry`)."""

    @model_validator(mode="after")
    def _one_mass_law(self) -> Tether:
        if (self.cross_section_area is None) == (self.taper is None):
            raise ValueError("give exactly one of cross_section_area (uniform) and taper")
        tether = core_checked("tether", self.core)
        if isinstance(tether, UniformTether):
            key, mass = (
                "cross_section_area",
                2.0 * tether.half_length * tether.material_density * tether.cross_section_area,
            )
        else:
            key, mass = "taper", 2.0 * tapered_subspan_mass(tether)
        if not mass <= MAX_MASS_KG:
            raise KeyedValueError(key, f"makes a tether of {mass:.4g} kg, more than {MAX_MASS_KG:g} kg")
        return self

    def core(self) -> CoreTether:
        """The core's tether: tapered when a taper is given, else uniform."""
        taper = self.taper
        if taper is not None:
            return TaperedTether(
                half_length=self.half_length,
                material_density=self.material_density,
                strength=taper.strength,
                design_tip_speed=taper.design_tip_speed,
                design_tip_mass=taper.design_tip_mass,
            )
        assert self.cross_section_area is not None  # exactly one of the two (_one_mass_law)
        return UniformTether(self.half_length, self.material_density, self.cross_section_area)


def shared_tether_keys(tether: Mapping[str, Any]) -> dict[str, Any]:
    """The keys of a ``tether`` mapping that every model shares (the mass law), without ``model`` and the keys
    of one model's own: the same tether on another model."""
    return {key: value for key, value in tether.items() if key in Tether.model_fields and key != "model"}


class EndBody(CoreSection):
    core_key: ClassVar[str] = "end_body"

    equipment_mass: MassOrNone = 0.0
    payload_mass: MassOrNone = 0.0
    radius: Radius = 0.5

    def core(self) -> core_model.EndBody:
        return core_model.EndBody(self.equipment_mass, self.payload_mass, self.radius)


class Ends(Section):
    end1: EndBody
    end2: EndBody


class Outrigger(CoreSection):
    core_key: ClassVar[str] = "outrigger"

    counter_mass: Mass
    half_length: Length
    line_density: Annotated[float, Field(le=MAX_DENSITY_KGPM3 * MAX_AREA_M2, allow_inf_nan=False)] = 0.0
    """kg/m, bounded as a tether's (density times cross-section)."""

    def core(self) -> core_model.Outrigger:
        return core_model.Outrigger(self.counter_mass, self.half_length, self.line_density)


MotorReaction = MotorReactionName


class Actuators(CoreSection):
    core_key: ClassVar[str] = "actuators"

    motor_reaction: MotorReaction = core_model.SystemParameters.motor_reaction.value
    tau_max: Limit = core_model.ActuatorLimits.tau_max
    power_max: Limit | None = core_model.ActuatorLimits.power_max
    force_max: Limit = core_model.ActuatorLimits.force_max
    z_max: Length | None = core_model.ActuatorLimits.z_max
    """m; below tether.half_length: the core's rule (:class:`~tether_ros.core.physics.model.SystemParameters`)."""

    def core(self) -> core_model.ActuatorLimits:
        return core_model.ActuatorLimits(
            tau_max=self.tau_max, power_max=self.power_max, force_max=self.force_max, z_max=self.z_max
        )


class Coordinates(Section):
    """The papers' form: the facility's polar state and the tether's angle, with z along the tether."""

    r: OrbitRadius
    theta: Angle = 0.0
    r_dot: Speed = 0.0
    theta_dot: Rate
    psi: Angle = 0.0
    psi_dot: Rate = 0.0
    z: Offset = 0.0
    """m; within the tether (and its end stops): checked by Scenario._cross_checks."""
    z_dot: Speed = 0.0
    beta: Angle = 0.0
    beta_dot: Rate = 0.0


class ComOrbit(Section):
    """The centre of mass's osculating orbit, with the tether's spin state."""

    perigee_radius: OrbitRadius
    apogee_radius: OrbitRadius | None = None
    eccentricity: Annotated[float, Field(ge=0.0, lt=1.0)] | None = None
    argument_of_perigee: Angle = 0.0
    true_anomaly: Angle = 0.0
    psi: Angle = 0.0
    spin_rate: Rate | None = None
    psi_dot: Rate | None = None
    z: Offset = 0.0
    """m; the facility's place along the tether, as in :class:`Coordinates` (the centre of mass stays on the conic)."""
    z_dot: Speed = 0.0

    @model_validator(mode="after")
    def _consistent(self) -> ComOrbit:
        if (self.apogee_radius is None) == (self.eccentricity is None):
            raise ValueError("give exactly one of apogee_radius and eccentricity")
        if self.apogee_radius is not None and self.apogee_radius < self.perigee_radius:
            raise ValueError("apogee_radius must not be below perigee_radius")
        if self.eccentricity is not None:
            apogee = self.perigee_radius * (1.0 + self.eccentricity) / (1.0 - self.eccentricity)
            if not apogee <= MAX_ORBIT_RADIUS_M:
                raise KeyedValueError(
                    "eccentricity",
                    f"puts the apogee at {apogee:.4g} m, beyond {MAX_ORBIT_RADIUS_M:g} m "
                    "(the Earth's sphere of influence)",
                )
        if self.spin_rate is not None and self.psi_dot is not None:
            raise ValueError("give at most one of spin_rate (inertial) and psi_dot")
        return self


class InitialState(Section):
    coordinates: Coordinates | None = None
    com_orbit: ComOrbit | None = None

    @model_validator(mode="after")
    def _one_form(self) -> InitialState:
        if (self.coordinates is None) == (self.com_orbit is None):
            raise ValueError("give exactly one of coordinates and com_orbit")
        return self

    @property
    def form(self) -> str:
        """The form given, ``coordinates`` or ``com_orbit``: the key a core refusal of a coordinate is under."""
        return "coordinates" if self.coordinates is not None else "com_orbit"

    @property
    def start_z(self) -> float:
        """m, the facility's place along the tether at the start, in either form."""
        form = self.coordinates if self.coordinates is not None else self.com_orbit
        assert form is not None  # _one_form
        return form.z


class SpinRateGains(Section):
    target_spin_rate: Rate | None = core_feedback.SpinRateGains.target_spin_rate
    target_tip_speed: PositiveSpeed | None = core_feedback.SpinRateGains.target_tip_speed
    bandwidth: Gain = core_feedback.SpinRateGains.bandwidth
    """Closed-loop bandwidth of the spin loop, rad/s."""

    @model_validator(mode="after")
    def _one_target(self) -> SpinRateGains:
        if (self.target_spin_rate is None) == (self.target_tip_speed is None):
            raise ValueError("give exactly one of target_spin_rate and target_tip_speed")
        return self


class AxialResetGains(Section):
    natural_frequency: Gain = core_feedback.AxialResetGains.natural_frequency
    """Closed-loop natural frequency of the facility's position about the centre of mass, rad/s."""
    damping_ratio: Annotated[float, Field(gt=0.0, le=MAX_DAMPING_RATIO, allow_inf_nan=False)] = (
        core_feedback.AxialResetGains.damping_ratio
    )
    tolerance: Annotated[float, Field(gt=0.0, le=MAX_LENGTH_M, allow_inf_nan=False)] = 1.0
    """COM offset, m, below which the facility counts as reset (for the reset time)."""


class Controller(Section):
    modes: list[ControllerMode] = Field(default_factory=lambda: list(core_control.ControllerConfig.modes))
    motor_torque: Finite = core_control.ControllerConfig.motor_torque
    axial_force: Finite = core_control.ControllerConfig.axial_force
    spin_rate: SpinRateGains | None = None
    axial_reset: AxialResetGains = AxialResetGains()
    on_event: dict[EventKindName, list[ControllerMode]] = Field(default_factory=dict)

    @model_validator(mode="after")
    def _modes_distinct(self) -> Controller:
        if len(set(self.modes)) != len(self.modes):
            raise KeyedValueError("modes", "must not repeat a mode")
        return self


class Velocity(Section):
    mode: VelocityMode
    vector: Vector2 | None = None
    dv: Speed = 0.0
    alpha: float = 0.0
    """rad, Sun et al.'s direction error: within a quarter turn of the ideal direction (the core's rule,
    :class:`~tether_ros.core.physics.velocities.IdealCapture`, checked in every mode though only ``ideal`` reads it)."""
    apogee: OrbitRadius | None = None

    @model_validator(mode="after")
    def _fields_for_mode(self) -> Velocity:
        if self.mode in VELOCITY_MODES_WITH_VECTOR and self.vector is None:
            raise ValueError(f"mode {self.mode} needs vector")
        if self.mode == "arrival_orbit" and self.apogee is None:
            raise ValueError("mode arrival_orbit needs apogee")
        if self.mode != "ideal":  # dv and alpha, which only "ideal" reads, obey its rule whatever the mode
            core_checked("velocity", lambda: IdealCapture(dv=self.dv, alpha=self.alpha))
        core_checked("velocity", self.core)
        return self

    def core(self) -> PayloadVelocity:
        """The core's payload velocity (the keys its mode needs are given: :meth:`_fields_for_mode`)."""
        if self.mode == "ideal":
            return IdealCapture(dv=self.dv, alpha=self.alpha)
        if self.mode == "arrival_orbit":
            assert self.apogee is not None
            return ArrivalOrbit(self.apogee)
        assert self.vector is not None
        vector = (self.vector[0], self.vector[1])
        return InertialVelocity(vector) if self.mode == "inertial" else RelativeVelocity(vector)


class Event(Section):
    id: Annotated[str, Field(min_length=1, max_length=MAX_EVENT_ID_CHARS, pattern=r"^[A-Za-z0-9_.-]+$")]
    kind: EventKindName
    end: int
    """1 or 2 (the core's rule, :class:`~tether_ros.core.physics.event_specs.Capture`); a boolean is refused as a type
    (YAML's true is Python's True, which equals 1)."""
    trigger: TriggerName = "time"
    time: Instant = 0.0
    group: Annotated[str, Field(max_length=MAX_EVENT_ID_CHARS)] = ""
    mass: Mass | None = None
    fraction: float | None = None
    """Of the payload, in (0, 1] (the core's rule, :class:`~tether_ros.core.physics.event_specs.Release`)."""
    add_mass: bool = False
    velocity: Velocity | None = None
    separation_velocity: Vector2 = Field(default_factory=lambda: [0.0, 0.0])
    at: float | None = None
    """A sever's cut along its end's sub-span, in [0, 1): 0 at the root, 1 at the tip (the core's rule,
    :class:`~tether_ros.core.physics.event_specs.Sever`)."""

    @model_validator(mode="after")
    def _fields_for_kind(self) -> Event:
        check_event_keys(self.kind, self)  # the keys its kind needs and refuses (EVENT_KIND_TABLE)
        core_checked("event", self.core)
        return self

    def core(self) -> PayloadEvent:
        """The core's typed event of its kind (``EVENT_KIND_TABLE``; the keys are checked: :meth:`_fields_for_kind`)."""
        return event_from_keys(self.kind, self)


class Integrator(Section):
    method: IntegratorMethod = IntegratorSettings.method
    rtol: Annotated[float, Field(ge=MIN_RTOL, allow_inf_nan=False)] = IntegratorSettings.rtol
    """Below 1: the core's rule (:class:`~tether_ros.core.run.settings.IntegratorSettings`)."""
    atol: Annotated[float, Field(ge=MIN_ATOL, le=MAX_ATOL, allow_inf_nan=False)] = IntegratorSettings.atol
    max_steps: Annotated[int, Field(ge=1, le=MAX_INTEGRATOR_STEPS)] = IntegratorSettings.max_steps
    """Solver steps one control step may take; past them the run ends early, saying so (too stiff)."""
    linear_solver: LinearSolverName = "dense"
    """CVODE's (``band`` on a tether model that declares its Jacobian's bandwidths); the core's rule."""


class Time(Section):
    mode: TimeMode = "lockstep"
    rate: Annotated[float, Field(ge=MIN_TIME_RATE, le=MAX_TIME_RATE, allow_inf_nan=False)] = 1.0
    """Paced mode: simulated seconds per wall second."""


class Record(Section):
    topics: list[str] | Literal["all"] = "all"
    compression: CompressionName = "none"
    split_size: Annotated[int, Field(ge=MIN_SPLIT_SIZE_BYTES)] | None = None
    """Bytes, a whole number."""
    split_duration: Annotated[float, Field(ge=MIN_SPLIT_DURATION_S, le=STAMP_MAX_S, allow_inf_nan=False)] | None = None


class Publish(Section):
    orbit_every: Annotated[int, Field(ge=1)] = RunSettings.orbit_every
    """Publish the osculating elements of the centre of mass and the facility every this many control steps."""
    markers_every: Annotated[int, Field(ge=1)] = RunSettings.markers_every
    """Publish the MarkerArray every this many control steps."""
    released_every: Annotated[int, Field(ge=1)] = RunSettings.released_every
    clock_every: Annotated[int, Field(ge=1)] = RunSettings.clock_every
    """Publish /clock every this many control steps (gazebo_ros's clock publish_rate): every step by default."""
    shape_every: Annotated[int, Field(ge=1)] = RunSettings.shape_every
    """Publish /tether/shape every this many control steps (a lumped tether's; a rigid one has none)."""
