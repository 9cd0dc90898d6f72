// Internal helpers shared by the planners (not installed, not public API).
#pragma once

#include <string>

#include "legwheel/gaits/gait_plan.hpp"

namespace legwheel::gaits {

/// Throws ConfigError naming the gait's source, the gait, the parameter and the reason.
[[noreturn]] void PlanFail(const Gait& g, const std::string& field, const std::string& what);

/// Plans the stair climb into plan->timeline (see climb_plan.cpp).
void PlanClimb(const RobotDescription& robot, GaitPlan* plan);

}  // namespace legwheel::gaits
