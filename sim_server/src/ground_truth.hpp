// Internal: the ground truth at the end of a tick, exact, from the simulation's own state: the
// body's pose and velocity, each leg's theta and beta, and each leg's contact summed over every
// point of every rim-terrain contact manifold (force = impulse / dt): total force, normal force,
// centre of pressure, and the rim segment and alpha of the contact. Contacts of the body box
// with the terrain are simulated but are no leg's truth. The evaluation reads the truth; the
// estimator never does.
#pragma once

#include "bullet_world.hpp"
#include "legwheel/robot_description.hpp"
#include "legwheel/sim/sim_config.hpp"
#include "legwheel/types.hpp"
#include "robot_parts.hpp"

namespace legwheel::sim {

/// Writes every field of `t` but its stamp and seq; dt: the physics step the contact impulses
/// were solved over, s. No allocation.
void FillTruth(const RobotDescription& robot, const TruthConfig& config, double dt,
               const BulletWorld& world, const RobotParts& parts, GroundTruth* t);

}  // namespace legwheel::sim
