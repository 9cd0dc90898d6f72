// Simulation: wires the pieces together and steps them. Construction builds the world, the
// solver schedule, the terrain and the robot; Step runs one control tick as its stages in
// order: motor targets, the physics steps (motor PID, Bullet step, closure error, solver
// schedule), sensors, ground truth.
#include "legwheel/sim/simulation.hpp"

#include "bullet_world.hpp"
#include "ground_truth.hpp"
#include "motors.hpp"
#include "robot_builder.hpp"
#include "robot_parts.hpp"
#include "sensors.hpp"
#include "solver_schedule.hpp"
#include "terrain.hpp"

namespace legwheel::sim {

struct Simulation::Impl {
  Impl(const RobotDescription& robot_in, const SimConfig& config_in)
      : robot(robot_in),
        config(config_in),
        dt(config.physics.PhysicsDt()),
        world(robot.gravity_mps2, config.physics.friction_warmstart),
        schedule(config.physics, dt, &world),
        sensors(config.noise, config.physics.ControlDt()) {
    motors.enabled = config.motor.enabled;
  }

  // One physics step: motor PID, Bullet, then the solver for the next step.
  void PhysicsStep();

  const RobotDescription robot;
  const SimConfig config;
  const double dt;  // physics step, s
  double time_s = 0.0;
  BulletWorld world;
  SolverSchedule schedule;
  RobotParts parts;
  MotorState motors;
  SensorModel sensors;
  double closure_error_m = 0.0;  // largest closure error after the last physics step
};

Simulation::Simulation(const RobotDescription& robot, const SimConfig& config,
                       const gaits::InitialPose& pose)
    : impl_(std::make_unique<Impl>(robot, config)) {
  Impl& s = *impl_;
  BuildTerrain(s.config.terrain, GroundHeight(s.config.terrain, s.config.noise.seed),
               s.config.noise.seed, &s.world);
  BuildBody(s.robot, s.config.physics, pose, s.config.terrain.slope_rad, &s.world, &s.parts);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    BuildLeg(s.robot, s.config, leg, pose.legs[leg], &s.world, &s.parts);
  }
  BuildPayload(s.config.physics, s.config.payload, &s.world, &s.parts);
  for (auto& mb : s.world.multibodies) {
    btAlignedObjectArray<btQuaternion> q;
    btAlignedObjectArray<btVector3> v;
    mb->updateCollisionObjectWorldTransforms(q, v);
  }
  s.closure_error_m = sim::ClosureErrorM(s.parts);
}

Simulation::~Simulation() = default;

void Simulation::Impl::PhysicsStep() {
  ApplyMotorTorques(robot, config.motor, dt, parts, &motors);
  if (config.physics.fixed_body) {
    parts.body->addBaseForce(-parts.body_mass_kg * world.world->getGravity());
  }
  world.world->stepSimulation(dt, 0, dt);
  time_s += dt;
  closure_error_m = sim::ClosureErrorM(parts);
  schedule.Update(ReadStops(parts), closure_error_m);
}

void Simulation::Step(const MotorCommand& command, SensorSample* sensors, GroundTruth* truth) {
  Impl& s = *impl_;
  SetMotorTargets(s.robot, s.config.motor, command, &s.motors);
  s.sensors.BeginTick(s.parts.body->getBaseVel());
  for (int k = 0; k < s.config.physics.substeps; ++k) s.PhysicsStep();
  if (sensors) {
    s.sensors.Sample(s.parts, s.motors, s.world.world->getGravity(), sensors);
    sensors->stamp_s = s.time_s;
  }
  if (truth) {
    FillTruth(s.robot, s.config.truth, s.dt, s.world, s.parts, truth);
    truth->stamp_s = s.time_s;
  }
}

double Simulation::TimeS() const { return impl_->time_s; }

double Simulation::ClosureErrorM() const { return impl_->closure_error_m; }

LegPoints Simulation::SimulatedLegPointsH(int leg) const {
  return LegPointsH(impl_->parts.legs.at(leg));
}

double Simulation::LegEnergyJ(int leg) const {
  return sim::LegEnergyJ(impl_->parts.legs.at(leg), impl_->robot.gravity_mps2);
}

double Simulation::TotalWeightN() const {
  return impl_->parts.total_mass_kg * impl_->robot.gravity_mps2;
}
const RobotDescription& Simulation::robot() const { return impl_->robot; }
const SimConfig& Simulation::config() const { return impl_->config; }

}  // namespace legwheel::sim
