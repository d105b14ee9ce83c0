"""QoS profiles in rosbag2 metadata version 9 form."""

from __future__ import annotations

import pytest

from tether_ros.bags.qos import (
    INFINITE,
    INFINITE_DURATION_NS,
    LATCHED_PROFILE,
    InvalidQosError,
    QosDuration,
    QosProfile,
    profiles_from_yaml,
    profiles_to_yaml,
)


def test_an_infinite_duration_is_written_as_rmw_writes_it() -> None:
    assert (INFINITE.sec, INFINITE.nsec) == (9223372036, 854775807)
    assert INFINITE.nanoseconds == INFINITE_DURATION_NS
    assert INFINITE.is_infinite


def test_a_profile_has_the_keys_of_rosbag2_in_rosbag2_order() -> None:
    assert list(LATCHED_PROFILE.to_dict()) == [
        "history",
        "depth",
        "reliability",
        "durability",
        "deadline",
        "lifespan",
        "liveliness",
        "liveliness_lease_duration",
        "avoid_ros_namespace_conventions",
    ]
    assert LATCHED_PROFILE.to_dict()["durability"] == "transient_local"


def test_profiles_round_trip_through_the_channel_metadata_string() -> None:
    profiles = [LATCHED_PROFILE, QosProfile(history="unknown", depth=0, deadline=QosDuration.from_ns(1_500_000_000))]
    assert profiles_from_yaml(profiles_to_yaml(profiles)) == profiles


def test_no_profiles_are_an_empty_list() -> None:
    assert profiles_to_yaml([]) == "[]"
    assert profiles_from_yaml("[]") == []
    assert profiles_from_yaml(None) == []


@pytest.mark.parametrize(
    ("field", "value"), [("reliability", "sometimes"), ("durability", "forever"), ("history", "all")]
)
def test_an_unknown_policy_is_rejected_by_name(field: str, value: str) -> None:
    with pytest.raises(InvalidQosError, match=field):
        QosProfile(**{field: value})  # type: ignore[arg-type]


def test_a_malformed_profile_mapping_is_rejected() -> None:
    with pytest.raises(InvalidQosError, match="malformed"):
        QosProfile.from_dict({"history": "keep_last"})
