# ROS 2 interface package legwheel_msgs: copy or symlink this folder into a colcon workspace's
# src/ and build it there; ROS 2 nodes then see the project's topics with the same types.
# (Not part of the project's own CMake build, which uses the .idl files beside the .msg files.)
cmake_minimum_required(VERSION 3.8)
project(legwheel_msgs)
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/SensorSample.msg"
  "msg/LegTruth.msg"
  "msg/GroundTruth.msg"
  "msg/LegEstimate.msg"
  "msg/ContactEstimate.msg")
ament_package()
