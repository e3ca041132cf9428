# Source this file (after scripts/setup.sh) for a shell with the tiltwing workspace:
#   source scripts/env.sh
# It activates the venv, adds the ROS environment and the built workspace, and keeps DDS on this
# machine (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST unless you set it yourself).
_tw_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
_tw_venv="${TILTWING_VENV:-$_tw_root/.venv}"
if [[ "$(cat "$_tw_root/.setup-stamps/ros_mode" 2>/dev/null)" == system ]]; then
    source /opt/ros/jazzy/setup.bash
else
    export AMENT_PREFIX_PATH="$_tw_venv${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
    export CMAKE_PREFIX_PATH="$_tw_venv${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}"
fi
source "$_tw_venv/bin/activate"
source "$_tw_root/install/setup.bash"
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
export TILTWING_ROOT="$_tw_root"
# the `tiltwing` command (on a full ROS install also: ros2 run tiltwing_tools tiltwing)
case ":$PATH:" in *":$_tw_root/install/tiltwing_tools/lib/tiltwing_tools:"*) ;;
    *) export PATH="$_tw_root/install/tiltwing_tools/lib/tiltwing_tools:$PATH" ;; esac
export TILTWING_PARAMS_DIR="${TILTWING_PARAMS_DIR:-$_tw_root/params}"
unset _tw_root _tw_venv
