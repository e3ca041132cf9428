"""ament_python package tiltwing_eval: how a run is judged (no executables; tiltwing_tools has the commands)."""

from setuptools import find_packages, setup

PACKAGE = "tiltwing_eval"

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
    description="How a run is judged: envelope oracle, stick-release settle states, mission series and summary, the fig:results_sim figure.",
    license="Apache-2.0",
)
