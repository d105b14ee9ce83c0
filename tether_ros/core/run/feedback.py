"""The control laws' arithmetic as pure functions of what the controller measures (:class:`ControlInputs`);
the controller that combines them, its configuration and the table of laws are in ``control.py``.

- ``spin_rate``: a PI loop on the inertial spin rate (or a tip speed turned into one), within ``tau_max``
  and ``P_max``; the integrator is clamped while the output saturates, so it does not wind up.
- ``axial_reset``: brings the facility to the centre of mass and holds it there. The facility and the rest
  of the body form a two-body pair along the tether; in the frame spinning with it the separation ``x``
  obeys ``mu_r (x'' - phidot^2 x) = F_z`` (a bead on a spinning rod). The law cancels the centrifugal term and
  places the poles at a chosen natural frequency and damping, saturated at ``F_max``. With saturation it
  slides towards the target without overshoot, so it never reaches an end stop beyond the target. No law can
recover an offset whose centrifugal pull exceeds the drive, ``mu_r phidot^2 |x| > F_max``: reset before
spinning up (the S6 cases lose their payload at t = 0, at orbital spin rate).
- the actuators' limits (:func:`limit_torque`, :func:`limit_force`), which every command passes last.

Both loops are sampled once a control step ``h`` (the command is held over the step), which bounds their gains
well below the Nyquist rate ``pi / h`` (:func:`unstable_gains`, the one place of the rule, for the scenario
schema and the runtime parameters alike).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from tether_ros.core.errors import ParameterError
from tether_ros.core.physics.model import ActuatorLimits

END_STOP_MARGIN = 0.95
"""The axial target is kept within this fraction of ``z_max``, so the hold point is never at a stop."""
SPIN_LOOP_GAIN_LIMIT = 2.0 * (math.sqrt(2.0) - 1.0)
"""The spin loop is stable while ``bandwidth * h`` is below this (0.828, a quarter of the Nyquist rate's pi).
With ``a = bandwidth h`` and the integral updated before the torque, the sampled error obeys
``z^2 - (2 - 2a - a^2) z + (1 - 2a) = 0`` on a pure inertia, whose root leaves the unit circle at z = -1
when ``a^2 + 4a = 4``; above it the torque alternates in sign and grows until it rides the limits."""


class ControlError(ParameterError):
    """A controller configured with values it cannot use; ``parameter`` is its scenario key."""


@dataclass(frozen=True)
class ControlInputs:
    """What the controller measures at the start of a step (a subset of the state message)."""

    spin_rate: float
    """rad/s, inertial spin rate of the tether."""
    motor_rate: float
    """rad/s, rotor rate relative to the stator: the rate whose product with the torque is motor power."""
    spin_inertia: float
    """kg m^2, moment of inertia of the spinning body about the facility."""
    z: float
    """m, facility position along the tether."""
    z_dot: float
    """m/s."""
    facility_mass: float
    """kg, mass riding the axial drive (facility, and outrigger if any)."""
    carried_mass: float
    """kg, mass carried by the tether: the tether itself and both end bodies."""
    carried_first_moment: float
    """kg m, first mass moment of the carried mass about the tether midpoint (``sum m_k u_k``)."""
    tip_radius: float
    """m, distance from the facility to the end whose speed the tip-speed target refers to."""


@dataclass(frozen=True)
class SpinRateGains:
    target_spin_rate: float | None = None
    target_tip_speed: float | None = None
    bandwidth: float = 0.01

    def target(self, inputs: ControlInputs) -> float:
        if self.target_spin_rate is not None:
            return self.target_spin_rate
        if self.target_tip_speed is None:
            raise ControlError("controller.spin_rate", self, "needs target_spin_rate or target_tip_speed")
        return self.target_tip_speed / inputs.tip_radius


@dataclass(frozen=True)
class AxialResetGains:
    natural_frequency: float = 0.05
    damping_ratio: float = 1.0


def unstable_gains(
    bandwidth: float | None, natural_frequency: float | None, damping_ratio: float, control_step: float
) -> list[tuple[str, str]]:
    """The scenario keys of the gains that make a loop unstable when sampled once a control step, and why.

    ``bandwidth``: the spin loop's, None if it cannot run; ``natural_frequency``: the axial reset's, None if it
    cannot run. The spin loop needs ``bandwidth h < SPIN_LOOP_GAIN_LIMIT``; the axial reset, a double
    integrator held over the step with ``a = natural_frequency h`` and ``zeta = damping_ratio``, has the
    characteristic ``z^2 - (2 - a^2/2 - 2 zeta a) z + (1 - 2 zeta a + a^2/2)``, inside the unit circle exactly
    while ``a < 4 zeta`` (its poles' modulus) and ``zeta a < 1`` (its damping, at z = -1).
    """
    h = control_step
    found = []
    if bandwidth is not None and not bandwidth * h < SPIN_LOOP_GAIN_LIMIT:
        found.append(
            (
                "controller.spin_rate.bandwidth",
                f"{bandwidth:.4g} rad/s times the control step {h:g} s is {bandwidth * h:.4g}, not below "
                f"{SPIN_LOOP_GAIN_LIMIT:.4f}: the spin loop, sampled once a step, would be unstable "
                f"(at most {SPIN_LOOP_GAIN_LIMIT / h:.4g} rad/s)",
            )
        )
    if natural_frequency is not None:
        a, zeta = natural_frequency * h, damping_ratio
        if not a < 4.0 * zeta:
            found.append(
                (
                    "controller.axial_reset.natural_frequency",
                    f"{natural_frequency:.4g} rad/s times the control step {h:g} s is {a:.4g}, not below 4 times "
                    f"damping_ratio {zeta:.4g}: the axial reset, sampled once a step, would be unstable",
                )
            )
        if not zeta * a < 1.0:
            found.append(
                (
                    "controller.axial_reset.damping_ratio",
                    f"{zeta:.4g} times natural_frequency {natural_frequency:.4g} rad/s times the control step {h:g} s "
                    f"is {zeta * a:.4g}, not below 1: the axial reset, sampled once a step, would be unstable",
                )
            )
    return found


def limit_torque(torque: float, limits: ActuatorLimits, motor_rate: float) -> float:
    """Clamp a torque to ``tau_max`` and to the power limit at the present rotor rate."""
    bound = limits.tau_max
    if limits.power_max is not None and motor_rate != 0.0:
        bound = min(bound, limits.power_max / abs(motor_rate))
    return max(-bound, min(bound, torque))


def limit_force(force: float, limits: ActuatorLimits) -> float:
    return max(-limits.force_max, min(limits.force_max, force))


def spin_rate_torque(
    inputs: ControlInputs, gains: SpinRateGains, integral: float, dt: float, limits: ActuatorLimits
) -> tuple[float, float]:
    """PI torque on the spin-rate error and the updated error integral (rad).

    The plant is ``I phi'' = tau + disturbances``; the gains place a double pole at ``bandwidth``. The
    integral is frozen while the torque saturates in the direction the error pushes (clamping anti-windup).
    """
    error = gains.target(inputs) - inputs.spin_rate
    omega = gains.bandwidth
    proportional = inputs.spin_inertia * 2.0 * omega * error
    candidate_integral = integral + error * dt
    unlimited = proportional + inputs.spin_inertia * omega**2 * candidate_integral
    torque = limit_torque(unlimited, limits, inputs.motor_rate)
    saturated = torque != unlimited
    if saturated and error * unlimited > 0.0:
        candidate_integral = integral
        torque = limit_torque(proportional + inputs.spin_inertia * omega**2 * integral, limits, inputs.motor_rate)
    return torque, candidate_integral


def axial_reset_target_z(inputs: ControlInputs, limits: ActuatorLimits) -> float:
    """m, facility position that puts it on the centre of mass (``S1 = 0``), kept clear of the end stops."""
    target = inputs.carried_first_moment / inputs.carried_mass
    if limits.z_max is not None:
        bound = END_STOP_MARGIN * limits.z_max
        target = max(-bound, min(bound, target))
    return target


def axial_reset_force(inputs: ControlInputs, gains: AxialResetGains, limits: ActuatorLimits) -> float:
    """N, axial drive force that returns the facility to the centre of mass (see the module docstring)."""
    total = inputs.facility_mass + inputs.carried_mass
    reduced_mass = inputs.facility_mass * inputs.carried_mass / total
    separation = inputs.z - axial_reset_target_z(inputs, limits)
    omega = gains.natural_frequency
    acceleration = (
        -(inputs.spin_rate**2) * separation - 2.0 * gains.damping_ratio * omega * inputs.z_dot - omega**2 * separation
    )
    return limit_force(reduced_mass * acceleration, limits)
