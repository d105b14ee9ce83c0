"""``metadata.yaml`` of a rosbag2 bag, version 9 as ROS 2 Jazzy writes it.

The same mapping (without the ``rosbag2_bagfile_information`` key) is what rosbag2's MCAP
storage plugin stores in each file's ``rosbag2`` metadata record under ``serialized_metadata``.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from .errors import NotABagError
from .qos import QosProfile, profiles_from_yaml

METADATA_FILE = "metadata.yaml"
METADATA_VERSION = 9
ROOT_KEY = "rosbag2_bagfile_information"
STORAGE_IDENTIFIER = "mcap"
ROS_DISTRO = "jazzy"
MCAP_METADATA_NAME = "rosbag2"  # name of the MCAP metadata record rosbag2 writes
MCAP_METADATA_KEY = "serialized_metadata"
SCENARIO_KEY = "tether_ros.scenario"  # custom_data key of the scenario YAML text
SCENARIO_NAME_KEY = "tether_ros.scenario_name"
RUN_STATUS_KEY = "tether_ros.status"  # custom_data key of how a headless run ended (completed, end_stop, interrupted)
RUN_MODE_KEY = "tether_ros.mode"  # custom_data key of the runner that wrote the bag (headless)


@dataclass(frozen=True)
class TopicMetadata:
    """One topic of the bag and how many messages it holds."""

    name: str
    type: str
    type_description_hash: str
    message_count: int
    offered_qos_profiles: tuple[QosProfile, ...] = ()
    serialization_format: str = "cdr"

    def to_dict(self) -> dict[str, Any]:
        return {
            "topic_metadata": {
                "name": self.name,
                "type": self.type,
                "serialization_format": self.serialization_format,
                "offered_qos_profiles": [p.to_dict() for p in self.offered_qos_profiles],
                "type_description_hash": self.type_description_hash,
            },
            "message_count": self.message_count,
        }


@dataclass(frozen=True)
class FileMetadata:
    """One storage file of the bag."""

    path: str  # relative to the bag directory
    starting_time_ns: int
    duration_ns: int
    message_count: int

    def to_dict(self) -> dict[str, Any]:
        return {
            "path": self.path,
            "starting_time": {"nanoseconds_since_epoch": self.starting_time_ns},
            "duration": {"nanoseconds": self.duration_ns},
            "message_count": self.message_count,
        }


@dataclass(frozen=True)
class BagMetadata:
    """The content of ``metadata.yaml``."""

    starting_time_ns: int
    duration_ns: int
    message_count: int
    topics: tuple[TopicMetadata, ...]
    files: tuple[FileMetadata, ...]
    custom_data: Mapping[str, str] = field(default_factory=dict)
    compression_format: str = ""  # rosbag2 leaves these empty for MCAP chunk compression
    compression_mode: str = ""
    version: int = METADATA_VERSION
    storage_identifier: str = STORAGE_IDENTIFIER
    ros_distro: str = ROS_DISTRO

    @property
    def relative_file_paths(self) -> list[str]:
        return [f.path for f in self.files]

    def topic(self, name: str) -> TopicMetadata | None:
        return next((t for t in self.topics if t.name == name), None)

    def to_dict(self) -> dict[str, Any]:
        """The ``rosbag2_bagfile_information`` mapping in rosbag2's key order."""
        return {
            "version": self.version,
            "storage_identifier": self.storage_identifier,
            "duration": {"nanoseconds": self.duration_ns},
            "starting_time": {"nanoseconds_since_epoch": self.starting_time_ns},
            "message_count": self.message_count,
            "topics_with_message_count": [t.to_dict() for t in self.topics],
            "compression_format": self.compression_format,
            "compression_mode": self.compression_mode,
            "relative_file_paths": self.relative_file_paths,
            "files": [f.to_dict() for f in self.files],
            "custom_data": dict(self.custom_data) or None,
            "ros_distro": self.ros_distro,
        }


class _RosbagDumper(yaml.SafeDumper):
    """Block YAML laid out like yaml-cpp: indented sequences, ``""`` and ``~``."""

    def increase_indent(self, flow: bool = False, indentless: bool = False) -> None:
        super().increase_indent(flow, False)


