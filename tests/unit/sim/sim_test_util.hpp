// Shared set-up of the simulation tests: the shipped robot description and sim config.
#pragma once

#include <cmath>

#include "legwheel/robot_description.hpp"
#include "legwheel/sim/sim_config.hpp"

namespace legwheel::sim::test {

inline const RobotDescription& Robot() {
  static const RobotDescription robot = LoadRobotDescription(DefaultConfigPath("robot.yaml"));
  return robot;
}

inline SimConfig Config() { return LoadSimConfig(DefaultConfigPath("sim.yaml")); }

constexpr double kDeg = M_PI / 180.0;

}  // namespace legwheel::sim::test
