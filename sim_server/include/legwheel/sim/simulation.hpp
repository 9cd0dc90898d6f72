// The Bullet simulation of the whole robot: a floating 19 kg body and four 11-bar
// leg-wheel linkages in which every bar is its own rigid body, the loop closures enforced, the
// rims smooth tyred arcs; torque-controlled motors with a position PID; 1 kHz sensors with
// seeded Gaussian noise; ground truth from the contact manifolds.
//
// Bullet types stay inside the library (pimpl): users see only the plain types of types.hpp.
// After construction a Step() allocates nothing.
//
// Structure: the body is a btMultiBody without links; each leg is its own btMultiBody whose
// base (a hip mount, hip_mount_mass of the body's 19 kg) is welded to the body by a 6-row
// constraint; the ten bars are revolute links (axis (0, -1, 0): a positive joint angle is a
// positive complex angle), the four loop closures (C on each side, E, G) are 2-row planar
// pin constraints. Rims are implicit convex arc shapes with the tyre radius as margin; the toe
// is the round end cap at G of the right lower rim. Wheel mode (theta commanded to theta_min)
// rests on a hard stop row at theta_min (motor.mechanical_stop, on in config/sim.yaml) so the
// rims form one circle. A hard stop at theta_max is always simulated. While a leg rests on a
// stop the direct Dantzig MLCP solver runs (physics.stop_solver; PGS with
// physics.wheel_solver_iterations is its fallback), elsewhere PGS (physics.solver).
// Ground truth sums every rim-terrain manifold point (impulse / dt); contacts of the body box
// with the terrain are simulated but not part of the legs' truth.
//
// The pieces, one file each in sim_server/src: bullet_world (world, solvers, rim contact
// filter), terrain, robot_builder (body and legs) and robot_parts (what is read off them),
// solver_schedule, motors, sensors, ground_truth; simulation.cpp wires them and steps them,
// sim_runner.cpp drives them from a command source.
#pragma once

#include <memory>

#include "legwheel/gaits/command_source.hpp"
#include "legwheel/linkage.hpp"
#include "legwheel/robot_description.hpp"
#include "legwheel/sim/sim_config.hpp"
#include "legwheel/types.hpp"

namespace legwheel::sim {

/// Everything one control tick produces.
struct TickOutput {
  SensorSample sensors;  ///< what the robot's drivers would publish (noisy)
  GroundTruth truth;     ///< exact state and contacts (evaluation only)
  MotorCommand command;  ///< the position targets the PID tracked in this tick
};

class Simulation {
 public:
  /// Builds the world, the terrain and the robot in `pose` (body at pose.body_height_m, legs at
  /// their (theta, beta), at rest). Throws std::invalid_argument on a pose out of range.
  Simulation(const RobotDescription& robot, const SimConfig& config,
             const gaits::InitialPose& pose);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Advances one control tick (config.physics.substeps physics steps, the motor PID run at
  /// every physics step) towards the targets in command.motor_angle_rad, then writes the
  /// sensor sample and the ground truth at the end of the tick. No allocation.
  void Step(const MotorCommand& command, SensorSample* sensors, GroundTruth* truth);

  /// Sim time, s.
  double TimeS() const;
  /// Largest loop-closure pin separation of the whole robot right now, m.
  double ClosureErrorM() const;
  /// Simulated joint points of one leg (from the Bullet link poses) in its hip frame, (x, z), m.
  LegPoints SimulatedLegPointsH(int leg) const;
  /// Kinetic + gravitational potential energy of one leg's ten bars (hip mount excluded), J.
  double LegEnergyJ(int leg) const;
  /// Weight of everything simulated (body + 4 legs of the description), N.
  double TotalWeightN() const;
  const RobotDescription& robot() const;
  const SimConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A Simulation driven by a CommandSource: what sim_server's main loops over.
class SimRunner {
 public:
  /// Spawns the robot in source->Initial() and keeps the source. Needs a non-null source.
  SimRunner(const RobotDescription& robot, const SimConfig& config,
            std::unique_ptr<gaits::CommandSource> source);
  /// One control tick: ask the source for targets (given the latest sample), step, sample.
  /// Returns the tick's sample, truth and command (valid until the next Tick). No allocation.
  const TickOutput& Tick();
  /// Largest closure error seen at the end of any tick so far, m.
  double MaxClosureErrorM() const { return max_closure_error_m_; }
  Simulation& simulation() { return *sim_; }
  gaits::CommandSource& source() { return *source_; }

 private:
  std::unique_ptr<gaits::CommandSource> source_;
  std::unique_ptr<Simulation> sim_;
  TickOutput out_;
  uint64_t seq_ = 0;
  double max_closure_error_m_ = 0.0;
};

}  // namespace legwheel::sim
