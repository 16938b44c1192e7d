<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>swarm_route_core</name>
  <version>0.1.0</version>
  <description>The pure algorithm of swarm_route: scenario, geometry, PSO, circular drift, safe profile, metrics and the headless simulator; no ROS, pip-installable alone.</description>
  <maintainer email="swarm-route@example.com">The swarm_route Authors</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
