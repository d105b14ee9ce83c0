# Source this file from bash to enter the tether_ros environment:
#   source scripts/env.bash             the venv (ROS 2 Jazzy wheels) plus the built workspace install/
#   source scripts/env.bash --underlay  the venv only, as colcon needs it to build the workspace
# The ROS 2 wheels install every package into the venv prefix, so the venv is the underlay that
# /opt/ros/jazzy would be on a regular install. DDS discovery stays on this machine.

_tether_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
_tether_venv="$_tether_root/.venv"

export VIRTUAL_ENV="$_tether_venv"
export PATH="$_tether_venv/bin${PATH:+:$PATH}"
export AMENT_PREFIX_PATH="$_tether_venv${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
export CMAKE_PREFIX_PATH="$_tether_venv${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}"
export ROS_DISTRO="${ROS_DISTRO:-jazzy}"
export RMW_IMPLEMENTATION="${RMW_IMPLEMENTATION:-rmw_fastrtps_cpp}"
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"

if [ "${1:-}" != "--underlay" ] && [ -f "$_tether_root/install/setup.bash" ]; then
    # shellcheck disable=SC1091
    source "$_tether_root/install/setup.bash"
fi

unset _tether_root _tether_venv
