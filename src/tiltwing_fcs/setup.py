"""ament_python package tiltwing_fcs: executables land in install/tiltwing_fcs/lib/tiltwing_fcs/ where `ros2 run` looks."""

import glob
import os

from setuptools import find_packages, setup

PACKAGE = "tiltwing_fcs"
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
        (
            "share/" + PACKAGE + "/config",
            config("config/controller.yaml")
            + config("config/command_filter.yaml")
            + config("config/onboard_model.yaml"),
        ),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="tiltwing maintainers",
    maintainer_email="maintainers@tiltwing.dev",
    description="Flight control of the tandem tilt-wing: pilot command filters, reference models, hybrid NDI, OSQP control allocation, the onboard model; the command_filter and controller nodes.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "controller = tiltwing_fcs.controller_node:main",
            "command_filter = tiltwing_fcs.command_filter_node:main",
        ],
    },
)
