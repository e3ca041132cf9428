"""ament_python package tiltwing_tools: executables land in install/tiltwing_tools/lib/tiltwing_tools/ where `ros2 run` looks."""

from setuptools import find_packages, setup

PACKAGE = "tiltwing_tools"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
        ("share/" + PACKAGE + "/launch", ["launch/tiltwing.launch.py"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="tiltwing maintainers",
    maintainer_email="maintainers@tiltwing.dev",
    description="How people run tiltwing: launch script, MCAP recorder and replay, topic and bag inspection, the in-process chain, plots and the main mission job, behind one tiltwing command (judging a run: tiltwing_eval).",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "tiltwing = tiltwing_tools.cli:main",
            "recorder = tiltwing_tools.recorder_node:main",
            "replay = tiltwing_tools.replay:main",
        ],
    },
)
