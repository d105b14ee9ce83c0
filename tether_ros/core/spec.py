"""What the code outside a tether model knows of it: its :class:`ModelSpec`, an entry of
:data:`tether_ros.core.registry.MODELS`."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from tether_ros.core.physics.cut_rules import continuous_cuts

if TYPE_CHECKING:
    from tether_ros.core.physics.cut_rules import CutRule
    from tether_ros.core.physics.model import Configuration
    from tether_ros.core.records.start import StartingMotion
    from tether_ros.core.run.bursts import ShapeBurst
    from tether_ros.core.run.feedback import ControlInputs
    from tether_ros.core.run.plant import Plant
    from tether_ros.core.scenario.sections import Tether


STEP_WALL_BOUND_S = 2.0
"""s, a control step's wall-time bound of a model that does not give its own (the lumped demo's step takes
about 0.2 s on a loaded machine)."""


def no_shape_burst(section: Any) -> ShapeBurst | None:
    """A model without a burst of shapes."""
    return None


@dataclass(frozen=True)
class ModelSpec:
    """One tether model, as everything outside it knows it.

    The contract (what each field must do, and what the conformance suite checks of it):

    ``name``
        The scenario's ``tether.model`` value, and its key in the registry.
    ``section``
        The model's ``tether`` section: a subclass of :class:`~tether_ros.core.scenario.sections.Tether` (the
        keys every model shares: half-length, density, cross-section or taper) whose ``model`` field is
        ``Literal[name]``, plus the keys of its own, each optional where the model has a default. The schema
        validates a scenario's ``tether`` with the section its ``model`` names (a pydantic discriminated union
        over the table; a tether without ``model`` is the registry's ``DEFAULT_MODEL``). A key of another
        model's section is refused naming that model; given as null it is the same as left out.
    ``build``
        ``build(section, configuration, start) -> (plant, state)``: the model bound to the run's
        :class:`~tether_ros.core.physics.model.Configuration` (a :class:`~tether_ros.core.run.plant.Plant`) and its
        initial state, built on the run's neutral :class:`~tether_ros.core.records.start.StartingMotion`. What the
        model cannot do is refused with a :class:`~tether_ros.core.errors.ParameterError` naming the scenario key
        (or a core name that ``scenario.sections.CORE_KEYS`` maps to one). Import the model's numerics inside it:
        the schema reads this table, and loading a scenario must stay light (no scipy).
    ``measure``
        ``measure(configuration, fields) -> ControlInputs``: what the controller node measures of a
        ``TetherState`` message, by field name (vectors as ``(x, y, z)`` tuples). It must give the same bits as
        ``plant.control_inputs(state)`` in a headless run, so that both runners command the same.
    ``integrator``
        The ``integrator`` section's keys a scenario without one gets (its other keys at the schema's defaults),
        or None for the schema's defaults (DOP853).
    ``topics``
        The keys of the topics only this model publishes (in ``tether_ros.topics.MODEL_TOPICS``: ``"shape"``
        is ``/tether/shape``); a run has every other topic but those of the other models. A model that
        publishes the shape has a ``shape(state)`` on its plant, which the outbox samples.
    ``step_wall_bound_s``
        s of wall time one control step may take at most: tens of times what a step takes on a loaded machine,
        so that only a run that cannot progress reaches it (a sweep's case timeout).
    ``shape_burst``
        ``shape_burst(section)``: the burst of shapes the outbox publishes around events
        (:class:`~tether_ros.core.run.bursts.ShapeBurst`), or None (no shape, or no burst).
    ``cut_rule``
        ``cut_rule(section)``: how the model's ``sever`` moves a sub-span's tip, and which events it then refuses
        at that end (:class:`~tether_ros.core.physics.cut_rules.CutRule`), as the load-time replay of the
        scenario's events applies it; the rigid model's by default (the line cut where ``at`` says).
    """

    name: str
    section: type[Tether]
    build: Callable[[Any, Configuration, StartingMotion], tuple[Plant[Any], Any]]
    measure: Callable[[Configuration, Mapping[str, Any]], ControlInputs]
    integrator: Mapping[str, Any] | None = None
    topics: tuple[str, ...] = ()
    step_wall_bound_s: float = STEP_WALL_BOUND_S
    shape_burst: Callable[[Any], ShapeBurst | None] = field(default=no_shape_burst)
    cut_rule: Callable[[Any], CutRule] = field(default=continuous_cuts)
