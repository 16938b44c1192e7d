<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>swarm_route_world</name>
  <version>0.1.0</version>
  <description>The world node of swarm_route: obstacle sensing, ground truth and the RViz drawings; the stand-in bases; the IR-SIM bridge.</description>
  <maintainer email="swarm-route@example.com">The swarm_route Authors</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>swarm_route_msgs</exec_depend>
  <exec_depend>swarm_route_core</exec_depend>
  <exec_depend>swarm_route_util</exec_depend>
  <exec_depend>python3-imageio</exec_depend>
  <exec_depend>python3-ir-sim-pip</exec_depend>
  <exec_depend>python3-loguru</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
