"""Shared helpers of the bag tests: synthetic fixtures and bag copies with changes."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from tether_ros.bags.reader import BagReader
from tether_ros.bags.types import deserialize, serialize
from tether_ros.bags.writer import BagWriter, WriterOptions

REPO_ROOT = Path(__file__).resolve().parents[2]
REFERENCE_DIR = REPO_ROOT / "bags" / "reference"


def reference_bags() -> list[Path]:
    """The committed reference recordings (directories with a metadata.yaml), if any."""
    if not REFERENCE_DIR.is_dir():
        return []
    return sorted(p for p in REFERENCE_DIR.iterdir() if (p / "metadata.yaml").is_file())


def copy_bag(
    source: Path,
    target: Path,
    change: Callable[[str, Any], Any] | None = None,
    keep: Callable[[str, int], bool] | None = None,
    options: WriterOptions | None = None,
) -> Path:
    """Rewrite ``source`` into ``target``; ``change(topic, message)`` may alter decoded messages."""
    reader = BagReader(source)
    with BagWriter(target, options) as writer:
        for key, value in reader.metadata.custom_data.items():
            writer.set_custom_data(key, value)
        for topic in reader.metadata.topics:
            writer.add_topic(topic.name, topic.type, topic.offered_qos_profiles)
        for raw in reader.raw_messages():
            if keep is not None and not keep(raw.topic, raw.log_time_ns):
                continue
            data = raw.data
            if change is not None:
                message = change(raw.topic, deserialize(raw.data, raw.type_name))
                data = serialize(message, raw.type_name)
            writer.write(raw.topic, data, raw.log_time_ns, raw.publish_time_ns)
    return target
