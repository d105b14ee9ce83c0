"""How a tether model moves a sub-span's tip at a cut, as the load-time replay of a scenario's events applies it
(:mod:`tether_ros.core.scenario.events`): each model's rule is its :class:`~tether_ros.core.spec.ModelSpec`'s
``cut_rule``, so that the load refuses what that model's run would refuse, and takes what it would take.

The replay knows a sub-span by the material coordinates (m) of the facility, ``z``, and of its tip, ``tip``.
"""

from __future__ import annotations

from typing import Any, Protocol

from tether_ros.core.physics.event_specs import Sever
from tether_ros.core.physics.model import EndBody


class CutRule(Protocol):
    """A model's rule for cuts, on the replay's material coordinates."""

    def check_joined(self, end: int, z: float, tip: float) -> None:
        """Refuse (:class:`~tether_ros.core.errors.EventRefusedError`) any event at end ``end`` whose sub-span,
        from ``z`` to ``tip``, the model no longer holds."""
        ...

    def cut_coordinate(self, sever: Sever, z: float, tip: float, body: EndBody) -> float:
        """m, the sub-span's new tip after ``sever`` (``body`` the end's body before it); refuses a cut the model
        cannot make."""
        ...

    def cuts_root(self, sever: Sever) -> bool:
        """Whether ``sever`` cuts its sub-span at the root whatever cuts came before it."""
        ...


class ContinuousCuts:
    """The rigid model's rule (:meth:`Sever.cut_coordinate`, as :func:`~tether_ros.core.rigid.sever.apply_severs`
    applies it): the cut at ``at`` of the line, anywhere along it; a bare end still takes a capture."""

    def check_joined(self, end: int, z: float, tip: float) -> None:
        return None

    def cut_coordinate(self, sever: Sever, z: float, tip: float, body: EndBody) -> float:
        return sever.cut_coordinate(z, tip, body)

    def cuts_root(self, sever: Sever) -> bool:
        return sever.at == 0.0


CONTINUOUS_CUTS = ContinuousCuts()


def continuous_cuts(section: Any) -> CutRule:
    """The rule of a model whose line is cut where ``at`` says (the rigid model's; a ModelSpec's default)."""
    return CONTINUOUS_CUTS
