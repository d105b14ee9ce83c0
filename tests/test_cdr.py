"""tether_ros.cdr: the struct codecs write what rclpy reads and read what rclpy writes, every field exact."""

from __future__ import annotations

from typing import Any

import pytest
from rclpy.serialization import deserialize_message, serialize_message

from tether_ros import cdr, topics

from tests.ros.message_samples import flatten, message_class, message_type_names, same_value, sample_message

FLAT_TYPES = message_type_names()
"""Every tether_msgs type is flat (primitives, nested messages and unbounded strings)."""


def nested(flat: dict[str, object]) -> dict[str, Any]:
    """{"a.b": 1} -> {"a": {"b": 1}}: the Fields shape of tether_ros.convert."""
    fields: dict[str, Any] = {}
    for path, value in flat.items():
        *parents, leaf = path.split(".")
        node = fields
        for parent in parents:
            node = node.setdefault(parent, {})
        node[leaf] = value
    return fields


def assert_same_leaves(actual: dict[str, object], expected: dict[str, object]) -> None:
    assert list(actual) == list(expected)
    different = [path for path in expected if not same_value(actual[path], expected[path])]
    assert different == [], {path: (actual[path], expected[path]) for path in different}


@pytest.mark.parametrize("type_name", FLAT_TYPES)
def test_rclpy_reads_every_field_the_codec_writes(type_name: str) -> None:
    sample = sample_message(type_name)
    expected = flatten(sample)
    data = cdr.codec(f"tether_msgs/msg/{type_name}").encode(nested(expected))
    assert len(data) == len(serialize_message(sample))
    assert_same_leaves(flatten(deserialize_message(data, message_class(type_name))), expected)


@pytest.mark.parametrize("type_name", FLAT_TYPES)
def test_the_codec_reads_every_field_rclpy_writes(type_name: str) -> None:
    sample = sample_message(type_name)
    codec = cdr.codec(f"tether_msgs/msg/{type_name}")
    decoded = codec.decode(serialize_message(sample))
    assert_same_leaves(dict(zip(codec.paths, decoded, strict=True)), flatten(sample))


def test_encoding_is_deterministic_with_zeroed_padding() -> None:
    codec = cdr.codec(topics.STATE.type_name)
    fields = nested(flatten(sample_message("TetherState")))
    first, second = codec.encode(fields), codec.encode(fields)
    assert first == second
    assert first[:4] == cdr.ENCAPSULATION


def test_a_field_left_out_takes_its_default() -> None:
    codec = cdr.codec(topics.COMMAND.type_name)
    message = deserialize_message(codec.encode({"step": 7, "motor_torque": 1.5}), message_class("TetherCommand"))
    assert (message.step, message.motor_torque, message.axial_force, message.mode) == (7, 1.5, 0.0, "")
    assert message.header.frame_id == ""


def test_dds_padding_after_the_message_is_ignored() -> None:
    codec = cdr.codec(topics.COMMAND.type_name)
    data = codec.encode({"step": 3, "mode": "constant"})
    assert codec.decode(data + b"\x00\x00\x00") == codec.decode(data)


def test_truncated_bytes_are_refused_naming_the_type() -> None:
    codec = cdr.codec(topics.STATE.type_name)
    data = codec.encode({})
    with pytest.raises(cdr.CdrDecodeError, match="TetherState: 100 bytes"):
        codec.decode(data[:100])


def test_big_endian_bytes_are_refused() -> None:
    codec = cdr.codec("rosgraph_msgs/msg/Clock")
    data = codec.encode({"clock": {"sec": 1, "nanosec": 2}})
    with pytest.raises(cdr.CdrDecodeError, match="not little-endian"):
        codec.decode(b"\x00\x00" + data[2:])


def test_a_type_with_a_sequence_has_no_codec() -> None:
    with pytest.raises(cdr.NotFlatError, match="markers"):
        cdr.codec(topics.MARKERS.type_name)
