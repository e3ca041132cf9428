"""ament_python package tiltwing_common: executables land in install/tiltwing_common/lib/tiltwing_common/ where `ros2 run` looks."""

from setuptools import find_packages, setup

PACKAGE = "tiltwing_common"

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
    description="Shared plumbing of tiltwing: parameter-file loading and validation, ROS environment defaults, the aircraft-state interface (AircraftOutputs, actuator layout, message codecs), frames and constants.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [],
    },
)
