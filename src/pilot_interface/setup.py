"""ament_python package pilot_interface: executables land in install/pilot_interface/lib/pilot_interface/ where `ros2 run` looks."""

import glob
import os

from setuptools import find_packages, setup

PACKAGE = "pilot_interface"
HERE = os.path.dirname(os.path.realpath(__file__))


def config(pattern: str) -> list[str]:
    """Files of config/ (links to the workspace's params/, the files' source) relative to here."""
    return sorted(os.path.relpath(p, HERE) for p in glob.glob(os.path.join(HERE, pattern)))


setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
        ("share/" + PACKAGE + "/config", config("config/pilot.yaml")),
        ("share/" + PACKAGE + "/config/missions", config("config/missions/*.yaml")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="tiltwing maintainers",
    maintainer_email="maintainers@tiltwing.dev",
    description="Pilot sources for tiltwing: scripted mission pilot (YAML), sensor_msgs/Joy and local joystick input, keyboard input.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "scripted_pilot = pilot_interface.scripted_pilot_node:main",
            "joy_pilot = pilot_interface.joy_pilot_node:main",
            "joystick_pilot = pilot_interface.joystick_pilot_node:main",
            "keyboard_pilot = pilot_interface.keyboard_pilot_node:main",
            "recorded_pilot = pilot_interface.recorded_pilot_node:main",
        ],
    },
)
