"""What a user reads when the rigid model's facility reached an axial end stop: what happened, what to change.

The advice is drawn from the run's last instant, not from a list of every remedy: the controller's modes
(the command's ``mode``: ``axial_reset`` may have been on all along, switched on by ``on_event``), the axial
force held and whether it was at ``actuators.force_max``, and the centrifugal pull on the facility's offset
from the centre of mass of the rest, ``mu_r phidot^2 |x|`` (the bead on a spinning rod of
:mod:`tether_ros.core.run.control`). No axial law recovers an offset whose pull exceeds the drive's ``F_max``;
further out the pull only grows, so a larger ``z_max`` is no remedy then.
"""

from __future__ import annotations

from dataclasses import dataclass

from tether_ros.core.physics.model import Configuration
from tether_ros.core.records.controls import Controls
from tether_ros.core.run.feedback import ControlInputs

MODE_SEPARATOR = "+"
"""Between the modes of a command's ``mode`` (``constant+axial_reset``)."""
SATURATION_FRACTION = 1.0 - 1e-9
"""A force this close to ``F_max`` is at it (the controller clamps it there exactly, less rounding)."""


@dataclass(frozen=True)
class AxialBalance:
    """The axial drive against the centrifugal pull at the stop, from the controller's own model."""

    force_n: float
    """N, the axial force held over the last step (positive towards end 1)."""
    force_max_n: float
    reduced_mass_kg: float
    """kg, ``mu_r`` of the facility against the rest of the body."""
    spin_rate: float
    """rad/s."""
    offset_m: float
    """m, ``x``: the facility's position less the centre of mass of the carried mass's."""
    centre_z_m: float
    """m, where the centre of mass of the carried mass is (the axial reset's target, before its clamp)."""

    @classmethod
    def of(cls, inputs: ControlInputs, force_n: float, force_max_n: float) -> AxialBalance:
        total = inputs.facility_mass + inputs.carried_mass
        centre = inputs.carried_first_moment / inputs.carried_mass
        return cls(
            force_n=force_n,
            force_max_n=force_max_n,
            reduced_mass_kg=inputs.facility_mass * inputs.carried_mass / total,
            spin_rate=inputs.spin_rate,
            offset_m=inputs.z - centre,
            centre_z_m=centre,
        )

    @property
    def pull_n(self) -> float:
        """N, ``mu_r phidot^2 |x|``: what the drive must beat to bring the facility back."""
        return self.reduced_mass_kg * self.spin_rate**2 * abs(self.offset_m)

    @property
    def saturated(self) -> bool:
        return abs(self.force_n) >= SATURATION_FRACTION * self.force_max_n

    def pull_text(self) -> str:
        return (
            f"mu_r phidot^2 |x| = {self.reduced_mass_kg:,.1f} kg x ({self.spin_rate:.7f} rad/s)^2 x "
            f"{abs(self.offset_m):,.1f} m = {self.pull_n:,.1f} N"
        )


def end_stop_advice(
    configuration: Configuration, inputs: ControlInputs, controls: Controls, mode: str, side: int
) -> str:
    """What happened at the stop on ``side`` (+1: z = +z_max) and what to change, in a few sentences.

    ``mode`` is the last command's (``''`` when the controller reported none, as an external one may not).
    """
    limits = configuration.model.limits
    balance = AxialBalance.of(inputs, controls.axial_force, limits.force_max)
    modes = mode.split(MODE_SEPARATOR) if mode else []
    reset_on = "axial_reset" in modes
    ran = f"the controller ran {mode}" if mode else "the controller's mode is not known (its commands named none)"
    direction = "pushing towards this stop" if balance.force_n * side > 0 else "pushing away from it"
    at_limit = "saturated at" if balance.saturated else "within"
    outward = balance.offset_m * side > 0.0
    head = (
        f"What happened: {ran}; the last command held the axial force at F = {balance.force_n:+,.1f} N, "
        f"{at_limit} actuators.force_max = {balance.force_max_n:,.1f} N, {direction}. The facility is "
        f"{abs(balance.offset_m):,.1f} m from the centre of mass of the rest (z = {balance.centre_z_m:+,.1f} m), "
        f"where the centrifugal pull {balance.pull_text()} acts {'towards' if outward else 'away from'} this stop"
    )
    half_length = f"it must stay below tether.half_length = {configuration.half_length:,.1f} m"
    if outward and balance.pull_n > balance.force_max_n:
        also = "" if reset_on else ", with axial_reset in controller.modes or controller.on_event"
        return (
            f"{head}, beyond the drive's F_max: no axial law can recover an offset whose pull exceeds it, and "
            f"further out the pull only grows. To stay clear of the stop, raise actuators.force_max above the pull "
            f"where the offset began (at most {balance.pull_n:,.1f} N, the pull here), or reset before spinning up "
            f"(the pull grows as phidot^2){also}."
        )
    if not reset_on:
        lower = ", lower controller.axial_force" if balance.force_n * side > 0 else ""
        return (
            f"{head}. To stay clear of the stop, add axial_reset to controller.modes (it holds the facility at the "
            f"centre of mass){lower}, or raise actuators.z_max ({half_length})."
        )
    if not outward:
        return (
            f"{head}: the centre of mass lies at or beyond the stop, where the axial reset cannot take the "
            f"facility. To stay clear of the stop, raise actuators.z_max ({half_length})."
        )
    return (
        f"{head}, within the drive's F_max, yet the facility reached the stop moving outwards at "
        f"{abs(inputs.z_dot):,.3f} m/s: the axial reset could not stop it in time. Raise actuators.force_max, "
        f"lower controller.axial_reset.natural_frequency, or raise actuators.z_max ({half_length})."
    )
