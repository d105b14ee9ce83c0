"""The project's typestore: standard Jazzy types plus tether_msgs, schema text and RIHS01 hashes."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from tether_ros.bags import types
from tether_ros.bags.errors import UnknownFieldError, UnknownMessageTypeError

PROJECT_TYPES = [
    "tether_msgs/msg/TetherState",
    "tether_msgs/msg/OrbitElements",
    "tether_msgs/msg/TetherCommand",
    "tether_msgs/msg/PayloadEventRequest",
    "tether_msgs/msg/PayloadEventReport",
    "tether_msgs/msg/ReleasedBody",
]
STANDARD_TYPES = [
    "std_msgs/msg/Header",
    "geometry_msgs/msg/Vector3",
    "builtin_interfaces/msg/Time",
    "rosgraph_msgs/msg/Clock",
    "visualization_msgs/msg/MarkerArray",
]
# Published by rosidl for ROS 2 Jazzy (std_msgs/msg/Header.json in the std_msgs package).
JAZZY_HEADER_RIHS01 = "RIHS01_f49fb3ae2cf070f793645ff749683ac6b06203e41c891e17701b1cb597ce6a01"


@pytest.mark.parametrize("type_name", PROJECT_TYPES + STANDARD_TYPES)
def test_every_project_and_standard_type_is_in_the_typestore(type_name: str) -> None:
    types.require_type(type_name)
    assert types.message_type_info(type_name).rihs01.startswith("RIHS01_")


def test_an_unknown_type_raises_an_error_that_names_it() -> None:
    with pytest.raises(UnknownMessageTypeError, match="tether_msgs/msg/Nope"):
        types.message_type_info("tether_msgs/msg/Nope")


def test_the_header_hash_is_the_one_jazzy_publishes() -> None:
    assert types.message_type_info("std_msgs/msg/Header").rihs01 == JAZZY_HEADER_RIHS01


@pytest.mark.parametrize("type_name", PROJECT_TYPES)
def test_schema_text_parses_back_to_a_type_with_the_same_hash(type_name: str) -> None:
    info = types.message_type_info(type_name)
    store = get_typestore(Stores.EMPTY)
    store.register(get_types_from_msg(info.schema_text, type_name))
    assert store.hash_rihs01(type_name) == info.rihs01


def test_schema_text_lists_dependencies_after_separator_lines() -> None:
    text = types.message_type_info("tether_msgs/msg/PayloadEventReport").schema_text
    separator = "=" * 80
    assert f"{separator}\nMSG: std_msgs/Header\n" in text
    assert f"{separator}\nMSG: tether_msgs/OrbitElements\n" in text
    assert text.startswith("std_msgs/Header header\n")


def _installed_type_description(type_name: str) -> Path | None:
    package, _, name = type_name.split("/")
    for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
        candidate = Path(prefix) / "share" / package / "msg" / f"{name}.json"
        if prefix and candidate.is_file():
            return candidate
    return None


@pytest.mark.parametrize("type_name", PROJECT_TYPES)
def test_project_hashes_equal_the_ones_rosidl_generated(type_name: str) -> None:
    description = _installed_type_description(type_name)
    if description is None:
        pytest.skip("the built tether_msgs is not on AMENT_PREFIX_PATH")
    hashes = json.loads(description.read_text())["type_hashes"]
    expected = next(entry["hash_string"] for entry in hashes if entry["type_name"] == type_name)
    assert types.message_type_info(type_name).rihs01 == expected


def test_new_message_fills_defaults_and_round_trips_through_cdr() -> None:
    state = types.new_message("tether_msgs/msg/TetherState", r=7.0e6, step=3)
    decoded = types.deserialize(types.serialize(state, "tether_msgs/msg/TetherState"), "tether_msgs/msg/TetherState")
    assert decoded.r == pytest.approx(7.0e6, rel=0, abs=0)
    assert decoded.step == 3
    assert decoded.com_position.x == pytest.approx(0.0, abs=0)


def test_new_message_rejects_a_field_the_type_does_not_have() -> None:
    with pytest.raises(UnknownFieldError, match="radius"):
        types.new_message("tether_msgs/msg/TetherState", radius=1.0)
