"""ament_python package tiltwing_ocp: the optimal-control study of sec:res:ocp (CasADi, IPOPT)."""

from setuptools import find_packages, setup

PACKAGE = "tiltwing_ocp"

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
    description="Optimal-control study of the tandem tilt-wing (sec:res:ocp): the flight dynamics written symbolically in CasADi, direct collocation solved by IPOPT, optima re-flown in the simulation.",
    license="Apache-2.0",
    entry_points={"console_scripts": []},
)
