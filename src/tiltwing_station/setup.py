"""ament_python package tiltwing_station: executables land in install/tiltwing_station/lib/tiltwing_station/ where `ros2 run` looks."""

from setuptools import find_packages, setup

PACKAGE = "tiltwing_station"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={PACKAGE: ["web/*"]},
    include_package_data=True,
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
        ("share/" + PACKAGE + "/config", ["config/station.yaml"]),  # a link to params/station.yaml
    ],
    install_requires=["setuptools"],
    zip_safe=False,
    maintainer="tiltwing maintainers",
    maintainer_email="maintainers@tiltwing.dev",
    description="Pilot station: a Foxglove WebSocket bridge of the live graph (every topic as ros2msg/CDR, "
    "client publishing on the pilot-input topics only) and the primary flight display in the browser.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "station = tiltwing_station.station_node:main",
        ],
    },
)
