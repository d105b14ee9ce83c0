"""What the dynamics node does with the commands it receives (ROS-free): a bounded window of steps, and limits.

A controller answers the state of step ``k`` with the command for step ``k + 1``, so in lockstep the node
needs at most the next step's command. It holds commands for up to :data:`COMMAND_WINDOW_STEPS` steps ahead
of the run (a controller that runs ahead, or a flood of commands for future steps, cannot grow its memory
beyond that) and drops, saying why, a command for a step the run has passed or one beyond the window.

A command beyond the actuator limits (a torque above ``tau_max`` or the power limit, a force above
``F_max``) is clamped to them, as an actuator saturates, with the same rule as controller_node's commands
(:func:`tether_ros.core.run.feedback.limit_torque`, :func:`~tether_ros.core.run.feedback.limit_force`).
"""

from __future__ import annotations

from tether_ros.core.physics.model import ActuatorLimits
from tether_ros.core.records.controls import Controls
from tether_ros.core.run.feedback import limit_force, limit_torque

COMMAND_WINDOW_STEPS = 100
"""Steps ahead of the run for which commands are held (in lockstep the next step's is the only one needed)."""


def clamped(controls: Controls, limits: ActuatorLimits, motor_rate: float) -> Controls:
    """``controls`` within ``limits`` at the rotor rate ``motor_rate`` (rad/s, relative to the stator)."""
    return Controls(limit_torque(controls.motor_torque, limits, motor_rate), limit_force(controls.axial_force, limits))


class CommandWindow:
    """The commands held for the steps after the run's present one, at most ``steps`` ahead of it."""

    def __init__(self, steps: int = COMMAND_WINDOW_STEPS) -> None:
        self.steps = steps
        self._held: dict[int, Controls] = {}

    def __len__(self) -> int:
        return len(self._held)

    def offer(self, step: int, controls: Controls, run_step: int) -> str:
        """Hold ``controls`` for ``step`` while the run is at ``run_step``; '' or why it is dropped instead."""
        if step <= run_step:
            return f"a command for step {step} came once the run had reached step {run_step}: dropped"
        if step > run_step + self.steps:
            return (
                f"a command for step {step} came at step {run_step}, more than {self.steps} steps ahead "
                f"(the commands held are the next {self.steps} steps'): dropped"
            )
        self._held[step] = controls  # a second command for a step replaces the first
        return ""

    def take(self, step: int) -> Controls | None:
        """The command held for ``step`` (no longer held), or None."""
        return self._held.pop(step, None)
