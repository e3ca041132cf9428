"""ament_python package tiltwing_description: the URDF in share/tiltwing_description/urdf/, the
state_publisher executable in install/tiltwing_description/lib/tiltwing_description/."""

from glob import glob

from setuptools import find_packages, setup

PACKAGE = "tiltwing_description"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
        ("share/" + PACKAGE + "/urdf", glob("urdf/*.urdf")),
        ("share/" + PACKAGE + "/config", ["config/description.yaml"]),  # a link to params/description.yaml
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="tiltwing maintainers",
    maintainer_email="maintainers@tiltwing.dev",
    description="Robot model (URDF) of the tandem tilt-wing and its state publisher: /tf, /tf_static, robot_description, joint_states and fdm/imu from the fdm's state.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "state_publisher = tiltwing_description.state_publisher_node:main",
            "generate_urdf = tiltwing_description.robot_model:generate_main",
        ],
    },
)
