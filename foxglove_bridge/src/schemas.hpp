// ROS 2 message definitions in rosbag2's concatenated "ros2msg" form, from the .msg files
// embedded at build time (idl/legwheel_msgs/msg and web/msg): the type's own text, then each
// type it depends on after a line of 80 '=' and a line "MSG: pkg/Type".
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace legwheel::foxglove {

/// Every embedded definition: {"pkg/Type", text of pkg/Type.msg}. Generated (msg_texts.cpp).
const std::vector<std::pair<std::string, std::string>>& MessageTexts();

/// The concatenated definition of `type` ("pkg/msg/Name" or "pkg/Name"). Throws
/// std::invalid_argument naming the type (or the dependency) that has no embedded .msg.
std::string Ros2Definition(const std::string& type);

}  // namespace legwheel::foxglove
