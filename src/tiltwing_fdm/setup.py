"""ament_python package tiltwing_fdm: executables land in install/tiltwing_fdm/lib/tiltwing_fdm/ where `ros2 run` looks."""

import glob
import os

from setuptools import find_packages, setup

PACKAGE = "tiltwing_fdm"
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
        ("share/" + PACKAGE + "/config", config("config/aircraft.yaml") + config("config/environment.yaml")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="tiltwing maintainers",
    maintainer_email="maintainers@tiltwing.dev",
    description="Flight dynamics (the plant) of the tandem tilt-wing eVTOL: 6-DoF rigid body and RK4 over the loads of tiltwing_model, actuator dynamics, ground contact, trim; and the fdm node.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "fdm = tiltwing_fdm.fdm_node:main",
            "trim_table = tiltwing_fdm.trim_table:main",
        ],
    },
)
