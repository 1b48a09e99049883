# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""ament_python build for wing_model (works with colcon and with plain pip)."""

import ast
from glob import glob
from pathlib import Path

from setuptools import find_packages, setup

package_name = 'wing_model'


def graph_nodes() -> tuple[str, ...]:
    """
    Return the node list, read (not imported.

    Nothing is installed yet) from its one place, wing_model/interfaces/topics.py's ``NODES``; each
    node is a console script of its own name.
    """
    source = Path(__file__).resolve().parent / 'wing_model' / 'interfaces' / 'topics.py'
    for node in ast.parse(source.read_text()).body:
        if isinstance(node, ast.Assign) and getattr(node.targets[0], 'id', '') == 'NODES':
            return tuple(ast.literal_eval(node.value))
    raise RuntimeError(f'no NODES in {source}')


setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'test.*']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml') + glob('config/*.xml')),
        ('share/' + package_name + '/config/missions', glob('config/missions/*.yaml')),
        ('share/' + package_name + '/launch_scripts', glob('launch_scripts/*.py')),
    ],
    python_requires='>=3.10',
    install_requires=[
        'numpy>=1.26',
        'scipy>=1.11',
        'PyYAML>=6.0',
        'matplotlib>=3.8',
        'tqdm>=4.66',
        'mcap>=1.2',
        'mcap-ros2-support>=0.5',
        'zstandard>=0.22',
        'rerun-sdk==0.41.*',
    ],
    extras_require={
        # ROS 2 from PyPI wheels; users with a system ROS 2 install skip this extra.
        'ros': [
            'ros-rclpy',
            'ros-rmw-fastrtps-cpp',
            'ros-std-msgs',
            'ros-std-srvs',
            'ros-sensor-msgs',
            'ros-geometry-msgs',
            'ros-nav-msgs',
            'ros-trajectory-msgs',
            'ros-diagnostic-msgs',
            'ros-rosgraph-msgs',
        ],
        'test': ['pytest', 'pytest-timeout', 'hypothesis', 'rosbags', 'ruff'],
        # validation/vlm_crosscheck.py only (docs/validation.md); never needed by `make test`.
        # Its API changes between releases: the script is written against 5.1. Its own pins
        # (numpy >= 2.1, scipy >= 1.15, matplotlib >= 3.9.3, all < next major) admit the lock.
        'validation': ['pterasoftware>=5.1,<5.2'],
    },
    zip_safe=True,
    maintainer='wing_model developers',
    maintainer_email='wing_model@example.com',
    description='Multi-modal flapping-wing model and ROS 2 vehicle-controller node graph',
    license='Apache-2.0',
    entry_points={
        'console_scripts': ['wing-model = wing_model.cli.main:main']
        + [f'{node} = wing_model.nodes.{node}:main' for node in graph_nodes()],
    },
)
