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

# Only the C type supports by default: the Python messages use the C ones (the dispatch, Fast
# DDS's and introspection); the four C++ generators (C++ headers, their dispatch, Fast DDS and
# introspection) serve C++ nodes only, of which swarm_route has none, and were 60 % of the
# build's CPU time (docs/setup.md). -DSWARM_ROUTE_MSGS_CPP=ON generates them as well.
option(SWARM_ROUTE_MSGS_CPP "Also generate the C++ messages and type supports" OFF)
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
