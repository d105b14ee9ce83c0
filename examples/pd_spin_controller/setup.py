"""Build description of the pd_spin_controller ament_python package (copy this directory into your workspace)."""

from setuptools import setup

PACKAGE_NAME = "pd_spin_controller"

setup(
    name=PACKAGE_NAME,
    version="0.1.0",
    packages=[PACKAGE_NAME],
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE_NAME}"]),
        (f"share/{PACKAGE_NAME}", ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="tether_ros maintainers",
    maintainer_email="tether_ros@example.invalid",
    description="A minimal external controller for tether_ros: a PD law on the tether's spin rate",
    license="Apache-2.0",
    entry_points={"console_scripts": ["pd_spin_controller = pd_spin_controller.node:main"]},
)