def _represent_str(dumper: yaml.SafeDumper, value: str) -> yaml.Node:
    if value == "":
        return dumper.represent_scalar("tag:yaml.org,2002:str", "", style='"')
    if "\n" in value:
        return dumper.represent_scalar("tag:yaml.org,2002:str", value, style="|")
    return dumper.represent_str(value)


def _represent_none(dumper: yaml.SafeDumper, _: None) -> yaml.Node:
    return dumper.represent_scalar("tag:yaml.org,2002:null", "~")


_RosbagDumper.add_representer(str, _represent_str)
_RosbagDumper.add_representer(type(None), _represent_none)


def dump_yaml(data: object) -> str:
    return yaml.dump(data, Dumper=_RosbagDumper, sort_keys=False, default_flow_style=False, allow_unicode=True)


def serialized_metadata(metadata: BagMetadata) -> str:
    """The text of the MCAP ``rosbag2`` metadata record (``YAML::Dump`` of the bag info)."""
    return dump_yaml(metadata.to_dict())


def write_metadata(bag_dir: Path, metadata: BagMetadata) -> None:
    """Write ``metadata.yaml`` atomically (a reader never sees half a file)."""
    target = bag_dir / METADATA_FILE
    temporary = bag_dir / f".{METADATA_FILE}.tmp"
    with temporary.open("w", encoding="utf-8") as stream:
        stream.write(dump_yaml({ROOT_KEY: metadata.to_dict()}))
        stream.flush()
        os.fsync(stream.fileno())
    temporary.replace(target)


def _nested_int(data: Mapping[str, Any], key: str, inner: str) -> int:
    return int(data[key][inner])


def metadata_from_dict(info: Mapping[str, Any]) -> BagMetadata:
    """Parse a ``rosbag2_bagfile_information`` mapping (raises KeyError/TypeError/ValueError)."""
    topics = tuple(
        TopicMetadata(
            name=str(entry["topic_metadata"]["name"]),
            type=str(entry["topic_metadata"]["type"]),
            type_description_hash=str(entry["topic_metadata"].get("type_description_hash", "")),
            message_count=int(entry["message_count"]),
            offered_qos_profiles=tuple(profiles_from_yaml(entry["topic_metadata"].get("offered_qos_profiles"))),
            serialization_format=str(entry["topic_metadata"].get("serialization_format", "cdr")),
        )
        for entry in info.get("topics_with_message_count") or []
    )
    files = tuple(
        FileMetadata(
            path=str(entry["path"]),
            starting_time_ns=_nested_int(entry, "starting_time", "nanoseconds_since_epoch"),
            duration_ns=_nested_int(entry, "duration", "nanoseconds"),
            message_count=int(entry["message_count"]),
        )
        for entry in info.get("files") or []
    )
    if not files:  # metadata of version < 5 lists only the paths
        files = tuple(FileMetadata(str(p), 0, 0, 0) for p in info.get("relative_file_paths") or [])
    custom = info.get("custom_data") or {}
    return BagMetadata(
        starting_time_ns=_nested_int(info, "starting_time", "nanoseconds_since_epoch"),
        duration_ns=_nested_int(info, "duration", "nanoseconds"),
        message_count=int(info["message_count"]),
        topics=topics,
        files=files,
        custom_data={str(k): str(v) for k, v in custom.items()},
        compression_format=str(info.get("compression_format") or ""),
        compression_mode=str(info.get("compression_mode") or ""),
        version=int(info["version"]),
        storage_identifier=str(info["storage_identifier"]),
        ros_distro=str(info.get("ros_distro") or ""),
    )


def read_metadata(bag_dir: Path) -> BagMetadata:
    """Parse ``bag_dir/metadata.yaml``; :class:`NotABagError` names what is wrong."""
    path = bag_dir / METADATA_FILE
    if not bag_dir.is_dir():
        raise NotABagError(f"{bag_dir} is not a directory")
    if not path.is_file():
        raise NotABagError(f"{bag_dir} is not a bag: it has no {METADATA_FILE}")
    try:
        document = yaml.safe_load(path.read_text("utf-8"))
        return metadata_from_dict(document[ROOT_KEY])
    except (yaml.YAMLError, KeyError, TypeError, ValueError) as err:
        raise NotABagError(f"{path} is not rosbag2 metadata: {type(err).__name__}: {err}") from None
