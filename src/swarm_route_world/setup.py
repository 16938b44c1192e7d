# Copyright 2026 The swarm_route Authors
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

from setuptools import find_packages, setup

package_name = 'swarm_route_world'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages',
            ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/rviz', ['rviz/swarm_route.rviz']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='The swarm_route Authors',
    maintainer_email='swarm-route@example.com',
    description=(
        'The world node of swarm_route: obstacle sensing, ground truth and the RViz '
        'drawings; the stand-in bases; the IR-SIM bridge.'
    ),
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'world = swarm_route_world.world_node:main',
            'bases = swarm_route_world.bases_node:main',
            'irsim = swarm_route_world.irsim_node:main',
        ],
    },
)
