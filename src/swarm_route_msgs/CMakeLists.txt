cmake_minimum_required(VERSION 3.8)
project(swarm_route_msgs)

if(CMAKE_COMPILER_IS_GNUCXX OR CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_compile_options(-Wall -Wextra -Wpedantic)
endif()

find_package(ament_cmake REQUIRED)
find_package(action_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)

set(msg_files
  "msg/Fault.msg"
  "msg/Obstacle.msg"
  "msg/ObstacleArray.msg"
  "msg/RobotState.msg"
  "msg/SimulatorContacts.msg"
  "msg/SwarmStatus.msg"
)

set(srv_files
  "srv/History.srv"
  "srv/Reset.srv"
  "srv/Sense.srv"
)

set(action_files
  "action/NavigateSwarm.action"
)

# Every type support by default, as any ROS 2 message package: C++ nodes and ros2 bag (its
# generic subscriptions load the C++ type supports) need the C++ ones. The Python messages
# use only the C ones (the dispatch, Fast DDS's and introspection), and the four C++
# generators were 60 % of the build's CPU time (docs/setup.md), so ./swarm-route bootstrap
# builds with -DSWARM_ROUTE_MSGS_CPP=OFF where ROS comes from the wheels (no rosbag2, no C++
# node to serve).
option(SWARM_ROUTE_MSGS_CPP "Also generate the C++ messages and type supports" ON)
if(NOT SWARM_ROUTE_MSGS_CPP)
  list(FILTER AMENT_EXTENSIONS_rosidl_generate_idl_interfaces EXCLUDE REGEX
    "^rosidl_(generator|typesupport|typesupport_fastrtps|typesupport_introspection)_cpp:")
endif()

rosidl_generate_interfaces(${PROJECT_NAME}
  ${msg_files}
  ${srv_files}
  ${action_files}
  DEPENDENCIES action_msgs geometry_msgs std_msgs
)

ament_export_dependencies(rosidl_default_runtime)

ament_package()
