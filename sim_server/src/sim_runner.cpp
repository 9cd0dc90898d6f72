// SimRunner: a Simulation driven by a CommandSource, one tick at a time (what sim_server's
// main loops over).
#include <algorithm>
#include <stdexcept>

#include "legwheel/sim/simulation.hpp"

namespace legwheel::sim {

SimRunner::SimRunner(const RobotDescription& robot, const SimConfig& config,
                     std::unique_ptr<gaits::CommandSource> source)
    : source_(std::move(source)) {
  if (!source_) throw std::invalid_argument("SimRunner needs a command source");
  const gaits::InitialPose pose = source_->Initial();
  sim_ = std::make_unique<Simulation>(robot, config, pose);
  // Latest sample before the first tick: the spawn pose, noise-free.
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const MotorAngles m = ToMotorAngles(pose.legs[leg], robot.linkage.theta0);
    out_.sensors.motor_angle_rad[2 * leg] = m.phi_R_rad;
    out_.sensors.motor_angle_rad[2 * leg + 1] = m.phi_L_rad;
  }
}

const TickOutput& SimRunner::Tick() {
  const double t = sim_->TimeS();
  out_.command.seq = seq_;
  out_.command.stamp_s = t;
  source_->Command(t, out_.sensors, &out_.command);
  sim_->Step(out_.command, &out_.sensors, &out_.truth);
  out_.sensors.seq = seq_;
  out_.truth.seq = seq_;
  ++seq_;
  max_closure_error_m_ = std::max(max_closure_error_m_, sim_->ClosureErrorM());
  return out_;
}

}  // namespace legwheel::sim
