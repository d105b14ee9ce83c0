"""The subsystem's health on ``/diagnostics`` (``diagnostic_msgs/DiagnosticArray``): checks, levels, thresholds.

Every check is a ratio where more is worse (a limit's use, stress over strength, a relative residual, a
wait in seconds) against two thresholds, WARN and ERROR, declared as parameters ``diagnostics.<check>.warn``
and ``diagnostics.<check>.error``. The dynamics and controller nodes publish an array every
``diagnostics.every`` steps, from values they already hold (the state's outputs, the command and the
limits), so the lockstep loop is not slowed; a stall or an end stop is published when it happens.

The arrays are published as CDR bytes written by :func:`tether_ros.cdr.encode_message`, not as rclpy message
objects: rclpy serialises a ``DiagnosticArray`` with whatever its padding bytes held (the 3 after each
status's level byte, and after odd-length strings), so equal arrays would differ in bytes and two runs'
bags could not be compared byte for byte. The statuses are therefore fields (:data:`Status`), not messages.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node
from rclpy.publisher import Publisher
from rclpy.qos import QoSProfile, ReliabilityPolicy

from tether_ros import cdr, convert
from tether_ros.core.physics.event_specs import EventKind
from tether_ros.core.physics.model import ActuatorLimits
from tether_ros.core.records.reports import EventReport
from tether_ros.core.run.breaking import STRENGTH_BREAK_ID
from tether_ros.nodes.common import NodeConfigurationError, declare

DIAGNOSTICS_TOPIC = "/diagnostics"
DIAGNOSTICS_TYPE = "diagnostic_msgs/msg/DiagnosticArray"
DIAGNOSTICS_QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
"""Reliable and volatile, as diagnostic_updater's publishers; deep enough for a recorder's pauses."""
DEFAULT_EVERY = 10
"""Steps between two arrays: at a few hundred steps per second, a few arrays per second."""
LEVEL_NAMES = ("OK", "WARN", "ERROR")
"""The levels a check reports, by their ``DiagnosticStatus.level`` value (OK = 0, WARN = 1, ERROR = 2)."""
HARDWARE_ID = "tether"

Status = dict[str, Any]
"""The fields of one ``diagnostic_msgs/DiagnosticStatus``, as :func:`tether_ros.cdr.encode_message` takes them."""


@dataclass(frozen=True)
class Threshold:
    warn: float
    error: float
    description: str

    def level(self, value: float) -> int:
        """0, 1 or 2 (OK, WARN, ERROR); NaN (an unknown value) is a WARN."""
        if math.isnan(value):
            return 1
        return 2 if value >= self.error else 1 if value >= self.warn else 0


THRESHOLDS = {
    "torque": Threshold(0.99, math.inf, "|motor torque| / tau_max"),
    "power": Threshold(0.99, math.inf, "|motor torque x motor rate| / P_max"),
    "force": Threshold(0.99, math.inf, "|axial force| / F_max"),
    "end_stop": Threshold(0.8, 0.95, "|z| / z_max (1 - the end-stop margin)"),
    "root_stress": Threshold(0.5, 1.0, "largest root stress / the material's strength"),
    "energy_balance": Threshold(1e-6, 1e-3, "|E - E0 - motor work - axial work| / |E0| since the last event"),
    "stall": Threshold(5.0, 30.0, "wall s without the lockstep moving on (a missing command or state)"),
}
"""Every check: default thresholds and what its value is."""


def declare_thresholds(node: Node, checks: Iterable[str]) -> tuple[int, dict[str, Threshold]]:
    """Declare ``diagnostics.every`` and each check's thresholds on ``node``; their values.

    Refused (NodeConfigurationError naming both): a pair that is not ``0 <= warn <= error`` (NaN included),
    whose ERROR would come before its WARN.
    """
    every = declare(node, "diagnostics.every", DEFAULT_EVERY, "steps between /diagnostics arrays", minimum=1)
    found = {}
    for name in checks:
        default = THRESHOLDS[name]
        warn, error = (
            declare(node, f"diagnostics.{name}.{level}", value, f"{level.upper()} at {default.description} >= this")
            for level, value in (("warn", default.warn), ("error", default.error))
        )
        if not 0.0 <= warn <= error:
            raise NodeConfigurationError(
                f"parameters 'diagnostics.{name}.warn' ({warn:g}) and 'diagnostics.{name}.error' ({error:g}): "
                f"need 0 <= warn <= error"
            )
        found[name] = Threshold(warn, error, default.description)
    return every, found


def create_publisher(node: Node) -> Publisher:
    """``node``'s publisher of /diagnostics; publish :func:`array`'s bytes on it."""
    return node.create_publisher(DiagnosticArray, DIAGNOSTICS_TOPIC, DIAGNOSTICS_QOS)


def status(node_name: str, check: str, level: int, message: str, **values: float | str) -> Status:
    """A status of ``level`` (an index of :data:`LEVEL_NAMES`); floats in ``values`` written with 6 digits."""
    if not 0 <= level < len(LEVEL_NAMES):
        raise ValueError(f"diagnostic level {level} is none of {', '.join(LEVEL_NAMES)} (0 to {len(LEVEL_NAMES) - 1})")
    return {
        "level": level,
        "name": f"{node_name}: {check}",
        "message": message,
        "hardware_id": HARDWARE_ID,
        "values": [
            {"key": key, "value": f"{value:.6g}" if isinstance(value, float) else value}
            for key, value in values.items()
        ],
    }


TETHER_CUT_CHECK = "tether_cut"
"""The check that reports a cut of the tether (a ``sever`` event) as an ERROR: the tether is no longer whole."""
ERROR_LEVEL = LEVEL_NAMES.index("ERROR")


def cut_statuses(node_name: str, reports: Iterable[EventReport]) -> list[Status]:
    """An ERROR for each cut among a step's event reports: when, which end, what left and how much of it."""
    return [
        status(
            node_name,
            TETHER_CUT_CHECK,
            ERROR_LEVEL,
            f"the tether {_cut_words(report)} at t = {report.time:.6f} s: {-report.mass_change:,.3f} kg left from "
            f"end {report.end} as {report.released_body_id!r}",
            time=report.time,
            mass=-report.mass_change,
        )
        for report in reports
        if report.kind is EventKind.SEVER
    ]


