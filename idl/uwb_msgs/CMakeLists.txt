# ROS 2 interface package: drop this folder (idl/uwb_msgs) into a colcon workspace's src/ and
# `colcon build --packages-select uwb_msgs`. uwb-autocal's own build does not use this file: it runs
# fastddsgen on the same IDL files (see ../CMakeLists.txt).
cmake_minimum_required(VERSION 3.8)
project(uwb_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/Range.idl"
  "msg/RangeArray.idl"
  "msg/CalibrationCommand.idl"
  "msg/CalibrationStatus.idl"
  "msg/Anchor.idl"
  "msg/AnchorMap.idl"
  "msg/TagFix.idl"
  DEPENDENCIES builtin_interfaces std_msgs geometry_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
