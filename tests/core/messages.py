"""Field names of the tether_msgs definitions, read from msg_defs/msg (no ROS needed)."""

from __future__ import annotations

import re
from pathlib import Path

MESSAGES = Path(__file__).resolve().parents[2] / "msg_defs" / "msg"
NODE_BOOKKEEPING = {"header", "step", "event_count"}
"""Message fields the nodes fill in themselves, not outputs of the core."""


def message_fields(name: str) -> set[str]:
    """Names of the fields (not constants) of ``msg_defs/msg/<name>.msg``, without node bookkeeping."""
    fields = set()
    for line in (MESSAGES / f"{name}.msg").read_text().splitlines():
        match = re.match(r"^\s*([\w/]+)\s+(\w+)\s*(#.*)?$", line)
        if match and "=" not in line.split("#")[0]:
            fields.add(match.group(2))
    return fields - NODE_BOOKKEEPING