def _cut_words(report: EventReport) -> str:
    """How the tether came apart: a scenario's cut, or a break at its strength (``tether.break_at_strength``)."""
    return "broke at its strength" if report.id.startswith(STRENGTH_BREAK_ID) else "was cut"


def ratio_status(node_name: str, check: str, threshold: Threshold, value: float, what: str) -> Status:
    """The status of a ratio check, its message saying the level and the value."""
    level = threshold.level(value)
    message = f"{LEVEL_NAMES[level]}: {what} {value:.3g}" + (
        f" (WARN at {threshold.warn:g}, ERROR at {threshold.error:g})" if level else ""
    )
    return status(node_name, check, level, message, value=value, warn=threshold.warn, error=threshold.error)


def array(time_ns: int, statuses: Iterable[Status]) -> bytes:
    """CDR bytes of the ``DiagnosticArray`` of ``statuses`` stamped ``time_ns`` (sim time), padding zeroed."""
    return cdr.encode_message(
        DIAGNOSTICS_TYPE, {"header": {"stamp": convert.stamp_fields(time_ns)}, "status": list(statuses)}
    )


def limit_use(value: float, limit: float | None) -> float | None:
    """|value| / limit, or None without a (finite) limit: such a check is left out."""
    if limit is None or not math.isfinite(limit) or limit <= 0.0:
        return None
    return abs(value) / limit


def saturation_uses(
    motor_torque: float, axial_force: float, motor_rate: float, limits: ActuatorLimits
) -> dict[str, float]:
    """How much of each finite actuator limit a command uses (torque, power at ``motor_rate``, force)."""
    uses = {
        "torque": limit_use(motor_torque, limits.tau_max),
        "power": limit_use(motor_torque * motor_rate, limits.power_max),
        "force": limit_use(axial_force, limits.force_max),
    }
    return {name: use for name, use in uses.items() if use is not None}


@dataclass
class EnergyBalance:
    """The energy-balance residual of the states: the change of total energy less the actuators' work.

    Events change the energy by design (a capture dissipates, a loss takes energy away), so the balance
    starts again at the first state checked after an event.
    """

    event_count: int = -1
    base: float = 0.0

    def residual(self, total_energy: float, motor_work: float, axial_work: float, event_count: int) -> float:
        balance = total_energy - motor_work - axial_work
        if event_count != self.event_count:
            self.event_count, self.base = event_count, balance
            return 0.0
        return abs(balance - self.base) / max(abs(self.base), 1.0)
