"""`tether version`: print the package version and the ROS 2 distribution it runs on."""

from __future__ import annotations

import argparse
import os
import re
from importlib import metadata

PACKAGE_DISTRIBUTION = "tether_ros"
UNKNOWN = "unknown"
# ROS 2 wheels on PyPI are named ros-<distro>-<package>, e.g. ros-jazzy-rclpy.
_ROS_WHEEL_NAME = re.compile(r"^ros-(?P<distro>[a-z]+)-rclpy$")


def package_version() -> str:
    """Version of the installed tether_ros distribution, or "unknown" when it is not installed."""
    try:
        return metadata.version(PACKAGE_DISTRIBUTION)
    except metadata.PackageNotFoundError:
        return UNKNOWN


def ros_distro() -> str:
    """ROS 2 distribution: $ROS_DISTRO (set by a ROS install's setup script), else the distro of
    the installed rclpy wheel, else "unknown"."""
    from_environment = os.environ.get("ROS_DISTRO", "").strip()
    if from_environment:
        return from_environment
    for distribution in metadata.distributions():
        match = _ROS_WHEEL_NAME.match((distribution.metadata["Name"] or "").lower())
        if match:
            return match["distro"]
    return UNKNOWN


def version(args: argparse.Namespace) -> int:
    """Print `tether_ros <version> (ROS 2 <distro>)`."""
    del args  # the verb takes no options
    print(f"tether_ros {package_version()} (ROS 2 {ros_distro()})")
    return 0


def add_parser(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    parser = subparsers.add_parser(
        "version",
        help="print the package version and the ROS 2 distribution",
        description="Print the tether_ros package version and the ROS 2 distribution in use.",
    )
    parser.set_defaults(verb=version)
