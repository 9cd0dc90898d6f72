// Internal: builds the robot in the Bullet world from the robot description, at rest in an
// initial pose. The body is a btMultiBody without links carrying the body's mass and inertia
// minus the four hip mounts. Each leg is its own btMultiBody: a hip-mount base welded to the
// body, ten revolute bars (link frames at the bars' centres of mass along their principal
// axes), arc-shaped rim colliders (the other bars get inert colliders), four planar loop
// closures (C on each side, E, G) and the theta stops (theta_max always, theta_min with
// motor.mechanical_stop). Every Bullet object goes to the world's ownership; `parts` gets the
// handles and must stay where it is (the rim colliders point into it). The body:
// robot_builder.cpp, the legs: leg_builder.cpp.
#pragma once

#include "bullet_world.hpp"
#include "legwheel/gaits/command_source.hpp"
#include "legwheel/robot_description.hpp"
#include "legwheel/sim/sim_config.hpp"
#include "robot_parts.hpp"

namespace legwheel::sim {

/// The body at pose.body_height_m above the ground at the origin, level with the ground: on a
/// slope of slope_rad (about {W}'s y axis) the body is pitched with it and its height is
/// measured along the slope's normal. Throws std::invalid_argument when the hip mounts
/// (physics.hip_mount_mass_kg) leave no positive mass or inertia for the body.
void BuildBody(const RobotDescription& robot, const PhysicsConfig& physics,
               const gaits::InitialPose& pose, double slope_rad, BulletWorld* world,
               RobotParts* parts);
/// A payload of payload.mass_kg (> 0; nothing is built at 0) welded to the body at
/// payload.com_offset_m in {B} (BuildBody first): its own rigid base, a payload.size_m box's
/// inertia, colliding with nothing. Adds its mass to parts->total_mass_kg. Throws ConfigError when
/// it is heavier than the robot, std::invalid_argument with a fixed body.
void BuildPayload(const PhysicsConfig& physics, const PayloadConfig& payload, BulletWorld* world,
                  RobotParts* parts);
/// Leg `leg` at `angles`, hip at the body's hip point (BuildBody first). Throws
/// std::invalid_argument on a theta outside [theta_min, theta_max].
void BuildLeg(const RobotDescription& robot, const SimConfig& config, int leg,
              const LegAngles& angles, BulletWorld* world, RobotParts* parts);

}  // namespace legwheel::sim
