"""ament_python package force_feedback: executables land in install/force_feedback/lib/force_feedback/ where `ros2 run` looks."""
from setuptools import find_packages, setup

PACKAGE = "force_feedback"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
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
