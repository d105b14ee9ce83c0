"""Stamps read from CDR bytes without decoding, as the recorder does."""

from __future__ import annotations

import pytest

from tether_ros.bags.stamps import leading_time_ns, starts_with_time
from tether_ros.bags.types import new_message, serialize

NS = 1_000_000_000


@pytest.mark.parametrize(
    ("type_name", "expected"),
    [
        ("tether_msgs/msg/TetherState", True),
        ("rosgraph_msgs/msg/Clock", True),
        ("visualization_msgs/msg/MarkerArray", False),
        ("geometry_msgs/msg/Vector3", False),
        ("tether_msgs/msg/Nope", False),
    ],
)
def test_types_that_start_with_a_stamp_are_recognised(type_name: str, expected: bool) -> None:
    assert starts_with_time(type_name) is expected


def test_the_header_stamp_is_read_from_the_bytes() -> None:
    stamp = new_message("builtin_interfaces/msg/Time", sec=1234, nanosec=567_000_001)
    header = new_message("std_msgs/msg/Header", stamp=stamp, frame_id="eci")
    data = serialize(new_message("tether_msgs/msg/TetherState", header=header), "tether_msgs/msg/TetherState")
    assert leading_time_ns(data) == 1234 * NS + 567_000_001


def test_the_clock_value_is_read_from_the_bytes() -> None:
    clock = new_message("rosgraph_msgs/msg/Clock", clock=new_message("builtin_interfaces/msg/Time", sec=7, nanosec=5))
    assert leading_time_ns(serialize(clock, "rosgraph_msgs/msg/Clock")) == 7 * NS + 5


def test_big_endian_bytes_are_read_as_big_endian() -> None:
    data = bytes([0x00, 0x00, 0x00, 0x00]) + (3).to_bytes(4, "big") + (9).to_bytes(4, "big")
    assert leading_time_ns(data) == 3 * NS + 9


def test_too_short_data_has_no_stamp() -> None:
    assert leading_time_ns(b"\x00\x01\x00\x00\x01") is None
