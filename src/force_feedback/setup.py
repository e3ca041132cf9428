"""ament_python package force_feedback: executables land in install/force_feedback/lib/force_feedback/ where `ros2 run` looks."""

import glob
import os

from setuptools import find_packages, setup

PACKAGE = "force_feedback"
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
        ("share/" + PACKAGE + "/config", config("config/force_feedback.yaml")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="tiltwing maintainers",
    maintainer_email="maintainers@tiltwing.dev",
    description="Active side stick of tiltwing: force-feedback cue laws (zero point, resistance), virtual stick model, evdev force-feedback joystick bridge, and the active_stick node.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "active_stick = force_feedback.active_stick_node:main",
        ],
    },
)
