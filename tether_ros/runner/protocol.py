"""What the nodes tell the process runner: exit statuses and the lines they print on stdout (ROS-free).

A node that ends for a reason the user must read (an end stop, a wait that ran out, another run in its ROS
domain) prints one ``OUTCOME <sentence>`` line and exits with the status of that reason; the runner prints
the sentence instead of a log tail. The dynamics node also prints ``PROGRESS <t> <events>`` lines.
"""

from __future__ import annotations

import argparse
from collections.abc import Iterable

from tether_ros.bags.topics import STATE

EXIT_OK = 0
EXIT_FAILED = 1
EXIT_USAGE = 2
EXIT_END_STOP = 3
"""The facility reached an axial end stop: the run ended early, as the model requires."""
EXIT_TIMED_OUT = 4
"""A bounded wait ran out (subscribers, event requests, a command)."""
EXIT_FOREIGN = 5
"""Another run (or another program) publishes on this run's topics in its ROS domain."""
EXIT_EVENT_REFUSED = 6
"""An event could not be applied when its trigger came: the run ended early, as the core requires."""
EXIT_INTEGRATION_FAILED = 7
"""The solver gave up or ran out of ``integrator.max_steps`` in a control step: the run ended early there."""
EXIT_TETHER_BROKEN = 8
"""The line broke at its strength where no tether is left: the run ended early there, as the model requires."""
EXIT_INTERRUPTED = 130
"""A signal (Ctrl-C, SIGTERM) stopped the run; ``tether sim``'s status, as a shell's 128 + SIGINT."""
EARLY_END_STATUSES = (EXIT_END_STOP, EXIT_EVENT_REFUSED, EXIT_INTEGRATION_FAILED, EXIT_TETHER_BROKEN)
"""Statuses of a run the model itself ended early (not a failure of the software)."""

DEFAULT_WAIT_TIMEOUT_S = 60.0
"""Wall seconds a node waits for subscribers, event requests or a command before it gives up."""

CONTROLLERS = ("internal", "external")
"""``tether sim --controller``: controller_node, or none of ours (the user's own node closes the loop)."""
EXTERNAL_CONTROLLER = CONTROLLERS[1]

OUTCOME_PREFIX = "OUTCOME "
PROGRESS_PREFIX = "PROGRESS "
FOXGLOVE_DEFAULT_PORT = 8765
"""Foxglove's own default for a WebSocket connection."""
FOXGLOVE_PREFIX = "FOXGLOVE "
"""foxglove_bridge's ``FOXGLOVE ws://HOST:PORT`` line, once its server listens."""
MAX_PORT = 65535
PLAYER_MAX_SECONDS = 1e12
"""Largest time, rate or timeout the player takes (its parameters' range, and `tether play`'s): about 31,700
years."""


def port_number(text: str) -> int:
    """``--port``: a TCP port from 0 (any free one) to 65535; otherwise argparse's error, saying so."""
    if not text.isdigit() or int(text) > MAX_PORT:
        raise argparse.ArgumentTypeError(f"must be a TCP port from 0 to {MAX_PORT}, got {text}")
    return int(text)


SUBSCRIBERS_SEPARATOR = "="
"""``TOPIC=N`` entries of the dynamics node's ``subscribers`` parameter."""


def subscriber_entries(counts: dict[str, int]) -> list[str]:
    """``TOPIC=N`` entries for the ``subscribers`` parameter, in the order given."""
    return [f"{topic}{SUBSCRIBERS_SEPARATOR}{count}" for topic, count in counts.items() if count > 0]


def parse_subscriber_entries(entries: Iterable[str]) -> dict[str, int]:
    """``{topic: minimum subscriber count}`` from ``TOPIC=N`` entries; ValueError names a bad entry."""
    counts: dict[str, int] = {}
    for entry in entries:
        topic, separator, count = entry.rpartition(SUBSCRIBERS_SEPARATOR)
        if not separator or not topic.startswith("/") or not count.isdigit():
            example = f"{STATE}{SUBSCRIBERS_SEPARATOR}2"
            raise ValueError(f"{entry!r} is not TOPIC{SUBSCRIBERS_SEPARATOR}COUNT (e.g. {example!r})")
        counts[topic] = int(count)
    return counts
