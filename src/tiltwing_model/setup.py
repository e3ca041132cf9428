"""ament_python package tiltwing_model: the aircraft model library (no nodes, no executables)."""

from setuptools import find_packages, setup

PACKAGE = "tiltwing_model"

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
    description="Model of the tandem tilt-wing eVTOL: vehicle data schema, strip aerodynamics, propellers, air brake and gear loads, pseudo-control effectiveness, actuator limits.",
    license="Apache-2.0",
)
